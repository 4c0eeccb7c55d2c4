<?xml version="1.0"?>
<!-- Allegro Hand v4, right, written for handsim from published numbers; not copied from any
     other URDF.
     Frames: the palm's x axis is its normal (the side the fingers close towards), y points from
     the ring finger to the index finger, z along the extended fingers.
     Fingers (Wonik Robotics' Allegro Hand v4 specification and drawings, as quoted in issue 14):
     index, middle and ring have four joints each -- joint 0 abduction about the palm normal,
     joints 1-3 flexion -- with segments 0.0164, 0.054, 0.0384 m between joint axes and 0.0267 m
     from joint 3 to the centre of the 12 mm fingertip sphere; joint limits (rad) joint 0 -0.47 ..
     0.47, joint 1 -0.196 .. 1.61, joint 2 -0.174 .. 1.709, joint 3 -0.227 .. 1.618; thumb joint 0
     0.263 .. 1.396, joint 1 -0.105 .. 1.163, joint 2 -0.189 .. 1.644, joint 3 -0.162 .. 1.719.
     Joint effort limit 0.7 N*m (issue 14); velocity limit 7 rad/s.
     Link masses (the manufacturer's published values, rounded): finger links 0.0119, 0.065,
     0.0355, 0.0096 kg plus 0.0168 kg for the tip; thumb links 0.0176, 0.0119, 0.038, 0.0388 kg
     plus 0.0168 kg for its tip; palm 0.4154 kg.
     CHOSEN by us (no public values): finger bases on the palm (index at y = +0.0435 m, middle at 0,
     ring at -0.0435 m, all at z = 0.095 m; index and ring splayed by -/+5 deg about x), the thumb's
     base (x = -0.0182, y = +0.019, z = 0.0667 m, pointing along +y and rotated towards the palm)
     and its segment lengths (0.0179 / 0.0177 (joint 0 to 1 offset) / 0.0514 / 0.0423 m + 0.0423 m
     to the tip centre), each centre of mass halfway along its segment, and rotational inertias of
     uniform boxes 0.0196 m wide and deep (0.04 x 0.095 x 0.095 m for the palm). Damping 0: a
     parameter of the plant. -->
<robot name="allegro_hand_right">
  <link name="palm">
    <inertial>
      <origin xyz="-0.0093 0 0.0475" rpy="0 0 0"/>
      <mass value="0.4154"/>
      <inertia ixx="0.000624831" iyy="0.000367802" izz="0.000367802" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <!-- index finger -->
  <link name="index_link_0">
    <inertial>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <mass value="0.0119"/>
      <inertia ixx="6.47677e-07" iyy="6.47677e-07" izz="7.61917e-07" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="index_joint_0" type="revolute">
    <parent link="palm"/>
    <child link="index_link_0"/>
    <origin xyz="0 0.0435 0.095" rpy="-0.0872665 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="7"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="index_link_1">
    <inertial>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <mass value="0.065"/>
      <inertia ixx="1.78759e-05" iyy="1.78759e-05" izz="4.16173e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="index_joint_1" type="revolute">
    <parent link="index_link_0"/>
    <child link="index_link_1"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="7"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="index_link_2">
    <inertial>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <mass value="0.0355"/>
      <inertia ixx="5.49871e-06" iyy="5.49871e-06" izz="2.27295e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="index_joint_2" type="revolute">
    <parent link="index_link_1"/>
    <child link="index_link_2"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="7"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="index_link_3">
    <inertial>
      <origin xyz="0 0 0.018" rpy="0 0 0"/>
      <mass value="0.0264"/>
      <inertia ixx="2.41351e-06" iyy="2.41351e-06" izz="1.6903e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="index_joint_3" type="revolute">
    <parent link="index_link_2"/>
    <child link="index_link_3"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="7"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <!-- the centre of the 12 mm fingertip sphere: the contact frame -->
  <link name="index_tip"/>
  <joint name="index_tip_joint" type="fixed">
    <parent link="index_link_3"/>
    <child link="index_tip"/>
    <origin xyz="0 0 0.0267" rpy="0 0 0"/>
  </joint>
  <!-- middle finger -->
  <link name="middle_link_0">
    <inertial>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <mass value="0.0119"/>
      <inertia ixx="6.47677e-07" iyy="6.47677e-07" izz="7.61917e-07" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="middle_joint_0" type="revolute">
    <parent link="palm"/>
    <child link="middle_link_0"/>
    <origin xyz="0 0.0 0.095" rpy="0.0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="7"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="middle_link_1">
    <inertial>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <mass value="0.065"/>
      <inertia ixx="1.78759e-05" iyy="1.78759e-05" izz="4.16173e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="middle_joint_1" type="revolute">
    <parent link="middle_link_0"/>
    <child link="middle_link_1"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="7"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="middle_link_2">
    <inertial>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <mass value="0.0355"/>
      <inertia ixx="5.49871e-06" iyy="5.49871e-06" izz="2.27295e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="middle_joint_2" type="revolute">
    <parent link="middle_link_1"/>
    <child link="middle_link_2"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="7"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="middle_link_3">
    <inertial>
      <origin xyz="0 0 0.018" rpy="0 0 0"/>
      <mass value="0.0264"/>
      <inertia ixx="2.41351e-06" iyy="2.41351e-06" izz="1.6903e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="middle_joint_3" type="revolute">
    <parent link="middle_link_2"/>
    <child link="middle_link_3"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="7"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <!-- the centre of the 12 mm fingertip sphere: the contact frame -->
  <link name="middle_tip"/>
  <joint name="middle_tip_joint" type="fixed">
    <parent link="middle_link_3"/>
    <child link="middle_tip"/>
    <origin xyz="0 0 0.0267" rpy="0 0 0"/>
  </joint>
  <!-- ring finger -->
  <link name="ring_link_0">
    <inertial>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <mass value="0.0119"/>
      <inertia ixx="6.47677e-07" iyy="6.47677e-07" izz="7.61917e-07" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="ring_joint_0" type="revolute">
    <parent link="palm"/>
    <child link="ring_link_0"/>
    <origin xyz="0 -0.0435 0.095" rpy="0.0872665 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="7"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="ring_link_1">
    <inertial>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <mass value="0.065"/>
      <inertia ixx="1.78759e-05" iyy="1.78759e-05" izz="4.16173e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="ring_joint_1" type="revolute">
    <parent link="ring_link_0"/>
    <child link="ring_link_1"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="7"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="ring_link_2">
    <inertial>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <mass value="0.0355"/>
      <inertia ixx="5.49871e-06" iyy="5.49871e-06" izz="2.27295e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="ring_joint_2" type="revolute">
    <parent link="ring_link_1"/>
    <child link="ring_link_2"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="7"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="ring_link_3">
    <inertial>
      <origin xyz="0 0 0.018" rpy="0 0 0"/>
      <mass value="0.0264"/>
      <inertia ixx="2.41351e-06" iyy="2.41351e-06" izz="1.6903e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="ring_joint_3" type="revolute">
    <parent link="ring_link_2"/>
    <child link="ring_link_3"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="7"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <!-- the centre of the 12 mm fingertip sphere: the contact frame -->
  <link name="ring_tip"/>
  <joint name="ring_tip_joint" type="fixed">
    <parent link="ring_link_3"/>
    <child link="ring_tip"/>
    <origin xyz="0 0 0.0267" rpy="0 0 0"/>
  </joint>
  <!-- thumb -->
  <link name="thumb_link_0">
    <inertial>
      <origin xyz="0 0 0.00895" rpy="0 0 0"/>
      <mass value="0.0176"/>
      <inertia ixx="1.03337e-06" iyy="1.03337e-06" izz="1.12687e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="thumb_joint_0" type="revolute">
    <parent link="palm"/>
    <child link="thumb_link_0"/>
    <origin xyz="-0.0182 0.019 0.0667" rpy="-1.5707963 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.263" upper="1.396" effort="0.7" velocity="7"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="thumb_link_1">
    <inertial>
      <origin xyz="0 0 0.00885" rpy="0 0 0"/>
      <mass value="0.0119"/>
      <inertia ixx="6.91638e-07" iyy="6.91638e-07" izz="7.61917e-07" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="thumb_joint_1" type="revolute">
    <parent link="thumb_link_0"/>
    <child link="thumb_link_1"/>
    <origin xyz="0 0 0.0179" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.105" upper="1.163" effort="0.7" velocity="7"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="thumb_link_2">
    <inertial>
      <origin xyz="0 0 0.0257" rpy="0 0 0"/>
      <mass value="0.038"/>
      <inertia ixx="9.58271e-06" iyy="9.58271e-06" izz="2.43301e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="thumb_joint_2" type="revolute">
    <parent link="thumb_link_1"/>
    <child link="thumb_link_2"/>
    <origin xyz="0 0 0.0177" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.189" upper="1.644" effort="0.7" velocity="7"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="thumb_link_3">
    <inertial>
      <origin xyz="0 0 0.026" rpy="0 0 0"/>
      <mass value="0.0556"/>
      <inertia ixx="1.00703e-05" iyy="1.00703e-05" izz="3.55988e-06" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="thumb_joint_3" type="revolute">
    <parent link="thumb_link_2"/>
    <child link="thumb_link_3"/>
    <origin xyz="0 0 0.0514" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.162" upper="1.719" effort="0.7" velocity="7"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="thumb_tip"/>
  <joint name="thumb_tip_joint" type="fixed">
    <parent link="thumb_link_3"/>
    <child link="thumb_tip"/>
    <origin xyz="0 0 0.0423" rpy="0 0 0"/>
  </joint>
</robot>
