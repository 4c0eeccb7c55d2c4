<?xml version="1.0"?>
<!-- A CLASH-like three-finger hand (paper 001): a thumb and two index fingers, two flexion
     joints each, whose joint stiffness is set by variable-stiffness actuators (handsim's
     VariableStiffnessJoints block couples them). No public model of the CLASH hand exists:
     EVERY number here is CHOSEN by us to be plausible for a hand of its size, not published.
     Palm frame: z along the extended fingers, x the palm normal. The index fingers stand at
     y = +-0.025 m on the palm's top (z = 0.10 m) and flex towards +x; the thumb stands opposite
     at x = 0.06 m (turned half a turn about z) and flexes towards -x, so that the three tips meet.
     Segments: proximal 0.055 m (0.040 kg), distal 0.045 m to the centre of a 10 mm radius tip
     sphere (0.025 kg with the tip); uniform boxes 0.018 m wide and deep for the inertias. Palm
     0.35 kg, 0.06 x 0.08 x 0.10 m. Flexion limits -0.2 .. 1.6 rad, effort 1.5 N*m, 6 rad/s. -->
<robot name="clash_like_hand">
  <link name="clash_palm">
    <inertial>
      <origin xyz="0.03 0 0.05" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.000478333" iyy="0.000396667" izz="0.000291667" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <!-- index_a -->
  <link name="index_a_link_0">
    <inertial>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="1.11633e-05" iyy="1.11633e-05" izz="2.16e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="index_a_joint_0" type="revolute">
    <parent link="clash_palm"/>
    <child link="index_a_link_0"/>
    <origin xyz="0 0.025 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.6" effort="1.5" velocity="6"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="index_a_link_1">
    <inertial>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <mass value="0.025"/>
      <inertia ixx="4.89375e-06" iyy="4.89375e-06" izz="1.35e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="index_a_joint_1" type="revolute">
    <parent link="index_a_link_0"/>
    <child link="index_a_link_1"/>
    <origin xyz="0 0 0.055" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.6" effort="1.5" velocity="6"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="index_a_tip"/>
  <joint name="index_a_tip_joint" type="fixed">
    <parent link="index_a_link_1"/>
    <child link="index_a_tip"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
  </joint>
  <!-- index_b -->
  <link name="index_b_link_0">
    <inertial>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="1.11633e-05" iyy="1.11633e-05" izz="2.16e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="index_b_joint_0" type="revolute">
    <parent link="clash_palm"/>
    <child link="index_b_link_0"/>
    <origin xyz="0 -0.025 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.6" effort="1.5" velocity="6"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="index_b_link_1">
    <inertial>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <mass value="0.025"/>
      <inertia ixx="4.89375e-06" iyy="4.89375e-06" izz="1.35e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="index_b_joint_1" type="revolute">
    <parent link="index_b_link_0"/>
    <child link="index_b_link_1"/>
    <origin xyz="0 0 0.055" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.6" effort="1.5" velocity="6"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="index_b_tip"/>
  <joint name="index_b_tip_joint" type="fixed">
    <parent link="index_b_link_1"/>
    <child link="index_b_tip"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
  </joint>
  <!-- thumb -->
  <link name="thumb_link_0">
    <inertial>
      <origin xyz="0 0 0.0275" rpy="0 0 0"/>
      <mass value="0.04"/>
      <inertia ixx="1.11633e-05" iyy="1.11633e-05" izz="2.16e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="thumb_joint_0" type="revolute">
    <parent link="clash_palm"/>
    <child link="thumb_link_0"/>
    <origin xyz="0.06 0 0.1" rpy="0 0 3.141592653589793"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.6" effort="1.5" velocity="6"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="thumb_link_1">
    <inertial>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <mass value="0.025"/>
      <inertia ixx="4.89375e-06" iyy="4.89375e-06" izz="1.35e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="thumb_joint_1" type="revolute">
    <parent link="thumb_link_0"/>
    <child link="thumb_link_1"/>
    <origin xyz="0 0 0.055" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.6" effort="1.5" velocity="6"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="thumb_tip"/>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_link_1"/>
    <child link="thumb_tip"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
  </joint>
</robot>
