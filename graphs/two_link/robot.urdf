<?xml version="1.0"?>
<!--
  The two-link elbow manipulator of Fateh & Izadbakhsh, "Robust Control of a High-Speed
  Manipulator in State Space", Table I (l1 = l2 = 1 m, m1 = m2 = 1 kg), as a URDF for the chain
  components (components/chain). It is the hand-written model of components/dynamics/two_link_arm
  with its default mass model, `point`: each link's whole mass sits at the link's far end and the
  link has no rotational inertia, which is what the <inertial> blocks below say (centre of mass
  at x = l in the link frame, all six inertia entries zero).

  Frames follow the URDF habit of z up: the arm moves in the base's x-z plane, gravity is -z.
  Both joints turn about -y, so a positive angle lifts the link from +x towards +z; joint 1 is
  measured from the horizontal and joint 2 relative to link 1, exactly the angles of the
  hand-written model (whose plane is x-y with y up). The tool frame is the tip of link 2.

  Limits: +-pi on both joints (the paper has none; the trajectories stay far inside). effort is
  the Table I motor's stall torque at the 24 V supply, (Km/r) V/R = 1 N*m/A x 240 A = 240 N*m, and
  velocity its no-load speed at the load, r V/Kb = 24 rad/s. The motors themselves are in
  robot_chain.yaml beside this file.
-->
<robot name="two_link">
  <link name="base"/>

  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="240" velocity="24"/>
  </joint>

  <link name="link1">
    <inertial>
      <origin xyz="1 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>

  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="240" velocity="24"/>
  </joint>

  <link name="link2">
    <inertial>
      <origin xyz="1 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>

  <joint name="tool_joint" type="fixed">
    <parent link="link2"/>
    <child link="tool"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
  </joint>

  <link name="tool"/>
</robot>
