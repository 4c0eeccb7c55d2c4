<?xml version="1.0"?>
<!-- KUKA LWR 4 (7 joints, fixed base), written for handsim from published numbers; not copied
     from any other URDF.
     Kinematics (issue 14, from KUKA's LWR 4 data): the shoulder (joint 2) 0.3105 m above the
     base, the elbow (joint 4) 0.400 m further, the wrist (joint 6) 0.390 m further, the flange
     0.078 m beyond the wrist; axes z, -y, z, y, z, -y, z, all intersecting the arm's line at
     q = 0 (the arm upright along +z). Limits +-170 / 120 / 170 / 120 / 170 / 120 / 170 deg;
     efforts 176, 176, 100, 100, 100, 38, 38 N*m (KUKA's specification as quoted in issue 14).
     Masses, centres of mass and inertias (about the centre of mass): the CAD-derived model of
     the LWR 4+ by ISIR (github.com/kuka-isir/rtt_lwr, lwr_description/urdf/lwr.urdf.xacro), its
     centres of mass moved from that model's link frames (at 0.102, 0.3105, 0.502, 0.7105, 0.902,
     1.1005 and 1.1785 m up the arm at q = 0) into ours (at the joints: 0, 0.3105, 0.5105,
     0.7105, 0.9105, 1.1005 and 1.1005 m); products of inertia and offsets below 2e-6 (kg*m^2,
     m) rounded to 0. Read differently from the source, each said here: link 1's tensor is the
     source's divided by 10 -- its links 1 and 3 are the same casting mirrored (masses 2.3034 kg,
     centres of mass +-0.0233 m off the axis), and every entry of link 1's is 10x link 3's (iyz
     with the mirror's sign), a slipped decimal; links 6 and 7 keep CHOSEN inertias because the
     source's are not physical for their masses (link 7: 0.070 kg*m^2 for 0.109 kg, a radius of
     gyration of 0.8 m; link 6: 0.03 kg*m^2 for 1.49 kg, 0.14 m, on a wrist of about 0.07 m
     radius): uniform solid cylinders along the link, radius 0.05 m (link 6, length 0.078 m) and
     0.04 m (link 7), I_axial = m r^2 / 2, I_transverse = m (3 r^2 + L^2) / 12. Velocity limits
     110 / 110 / 128 / 128 / 204 / 184 / 184 deg/s (KUKA data sheet). Damping 0: the plant's
     parameter. -->
<robot name="kuka_lwr4">
  <link name="lwr_base"/>
  <link name="lwr_link_1">
    <inertial>
      <origin xyz="0 0.0233273 0.220146" rpy="0 0 0"/>
      <mass value="2.30340"/>
      <inertia ixx="0.0156081" iyy="0.0153468" izz="0.00440736" ixy="0" ixz="0" iyz="0.00319169"/>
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
      <origin xyz="0 -0.0327465 0.0736557" rpy="0 0 0"/>
      <mass value="2.30344"/>
      <inertia ixx="0.0142349" iyy="0.0141320" izz="0.00424792" ixy="0" ixz="0" iyz="0.00228090"/>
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
      <origin xyz="0 -0.0233298 0.109650" rpy="0 0 0"/>
      <mass value="2.30342"/>
      <inertia ixx="0.0156098" iyy="0.0153477" izz="0.00440714" ixy="0" ixz="0" iyz="-0.00319216"/>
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
      <origin xyz="0 0.0327442 0.0736588" rpy="0 0 0"/>
      <mass value="2.30344"/>
      <inertia ixx="0.0142337" iyy="0.0141316" izz="0.00424817" ixy="0" ixz="0" iyz="-0.00228056"/>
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
      <origin xyz="0 0.0207752 0.0777054" rpy="0 0 0"/>
      <mass value="1.60060"/>
      <inertia ixx="0.00880807" iyy="0.00813520" izz="0.00359712" ixy="0" ixz="0" iyz="0.00261444"/>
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
      <origin xyz="0 -0.00451754 -0.00295325" rpy="0 0 0"/>
      <mass value="1.49302"/>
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
      <origin xyz="0 0 0.0621853" rpy="0 0 0"/>
      <mass value="0.108688"/>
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
