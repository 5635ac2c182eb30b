<?xml version="1.0"?>
<!--
  arm6: a 6-DOF UR5-like serial arm, a conformance-test fixture for Vantage's URDF arm loader.
  Not a real product: shoulder offset along y, elbow offset back along -y, a 0.015 m x offset at
  wrist 1, joint axes along z and y, pitch rpy on two joint origins and a compound rpy
  (roll 0.3, yaw pi/2) on the camera mount. Inertials: uniform solids of each link's main shape.
  camera: body frame x forward (out of the tool flange = wrist_3_link +y), rolled 0.3 rad about it;
  its origin is 0.03 m beyond the flange face.
-->
<robot name="arm6">
  <material name="arm_blue"><color rgba="0.3 0.45 0.7 1"/></material>
  <material name="camera_black"><color rgba="0.1 0.1 0.1 1"/></material>
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.0089583333" ixy="0" ixz="0" iyy="0.0089583333" iyz="0" izz="0.01125"/>
    </inertial>
    <!-- pedestal, z = 0 .. 0.1 -->
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.1"/></geometry>
      <material name="arm_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.075" length="0.1"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.152" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="150" velocity="3.14"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 0 0.005" rpy="0 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.010845625" ixy="0" ixz="0" iyy="0.010845625" iyz="0" izz="0.00781625"/>
    </inertial>
    <!-- shoulder housing around J1, z = -0.07 .. 0.08 -->
    <visual>
      <origin xyz="0 0 0.005" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.15"/></geometry>
      <material name="arm_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.005" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.15"/></geometry>
    </collision>
    <!-- shoulder boss towards J2 (y = 0.02 .. 0.14) -->
    <visual>
      <origin xyz="0 0.08 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
      <material name="arm_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0.08 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0.138 0" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="0.5" effort="150" velocity="3.14"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="0 0 0.21" rpy="0 0 0"/>
      <mass value="8.4"/>
      <inertia ixx="0.1298325" ixy="0" ixz="0" iyy="0.1298325" iyz="0" izz="0.012705"/>
    </inertial>
    <!-- upper-arm tube along z, 0 .. 0.42 -->
    <visual>
      <origin xyz="0 0 0.21" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.42"/></geometry>
      <material name="arm_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.21" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.42"/></geometry>
    </collision>
    <!-- J2 hub -->
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
      <material name="arm_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>

  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 -0.12 0.42" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.8" upper="2.8" effort="150" velocity="3.14"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="forearm_link">
    <inertial>
      <origin xyz="0 0 0.195" rpy="0 0 0"/>
      <mass value="2.3"/>
      <inertia ixx="0.0244934667" ixy="0" ixz="0" iyy="0.0244934667" iyz="0" izz="0.0020286"/>
    </inertial>
    <!-- forearm tube along z, 0.02 .. 0.37 -->
    <visual>
      <origin xyz="0 0 0.195" rpy="0 0 0"/>
      <geometry><cylinder radius="0.042" length="0.35"/></geometry>
      <material name="arm_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.195" rpy="0 0 0"/>
      <geometry><cylinder radius="0.042" length="0.35"/></geometry>
    </collision>
    <!-- elbow hub around J3 (y = -0.02 .. 0.10) -->
    <visual>
      <origin xyz="0 0.04 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.055" length="0.12"/></geometry>
      <material name="arm_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0.04 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.055" length="0.12"/></geometry>
    </collision>
  </link>

  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="0.015 0 0.39" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="28" velocity="3.2"/>
    <dynamics damping="0.2" friction="0"/>
  </joint>
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 0.045 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00217" ixy="0" ixz="0" iyy="0.00096" iyz="0" izz="0.00217"/>
    </inertial>
    <!-- wrist-1 housing along y, y = -0.02 .. 0.11 -->
    <visual>
      <origin xyz="0 0.045 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.13"/></geometry>
      <material name="arm_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0.045 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.13"/></geometry>
    </collision>
  </link>

  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0.093 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="28" velocity="3.2"/>
    <dynamics damping="0.2" friction="0"/>
  </joint>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00217" ixy="0" ixz="0" iyy="0.00217" iyz="0" izz="0.00096"/>
    </inertial>
    <!-- wrist-2 housing along z, z = -0.02 .. 0.11 -->
    <visual>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.13"/></geometry>
      <material name="arm_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.13"/></geometry>
    </collision>
  </link>

  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.095" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="28" velocity="3.2"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0.05 0" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.000175" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.000175"/>
    </inertial>
    <!-- tool flange along y, y = 0.02 .. 0.08 (flange face at y = 0.08) -->
    <visual>
      <origin xyz="0 0.05 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.06"/></geometry>
      <material name="arm_blue"/>
    </visual>
    <collision>
      <origin xyz="0 0.05 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.06"/></geometry>
    </collision>
  </link>

  <!-- camera x = wrist_3_link +y (out of the tool); R = Rz(pi/2) Ry(0) Rx(0.3) -->
  <joint name="camera_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="camera"/>
    <origin xyz="0 0.11 0" rpy="0.3 0 1.5707963267948966"/>
  </joint>
  <link name="camera">
    <inertial>
      <origin xyz="-0.02 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="7.27083e-05" ixy="0" ixz="0" iyy="8.5417e-06" iyz="0" izz="7.08333e-05"/>
    </inertial>
    <!-- camera body behind the optical centre, x = -0.03 .. -0.01 (back face on the flange face at x = -0.03) -->
    <visual>
      <origin xyz="-0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.09 0.025"/></geometry>
      <material name="camera_black"/>
    </visual>
    <collision>
      <origin xyz="-0.02 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.09 0.025"/></geometry>
    </collision>
  </link>

</robot>
