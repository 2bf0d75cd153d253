<?xml version="1.0"?>
<!-- The paper's pendulum (docs/paper-reproduction.md, eq. 1) as a URDF: one revolute joint about y,
     I = 1.0 kg·m² about the axis, mgl = 1.0 N·m under g = 9.81 m/s², viscous damping b = 1.0 N·m·s/rad.
     A mass of 1 kg at l = 1/9.81 m below the axis (m·g·l = 1.0 N·m) whose own inertia about y through
     the centre of mass is 1 − l² kg·m², so that the total about the axis is 1.0 kg·m².
     At q = 0 it hangs straight down; the holding torque is mgl·sin q. -->
<robot name="pendulum">
  <link name="base_link"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="pendulum"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="10.0" effort="100.0"/>
    <dynamics damping="1.0" friction="0.0"/>
  </joint>
  <link name="pendulum">
    <inertial>
      <origin xyz="0 0 -0.1019367991845056" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.9896088889720178" ixy="0" ixz="0" iyy="0.9896088889720178" iyz="0" izz="0.001"/>
    </inertial>
  </link>
</robot>
