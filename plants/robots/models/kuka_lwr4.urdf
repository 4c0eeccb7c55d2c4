<?xml version="1.0"?>
<!-- KUKA LWR 4 (7 joints, fixed base), written for handsim from published numbers; not copied
     from any other URDF.
     Kinematics (issue 14, from KUKA's LWR 4 data): the shoulder (joint 2) 0.3105 m above the
     base, the elbow (joint 4) 0.400 m further, the wrist (joint 6) 0.390 m further, the flange
     0.078 m beyond the wrist; axes z, -y, z, y, z, -y, z, all intersecting the arm's line at
     q = 0 (the arm upright along +z). Limits +-170 / 120 / 170 / 120 / 170 / 120 / 170 deg;
     efforts 176, 176, 100, 100, 100, 38, 38 N*m (KUKA's specification as quoted in issue 14).
     Masses: links 1-4 2.303 kg each, link 5 1.601 kg, link 6 1.493 kg, link 7 0.109 kg, the
     CAD-derived values quoted in issue 14. CHOSEN by us (not published): each link's centre of
     mass halfway along its segment of the arm's line and its rotational inertia that of a uniform
     solid cylinder along the link (radius 0.06 m for links 1-5, 0.05 m for link 6, 0.04 m for
     link 7), I_axial = m r^2 / 2, I_transverse = m (3 r^2 + L^2) / 12. Velocity limits 110 / 110
     / 128 / 128 / 204 / 184 / 184 deg/s (KUKA data sheet). Damping 0: the plant's parameter. -->
<robot name="kuka_lwr4">
  <link name="lwr_base"/>
  <link name="lwr_link_1">
    <inertial>
      <origin xyz="0 0 0.15525" rpy="0 0 0"/>
      <mass value="2.303"/>
      <inertia ixx="0.0205754" iyy="0.0205754" izz="0.0041454" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="lwr_joint_1" type="revolute">
    <parent link="lwr_base"/>
    <child link="lwr_link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" effort="176" velocity="1.9199"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="lwr_link_2">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="2.303"/>
      <inertia ixx="0.00974937" iyy="0.00974937" izz="0.0041454" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="lwr_joint_2" type="revolute">
    <parent link="lwr_link_1"/>
    <child link="lwr_link_2"/>
    <origin xyz="0 0 0.3105" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.094395" upper="2.094395" effort="176" velocity="1.9199"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="lwr_link_3">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="2.303"/>
      <inertia ixx="0.00974937" iyy="0.00974937" izz="0.0041454" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="lwr_joint_3" type="revolute">
    <parent link="lwr_link_2"/>
    <child link="lwr_link_3"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" effort="100" velocity="2.2340"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="lwr_link_4">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="2.303"/>
      <inertia ixx="0.00974937" iyy="0.00974937" izz="0.0041454" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="lwr_joint_4" type="revolute">
    <parent link="lwr_link_3"/>
    <child link="lwr_link_4"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395" upper="2.094395" effort="100" velocity="2.2340"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="lwr_link_5">
    <inertial>
      <origin xyz="0 0 0.095" rpy="0 0 0"/>
      <mass value="1.601"/>
      <inertia ixx="0.00625724" iyy="0.00625724" izz="0.0028818" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="lwr_joint_5" type="revolute">
    <parent link="lwr_link_4"/>
    <child link="lwr_link_5"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" effort="100" velocity="3.5605"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="lwr_link_6">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.493"/>
      <inertia ixx="0.00169008" iyy="0.00169008" izz="0.00186625" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="lwr_joint_6" type="revolute">
    <parent link="lwr_link_5"/>
    <child link="lwr_link_6"/>
    <origin xyz="0 0 0.19" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.094395" upper="2.094395" effort="38" velocity="3.2114"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="lwr_link_7">
    <inertial>
      <origin xyz="0 0 0.068" rpy="0 0 0"/>
      <mass value="0.109"/>
      <inertia ixx="4.72333e-05" iyy="4.72333e-05" izz="8.72e-05" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="lwr_joint_7" type="revolute">
    <parent link="lwr_link_6"/>
    <child link="lwr_link_7"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967060" upper="2.967060" effort="38" velocity="3.2114"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <!-- The tool flange, 0.078 m beyond the wrist centre along link 7's axis: where a hand is
       mounted. -->
  <link name="lwr_flange"/>
  <joint name="lwr_flange_joint" type="fixed">
    <parent link="lwr_link_7"/>
    <child link="lwr_flange"/>
    <origin xyz="0 0 0.078" rpy="0 0 0"/>
  </joint>
</robot>
