<?xml version="1.0"?>
<!-- A Pioneer-2DX-like differential-drive robot (ActivMedia Pioneer 2-DX: body about
     44 x 38 cm, 9 kg, wheels 19.5 cm in diameter on a 33 cm track, rear castor).
     Frame: x forward, y left, z up; the base origin is the midpoint of the wheel axle
     at wheel-centre height. Inertias are those of solid boxes, cylinders and spheres of
     the stated masses. The castor is a fixed low-friction sphere (its friction is set
     from robot/robot.py), which is how a swivel castor is usually modelled in Bullet. -->
<robot name="pioneer2dx">
  <material name="body_grey"><color rgba="0.35 0.35 0.38 1"/></material>
  <material name="tyre_black"><color rgba="0.05 0.05 0.05 1"/></material>

  <link name="base_link">
    <inertial>
      <origin xyz="-0.04 0 0.09"/>
      <mass value="8.0"/>
      <!-- solid box 0.44 x 0.28 x 0.18: I = m/12 (b^2 + c^2) -->
      <inertia ixx="0.0739" ixy="0" ixz="0" iyy="0.1507" iyz="0" izz="0.1813"/>
    </inertial>
    <visual>
      <origin xyz="-0.04 0 0.09"/>
      <geometry><box size="0.44 0.28 0.18"/></geometry>
      <material name="body_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.04 0 0.09"/>
      <geometry><box size="0.44 0.28 0.18"/></geometry>
    </collision>
  </link>

  <link name="left_wheel">
    <inertial>
      <mass value="0.5"/>
      <!-- cylinder r 0.0975, h 0.05, axis along y after the joint rotation -->
      <inertia ixx="0.00129" ixy="0" ixz="0" iyy="0.00238" iyz="0" izz="0.00129"/>
    </inertial>
    <visual>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.05"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <!-- A sphere of the wheel's radius touches the floor at one point, so the tyre
         rolls without the scrubbing of a flat cylinder's two rim contacts. -->
    <collision>
      <geometry><sphere radius="0.0975"/></geometry>
    </collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="0 0.165 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="right_wheel">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.00129" ixy="0" ixz="0" iyy="0.00238" iyz="0" izz="0.00129"/>
    </inertial>
    <visual>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.05"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <!-- A sphere of the wheel's radius touches the floor at one point, so the tyre
         rolls without the scrubbing of a flat cylinder's two rim contacts. -->
    <collision>
      <geometry><sphere radius="0.0975"/></geometry>
    </collision>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="0 -0.165 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="castor">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="0.00011" ixy="0" ixz="0" iyy="0.00011" iyz="0" izz="0.00011"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.0375"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.0375"/></geometry>
    </collision>
  </link>
  <joint name="castor_joint" type="fixed">
    <parent link="base_link"/>
    <child link="castor"/>
    <!-- sphere bottom on the floor: wheel-centre height 0.0975 minus radius 0.0375 -->
    <origin xyz="-0.20 0 -0.06"/>
  </joint>

  <!-- Camera mount: the optical centre, looking along +x, at the front top of the body. -->
  <link name="camera_link">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/>
    </inertial>
  </link>
  <joint name="camera_joint" type="fixed">
    <parent link="base_link"/>
    <child link="camera_link"/>
    <origin xyz="0.17 0 0.22"/>
  </joint>
</robot>
