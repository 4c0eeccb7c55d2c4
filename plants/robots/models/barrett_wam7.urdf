<?xml version="1.0"?>
<!-- Barrett WAM, 7 joints, fixed base: the arm of paper 004's pouring task. Written for handsim
     from published numbers; not copied from any other URDF.
     Kinematics: Barrett Technology's standard Denavit-Hartenberg parameters of the 7-dof WAM
     (a, alpha, d) = (0, -pi/2, 0), (0, pi/2, 0), (0.045, -pi/2, 0.55), (-0.045, pi/2, 0),
     (0, -pi/2, 0.3), (0, pi/2, 0), (0, 0, 0.06) [m, rad], theta_i = q_i. Each joint turns about
     the z axis of the previous DH frame; the fixed part of DH transform i (Trans(a, 0, d) Rx(alpha))
     is the origin of joint i + 1 (and of the flange for i = 7). Joint limits (rad) -2.6 .. 2.6,
     -2.0 .. 2.0, -2.8 .. 2.8, -0.9 .. 3.1, -4.76 .. 1.24, -1.6 .. 1.6, -3.0 .. 3.0 (Barrett's
     WAM user manual). Link masses 10.76768767, 3.87493756, 1.80228141, 2.40016804, 0.12376019,
     0.41797364, 0.06864753 kg: Barrett Technology, "WAM Arm Inertial Specifications" (document
     AC-02), as several public WAM models quote it.
     CHOSEN by us: each centre of mass (on the segment each link carries: link 3 halfway along the
     upper arm, link 4 along the forearm, link 5 at the wrist end) and rotational inertias of
     uniform cylinders or spheres; joint efforts 60, 60, 45, 30, 10, 10, 3 N*m (of the order of the
     WAM's peak torques). Damping 0: a parameter of the plant. -->
<robot name="barrett_wam7">
  <link name="wam_base"/>
  <link name="wam_link_1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="10.76768767"/>
      <inertia ixx="0.119521" iyy="0.119521" izz="0.0775273" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="wam_joint_1" type="revolute">
    <parent link="wam_base"/>
    <child link="wam_link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="60" velocity="3"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="wam_link_2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3.87493756"/>
      <inertia ixx="0.0187547" iyy="0.0187547" izz="0.0187547" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="wam_joint_2" type="revolute">
    <parent link="wam_link_1"/>
    <child link="wam_link_2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="2.0" effort="60" velocity="3"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="wam_link_3">
    <inertial>
      <origin xyz="0.0225 0 0.275" rpy="0 0 0"/>
      <mass value="1.80228141"/>
      <inertia ixx="0.0461534" iyy="0.0461534" izz="0.00144183" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="wam_joint_3" type="revolute">
    <parent link="wam_link_2"/>
    <child link="wam_link_3"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="45" velocity="3"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="wam_link_4">
    <inertial>
      <origin xyz="-0.045 -0.13 0" rpy="0 0 0"/>
      <mass value="2.40016804"/>
      <inertia ixx="0.0189613" iyy="0.00192013" izz="0.0189613" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="wam_joint_4" type="revolute">
    <parent link="wam_link_3"/>
    <child link="wam_link_4"/>
    <origin xyz="0.045 0 0.55" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="3.1" effort="30" velocity="3"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="wam_link_5">
    <inertial>
      <origin xyz="0 0 0.28" rpy="0 0 0"/>
      <mass value="0.12376019"/>
      <inertia ixx="4.45537e-05" iyy="4.45537e-05" izz="4.45537e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="wam_joint_5" type="revolute">
    <parent link="wam_link_4"/>
    <child link="wam_link_5"/>
    <origin xyz="-0.045 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.76" upper="1.24" effort="10" velocity="3"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="wam_link_6">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.41797364"/>
      <inertia ixx="0.000267503" iyy="0.000267503" izz="0.000267503" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="wam_joint_6" type="revolute">
    <parent link="wam_link_5"/>
    <child link="wam_link_6"/>
    <origin xyz="0 0 0.3" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1.6" effort="10" velocity="3"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="wam_link_7">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.06864753"/>
      <inertia ixx="1.77339e-05" iyy="1.77339e-05" izz="3.08914e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="wam_joint_7" type="revolute">
    <parent link="wam_link_6"/>
    <child link="wam_link_7"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" effort="3" velocity="3"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <!-- The tool flange: DH frame 7. -->
  <link name="wam_flange"/>
  <joint name="wam_flange_joint" type="fixed">
    <parent link="wam_link_7"/>
    <child link="wam_flange"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
  </joint>
</robot>
