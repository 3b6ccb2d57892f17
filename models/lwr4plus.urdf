<?xml version="1.0"?>
<!--
  KUKA LWR 4+ for Drake: the drake_admittance project's own description (see README.md here).

  Kinematics: the serial-chain split of the standard DH offsets used by public URDFs
  (CentroEPiaggio lwr_description): base->A1 0.11 m, A1->A2 0.2005 m (d1 = 0.3105 m),
  A2->A3->A4 0.20 + 0.20 m (d3 = 0.40 m), A4->A5->A6 0.20 + 0.19 m (d5 = 0.39 m),
  A6->flange 0.078 m (d7); axes z, -y, z, y, z, -y, z; every joint origin on +z, so the
  arm stands straight up at q = 0. Frame lwr_link_7's origin is the flange face.

  Limits (URDF <limit>): position +-170/120 deg alternating, velocity 110, 110, 128, 128,
  204, 184, 184 deg/s, effort 176, 176, 100, 100, 100, 38, 38 N*m (Drake uses the effort as
  the actuator's effort limit and clamps actuation to it).

  Dynamics are approximate (KUKA publishes none): masses near the CAD export (kuka-isir
  rtt_lwr), every body a solid cylinder about its link axis,
  I_zz = m r^2 / 2, I_xx = I_yy = m (3 r^2 + L^2) / 12 about its centre of mass,
  spanning its link from one joint to the next (COM at mid-length); link 6 (wrist housing)
  stops 12 mm short of the flange, where link 7 (the 12 mm flange ring) begins. The
  handle's inertia is an effective cylinder r = 0.03 m, L = 0.10 m. Visuals only, no
  collision geometry (the project needs no contact).
  Joint damping: viscous 0.1 N*m*s/rad at every joint (<dynamics damping>), small and explicit
  so that its dissipation P = sum_i b qdot_i^2 can be accounted.

  End effector: lwr_handle (F/T sensor + grip, 0.3 kg) welded at the flange by
  lwr_handle_joint; handle_E is a massless link whose origin is the grasp point E,
  0.10 m beyond the flange along lwr_link_7's z axis, axes parallel to lwr_link_7's.
  Generated once by a small script; the numbers below are the model.
-->
<robot name="lwr4plus">
  <material name="lwr_orange"><color rgba="1.0 0.42 0.04 1.0"/></material>
  <material name="lwr_grey"><color rgba="0.55 0.55 0.57 1.0"/></material>
  <material name="handle_black"><color rgba="0.15 0.15 0.15 1.0"/></material>

  <link name="lwr_base_link">
    <inertial>
      <!-- solid cylinder r = 0.07 m, L = 0.11 m, COM at z = 0.055 m -->
      <origin xyz="0 0 0.055" rpy="0 0 0"/>
      <mass value="1.21"/>
      <inertia ixx="2.702333e-03" ixy="0" ixz="0" iyy="2.702333e-03" iyz="0" izz="2.964500e-03"/>
    </inertial>
    <visual name="lwr_base_link_visual">
      <origin xyz="0 0 0.055" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.11"/></geometry>
      <material name="lwr_grey"/>
    </visual>
  </link>

  <link name="lwr_link_1">
    <inertial>
      <!-- solid cylinder r = 0.065 m, L = 0.2005 m, COM at z = 0.10025 m -->
      <origin xyz="0 0 0.10025" rpy="0 0 0"/>
      <mass value="2.3"/>
      <inertia ixx="1.013442e-02" ixy="0" ixz="0" iyy="1.013442e-02" iyz="0" izz="4.858750e-03"/>
    </inertial>
    <visual name="lwr_link_1_visual">
      <origin xyz="0 0 0.10025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.2005"/></geometry>
      <material name="lwr_orange"/>
    </visual>
  </link>

  <link name="lwr_link_2">
    <inertial>
      <!-- solid cylinder r = 0.065 m, L = 0.2 m, COM at z = 0.1 m -->
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="2.3"/>
      <inertia ixx="1.009604e-02" ixy="0" ixz="0" iyy="1.009604e-02" iyz="0" izz="4.858750e-03"/>
    </inertial>
    <visual name="lwr_link_2_visual">
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.2"/></geometry>
      <material name="lwr_orange"/>
    </visual>
  </link>

  <link name="lwr_link_3">
    <inertial>
      <!-- solid cylinder r = 0.065 m, L = 0.2 m, COM at z = 0.1 m -->
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="2.3"/>
      <inertia ixx="1.009604e-02" ixy="0" ixz="0" iyy="1.009604e-02" iyz="0" izz="4.858750e-03"/>
    </inertial>
    <visual name="lwr_link_3_visual">
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.2"/></geometry>
      <material name="lwr_orange"/>
    </visual>
  </link>

  <link name="lwr_link_4">
    <inertial>
      <!-- solid cylinder r = 0.065 m, L = 0.2 m, COM at z = 0.1 m -->
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="2.3"/>
      <inertia ixx="1.009604e-02" ixy="0" ixz="0" iyy="1.009604e-02" iyz="0" izz="4.858750e-03"/>
    </inertial>
    <visual name="lwr_link_4_visual">
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.2"/></geometry>
      <material name="lwr_orange"/>
    </visual>
  </link>

  <link name="lwr_link_5">
    <inertial>
      <!-- solid cylinder r = 0.06 m, L = 0.19 m, COM at z = 0.095 m -->
      <origin xyz="0 0 0.095" rpy="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="6.253333e-03" ixy="0" ixz="0" iyy="6.253333e-03" iyz="0" izz="2.880000e-03"/>
    </inertial>
    <visual name="lwr_link_5_visual">
      <origin xyz="0 0 0.095" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.19"/></geometry>
      <material name="lwr_orange"/>
    </visual>
  </link>

  <link name="lwr_link_6">
    <inertial>
      <!-- solid cylinder r = 0.06 m, L = 0.066 m, COM at z = 0.033 m -->
      <origin xyz="0 0 0.033" rpy="0 0 0"/>
      <mass value="1.49"/>
      <inertia ixx="1.881870e-03" ixy="0" ixz="0" iyy="1.881870e-03" iyz="0" izz="2.682000e-03"/>
    </inertial>
    <visual name="lwr_link_6_visual">
      <origin xyz="0 0 0.033" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.066"/></geometry>
      <material name="lwr_orange"/>
    </visual>
  </link>

  <link name="lwr_link_7">
    <inertial>
      <!-- solid cylinder r = 0.04 m, L = 0.012 m, COM at z = -0.006 m -->
      <origin xyz="0 0 -0.006" rpy="0 0 0"/>
      <mass value="0.11"/>
      <inertia ixx="4.532000e-05" ixy="0" ixz="0" iyy="4.532000e-05" iyz="0" izz="8.800000e-05"/>
    </inertial>
    <visual name="lwr_link_7_visual">
      <origin xyz="0 0 -0.006" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.012"/></geometry>
      <material name="lwr_grey"/>
    </visual>
  </link>

  <joint name="lwr_joint_1" type="revolute">
    <parent link="lwr_base_link"/>
    <child link="lwr_link_1"/>
    <origin xyz="0 0 0.11" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- +-170 deg, 110 deg/s, 176 N*m -->
    <limit lower="-2.9670597284" upper="2.9670597284" velocity="1.9198621772" effort="176"/>
    <dynamics damping="0.1"/>
  </joint>

  <joint name="lwr_joint_2" type="revolute">
    <parent link="lwr_link_1"/>
    <child link="lwr_link_2"/>
    <origin xyz="0 0 0.2005" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <!-- +-120 deg, 110 deg/s, 176 N*m -->
    <limit lower="-2.0943951024" upper="2.0943951024" velocity="1.9198621772" effort="176"/>
    <dynamics damping="0.1"/>
  </joint>

  <joint name="lwr_joint_3" type="revolute">
    <parent link="lwr_link_2"/>
    <child link="lwr_link_3"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- +-170 deg, 128 deg/s, 100 N*m -->
    <limit lower="-2.9670597284" upper="2.9670597284" velocity="2.2340214426" effort="100"/>
    <dynamics damping="0.1"/>
  </joint>

  <joint name="lwr_joint_4" type="revolute">
    <parent link="lwr_link_3"/>
    <child link="lwr_link_4"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- +-120 deg, 128 deg/s, 100 N*m -->
    <limit lower="-2.0943951024" upper="2.0943951024" velocity="2.2340214426" effort="100"/>
    <dynamics damping="0.1"/>
  </joint>

  <joint name="lwr_joint_5" type="revolute">
    <parent link="lwr_link_4"/>
    <child link="lwr_link_5"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- +-170 deg, 204 deg/s, 100 N*m -->
    <limit lower="-2.9670597284" upper="2.9670597284" velocity="3.5604716741" effort="100"/>
    <dynamics damping="0.1"/>
  </joint>

  <joint name="lwr_joint_6" type="revolute">
    <parent link="lwr_link_5"/>
    <child link="lwr_link_6"/>
    <origin xyz="0 0 0.19" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <!-- +-120 deg, 184 deg/s, 38 N*m -->
    <limit lower="-2.0943951024" upper="2.0943951024" velocity="3.2114058237" effort="38"/>
    <dynamics damping="0.1"/>
  </joint>

  <joint name="lwr_joint_7" type="revolute">
    <parent link="lwr_link_6"/>
    <child link="lwr_link_7"/>
    <origin xyz="0 0 0.078" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- +-170 deg, 184 deg/s, 38 N*m -->
    <limit lower="-2.9670597284" upper="2.9670597284" velocity="3.2114058237" effort="38"/>
    <dynamics damping="0.1"/>
  </joint>

  <link name="lwr_handle">
    <inertial>
      <!-- solid cylinder r = 0.03 m, L = 0.1 m, COM at z = 0.05 m -->
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="3.175000e-04" ixy="0" ixz="0" iyy="3.175000e-04" iyz="0" izz="1.350000e-04"/>
    </inertial>
    <visual name="lwr_handle_ft_sensor_visual">
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.03"/></geometry>
      <material name="lwr_grey"/>
    </visual>
    <visual name="lwr_handle_grip_visual">
      <origin xyz="0 0 0.065" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.07"/></geometry>
      <material name="handle_black"/>
    </visual>
  </link>

  <joint name="lwr_handle_joint" type="fixed">
    <parent link="lwr_link_7"/>
    <child link="lwr_handle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <!-- Massless frame body: origin = grasp point E, where the F/T wrench is referred. -->
  <link name="handle_E"/>

  <joint name="handle_E_joint" type="fixed">
    <parent link="lwr_handle"/>
    <child link="handle_E"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>

  <transmission name="lwr_transmission_1">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="lwr_joint_1">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="lwr_motor_1">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>

  <transmission name="lwr_transmission_2">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="lwr_joint_2">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="lwr_motor_2">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>

  <transmission name="lwr_transmission_3">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="lwr_joint_3">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="lwr_motor_3">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>

  <transmission name="lwr_transmission_4">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="lwr_joint_4">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="lwr_motor_4">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>

  <transmission name="lwr_transmission_5">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="lwr_joint_5">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="lwr_motor_5">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>

  <transmission name="lwr_transmission_6">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="lwr_joint_6">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="lwr_motor_6">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>

  <transmission name="lwr_transmission_7">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="lwr_joint_7">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="lwr_motor_7">
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>

</robot>
