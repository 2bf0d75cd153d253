<?xml version="1.0"?>
<!-- config/pendulum.urdf with the paper's modelling error: I = 1.2 kg·m² about the axis (the centre
     of mass's own inertia about y 0.2 kg·m² more), mgl = 1.0 N·m and b = 1.0 N·m·s/rad unchanged.
     The simulated arm of config/paper-urdf.yaml's Tables II and IV (arm.plant_urdf). -->
<robot name="pendulum_heavy">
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
      <inertia ixx="1.1896088889720178" ixy="0" ixz="0" iyy="1.1896088889720178" iyz="0" izz="0.001"/>
    </inertial>
  </link>
</robot>
