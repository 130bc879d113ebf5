<?xml version="1.0"?>
<!--
  A UR5-class six-joint arm: the Universal Robots UR5e built from the manufacturer's published
  parameters, for the chain components (components/chain) and the graphs in this folder.

  Source of the kinematics and the mass data: Universal Robots, "DH Parameters for calculations
  of kinematics and dynamics" (universal-robots.com, support article; the UR5e table): the
  standard Denavit-Hartenberg parameters (a, d, alpha; theta = joint angle) and, per link, the
  mass and the centre of mass in that link's DH frame:
      joint  a [m]     d [m]    alpha   | link  mass [kg]  centre of mass [m]
      1      0         0.1625   pi/2    | 1     3.761      (0, -0.02561, 0.00193)
      2     -0.425     0        0       | 2     8.058      (0.2125, 0, 0.11336)
      3     -0.3922    0        0       | 3     2.846      (0.15, 0, 0.0265)
      4      0         0.1333   pi/2    | 4     1.37       (0, -0.0018, 0.01634)
      5      0         0.0997  -pi/2    | 5     1.3        (0, 0.0018, 0.01634)
      6      0         0.0996   0       | 6     0.365      (0, 0, -0.001159)
  Joint limits: UR5e User Manual (all joints +-360 deg, +-180 deg/s); effort: Universal Robots,
  "Max. joint torques" (support article): 150 N*m for the size-3 joints (base, shoulder, elbow),
  28 N*m for the size-1 wrist joints.

  Not published, assumed here: the inertia tensors. UR calls the UR5e's negligible, but with
  none the wrist-3 link (centre of mass on its own axis) would give the bare arm a singular mass
  matrix, so each link gets the inertia of a uniform solid cylinder about its centre of mass
  (radius r, length l, axis along the link): link 1 r 0.06 l 0.15 along z1; link 2 r 0.054
  l 0.425 along x2; link 3 r 0.04 l 0.3922 along x3; links 4, 5 r 0.045 l 0.12 along z4, z5;
  link 6 r 0.045 l 0.05 along z6 (I_axis = m r^2/2, I_perp = m (3 r^2 + l^2)/12).

  Structure: DH's T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i) is a revolute joint about z
  (joint i, into the massless frame axis_i) followed by a fixed joint whose origin is
  xyz = (a_i, 0, d_i), rpy = (alpha_i, 0, 0) (into link_i, the DH frame i). So each link_i is
  exactly UR's DH frame i and carries UR's numbers as published. base_link is DH frame 0 (UR's
  controller "base" frame is this one turned by pi about z); tool0 is DH frame 6 (the flange).
  The motors, gears, encoders and friction are in robot.yaml beside this file.
-->
<robot name="ur5e">
  <link name="base_link"/>

  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="axis1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.141592653589793"/>
  </joint>
  <link name="axis1"/>
  <joint name="dh1" type="fixed">
    <parent link="axis1"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1625" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 -0.02561 0.00193" rpy="0 0 0"/>
      <mass value="3.761"/>
      <inertia ixx="0.0104368" ixy="0" ixz="0" iyy="0.0104368" iyz="0" izz="0.0067698"/>
    </inertial>
  </link>

  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="link1"/>
    <child link="axis2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.141592653589793"/>
  </joint>
  <link name="axis2"/>
  <joint name="dh2" type="fixed">
    <parent link="axis2"/>
    <child link="link2"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.2125 0 0.11336" rpy="0 0 0"/>
      <mass value="8.058"/>
      <inertia ixx="0.0117486" ixy="0" ixz="0" iyy="0.127164" iyz="0" izz="0.127164"/>
    </inertial>
  </link>

  <joint name="elbow_joint" type="revolute">
    <parent link="link2"/>
    <child link="axis3"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.141592653589793"/>
  </joint>
  <link name="axis3"/>
  <joint name="dh3" type="fixed">
    <parent link="axis3"/>
    <child link="link3"/>
    <origin xyz="-0.3922 0 0" rpy="0 0 0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.15 0 0.0265" rpy="0 0 0"/>
      <mass value="2.846"/>
      <inertia ixx="0.0022768" ixy="0" ixz="0" iyy="0.0376196" iyz="0" izz="0.0376196"/>
    </inertial>
  </link>

  <joint name="wrist_1_joint" type="revolute">
    <parent link="link3"/>
    <child link="axis4"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.141592653589793"/>
  </joint>
  <link name="axis4"/>
  <joint name="dh4" type="fixed">
    <parent link="axis4"/>
    <child link="link4"/>
    <origin xyz="0 0 0.1333" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 -0.0018 0.01634" rpy="0 0 0"/>
      <mass value="1.37"/>
      <inertia ixx="0.00233756" ixy="0" ixz="0" iyy="0.00233756" iyz="0" izz="0.00138713"/>
    </inertial>
  </link>

  <joint name="wrist_2_joint" type="revolute">
    <parent link="link4"/>
    <child link="axis5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.141592653589793"/>
  </joint>
  <link name="axis5"/>
  <joint name="dh5" type="fixed">
    <parent link="axis5"/>
    <child link="link5"/>
    <origin xyz="0 0 0.0997" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 0.0018 0.01634" rpy="0 0 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.00221813" ixy="0" ixz="0" iyy="0.00221813" iyz="0" izz="0.00131625"/>
    </inertial>
  </link>

  <joint name="wrist_3_joint" type="revolute">
    <parent link="link5"/>
    <child link="axis6"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.141592653589793"/>
  </joint>
  <link name="axis6"/>
  <joint name="dh6" type="fixed">
    <parent link="axis6"/>
    <child link="link6"/>
    <origin xyz="0 0 0.0996" rpy="0 0 0"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0 0 -0.001159" rpy="0 0 0"/>
      <mass value="0.365"/>
      <inertia ixx="0.000260823" ixy="0" ixz="0" iyy="0.000260823" iyz="0" izz="0.000369562"/>
    </inertial>
  </link>

  <joint name="flange" type="fixed">
    <parent link="link6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
