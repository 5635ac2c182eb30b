<?xml version="1.0"?>
<!--
  Barrett WAM 7-DOF arm with a Barrett-hand-sized end effector and a palm depth camera (Vantage).

  Kinematics: Barrett's standard DH parameters (T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)):
    a     = [0, 0, 0.045, -0.045, 0, 0, 0] m
    d     = [0, 0, 0.55, 0, 0.3, 0, 0.0609] m
    alpha = [-pi/2, pi/2, -pi/2, pi/2, -pi/2, pi/2, 0], theta offsets 0.
  Written in the modified-DH grouping: origin of joint i = Tx(a_(i-1)) Rx(alpha_(i-1)) Tz(d_i)
  (a_0 = alpha_0 = 0), axis "0 0 1". Hence, for every q,
    T(wam_base, wam_link7) = T_1(q_1) ... T_7(q_7)   (the full standard-DH product; a_7 = alpha_7 = 0)
  and the frame of wam_link(i) = DH frame i * (Tx(a_i) Rx(alpha_i))^-1 (on joint i's axis).
  wam_base is Barrett's base frame 0: origin at the J1/J2 intersection (the shoulder), z up along J1.
  The physical mounting face of the base is 0.346 m below it (z = -0.346).

  Limits: Barrett WAM joint ranges (rad); velocity/effort are conservative planning values.
  Inertials of wam_link1..7: Barrett's inertial specification (Sept 2008) as shipped in libbarrett
  config/wam7w.conf, re-expressed from DH frame i into these link frames. wam_base, hand and camera
  inertials are nominal (uniform solids of their collision shapes).
  Geometry: URDF primitives approximating the real links; visual = collision.
-->
<robot name="wam7">
  <material name="wam_grey"><color rgba="0.75 0.75 0.75 1"/></material>
  <material name="wam_dark"><color rgba="0.35 0.35 0.35 1"/></material>
  <material name="bhand"><color rgba="0.55 0.55 0.6 1"/></material>
  <material name="camera_black"><color rgba="0.1 0.1 0.1 1"/></material>
  <!-- Base frame 0: at the shoulder (J1/J2 intersection), z up along J1. Fix it to the world with the base pose. -->
  <link name="wam_base">
    <inertial>
      <origin xyz="0 0 -0.266" rpy="0 0 0"/>
      <mass value="9.97"/>
      <inertia ixx="0.0691253333" ixy="0" ixz="0" iyy="0.0691253333" iyz="0" izz="0.095712"/>
    </inertial>
    <!-- base housing: mounting face at z = -0.346 (0.346 m below the shoulder), top at z = -0.186 -->
    <visual>
      <origin xyz="0 0 -0.266" rpy="0 0 0"/>
      <geometry><box size="0.24 0.24 0.16"/></geometry>
      <material name="wam_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.266" rpy="0 0 0"/>
      <geometry><box size="0.24 0.24 0.16"/></geometry>
    </collision>
  </link>

  <!-- The pedestal the base stands on: 0.4 m, so that the shoulder is 0.746 m above the floor
       (a table-top mount). Its foot is 0.746 m below the shoulder: robot_base_pose z = 0.746 puts
       it on the floor. Remove this link and joint to mount the base itself. -->
  <joint name="wam_pedestal_mount" type="fixed">
    <parent link="wam_base"/>
    <child link="wam_pedestal"/>
    <origin xyz="0 0 -0.546" rpy="0 0 0"/>
  </joint>
  <link name="wam_pedestal">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="20.0"/>
      <inertia ixx="0.4167" ixy="0" ixz="0" iyy="0.4167" iyz="0" izz="0.3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3 0.3 0.4"/></geometry>
      <material name="wam_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3 0.3 0.4"/></geometry>
    </collision>
  </link>

  <!-- J1 base_yaw: origin = Tx(a_0) Rx(alpha_0) Tz(d_1) with a_0 = 0, alpha_0 = 0, d_1 = 0 -->
  <joint name="wam_j1" type="revolute">
    <parent link="wam_base"/>
    <child link="wam_link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="60" velocity="2"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="wam_link1">
    <inertial>
      <origin xyz="-0.00443 -0.00066 -0.12189" rpy="0 0 0"/>
      <mass value="10.7677"/>
      <inertia ixx="0.13488033" ixy="-0.00012485" ixz="0.00213041" iyy="0.0904633" iyz="-0.00068555" izz="0.11328369"/>
    </inertial>
    <!-- shoulder-yaw housing around the J1 axis, z = -0.186 .. -0.13 (kept below the upper arm at the J2 limits) -->
    <visual>
      <origin xyz="0 0 -0.158" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.056"/></geometry>
      <material name="wam_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.158" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.056"/></geometry>
    </collision>
    <!-- J2 yoke plate, +y side of the shoulder-pitch hub (|y| = 0.10 .. 0.13) -->
    <visual>
      <origin xyz="0 0.115 -0.065" rpy="0 0 0"/>
      <geometry><box size="0.14 0.03 0.13"/></geometry>
      <material name="wam_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0.115 -0.065" rpy="0 0 0"/>
      <geometry><box size="0.14 0.03 0.13"/></geometry>
    </collision>
    <!-- J2 yoke plate, -y side -->
    <visual>
      <origin xyz="0 -0.115 -0.065" rpy="0 0 0"/>
      <geometry><box size="0.14 0.03 0.13"/></geometry>
      <material name="wam_grey"/>
    </visual>
    <collision>
      <origin xyz="0 -0.115 -0.065" rpy="0 0 0"/>
      <geometry><box size="0.14 0.03 0.13"/></geometry>
    </collision>
  </link>

  <!-- J2 shoulder_pitch: origin = Tx(a_1) Rx(alpha_1) Tz(d_2) with a_1 = 0, alpha_1 = -pi/2, d_2 = 0 -->
  <joint name="wam_j2" type="revolute">
    <parent link="wam_link1"/>
    <child link="wam_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="60" velocity="2"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="wam_link2">
    <inertial>
      <origin xyz="-0.00237 -0.01542 0.03106" rpy="0 0 0"/>
      <mass value="3.8749"/>
      <inertia ixx="0.02140958" ixy="-2.461e-05" ixz="0.00027172" iyy="0.01558906" iyz="0.0018192" izz="0.01377875"/>
    </inertial>
    <!-- shoulder-pitch hub around the J2 axis (this frame's z) -->
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.2"/></geometry>
      <material name="wam_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.2"/></geometry>
    </collision>
  </link>

  <!-- J3 shoulder_yaw: origin = Tx(a_2) Rx(alpha_2) Tz(d_3) with a_2 = 0, alpha_2 = pi/2, d_3 = 0.55 -->
  <joint name="wam_j3" type="revolute">
    <parent link="wam_link2"/>
    <child link="wam_link3"/>
    <origin xyz="0 -0.55 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="45" velocity="2"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="wam_link3">
    <inertial>
      <origin xyz="0.00674 3e-05 -0.20751" rpy="0 0 0"/>
      <mass value="1.8023"/>
      <inertia ixx="0.05911077" ixy="7.38e-06" ixz="0.00249612" iyy="0.05927043" iyz="1.767e-05" izz="0.0032455"/>
    </inertial>
    <!-- upper-arm tube along the J3 axis, from above the shoulder hub (z = -0.46) to below the elbow (z = -0.05) -->
    <visual>
      <origin xyz="0 0 -0.255" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.41"/></geometry>
      <material name="wam_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.255" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.41"/></geometry>
    </collision>
  </link>

  <!-- J4 elbow_pitch: origin = Tx(a_3) Rx(alpha_3) Tz(d_4) with a_3 = 0.045, alpha_3 = -pi/2, d_4 = 0 -->
  <joint name="wam_j4" type="revolute">
    <parent link="wam_link3"/>
    <child link="wam_link4"/>
    <origin xyz="0.045 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.9" upper="3.1" effort="30" velocity="2"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="wam_link4">
    <inertial>
      <origin xyz="-0.03946592 -0.11927695 6.822e-05" rpy="0 0 0"/>
      <mass value="2.17266212"/>
      <inertia ixx="0.01067491" ixy="0.00135557" ixz="4.503e-05" iyy="0.00282036" iyz="0.00011002" izz="0.01058659"/>
    </inertial>
    <!-- elbow: covers the J4 hub and the offset (a = 0.045) between the upper-arm and forearm axes -->
    <visual>
      <origin xyz="-0.0225 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.075"/></geometry>
      <material name="wam_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.0225 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.075"/></geometry>
    </collision>
    <!-- forearm tube along the J5 axis (x = -0.045, towards -y), y = -0.06 .. -0.24 -->
    <visual>
      <origin xyz="-0.045 -0.15 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.18"/></geometry>
      <material name="wam_grey"/>
    </visual>
    <collision>
      <origin xyz="-0.045 -0.15 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.18"/></geometry>
    </collision>
  </link>

  <!-- J5 wrist_yaw: origin = Tx(a_4) Rx(alpha_4) Tz(d_5) with a_4 = -0.045, alpha_4 = pi/2, d_5 = 0.3 -->
  <joint name="wam_j5" type="revolute">
    <parent link="wam_link4"/>
    <child link="wam_link5"/>
    <origin xyz="-0.045 -0.3 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.76" upper="1.24" effort="10" velocity="3"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="wam_link5">
    <inertial>
      <origin xyz="5.483e-05 0.00148493 -0.02886286" rpy="0 0 0"/>
      <mass value="0.35655692"/>
      <inertia ixx="0.00037112" ixy="-3e-08" ixz="8e-08" iyy="0.00038209" iyz="1.613e-05" izz="0.00019434"/>
    </inertial>
    <!-- wrist-yaw housing below the wrist centre, z = -0.075 .. -0.045 (clears the flange at J6 = +-1.6) -->
    <visual>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.03"/></geometry>
      <material name="wam_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.03"/></geometry>
    </collision>
  </link>

  <!-- J6 wrist_pitch: origin = Tx(a_5) Rx(alpha_5) Tz(d_6) with a_5 = 0, alpha_5 = -pi/2, d_6 = 0 -->
  <joint name="wam_j6" type="revolute">
    <parent link="wam_link5"/>
    <child link="wam_link6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6" upper="1.6" effort="10" velocity="3"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="wam_link6">
    <inertial>
      <origin xyz="-5.923e-05 -0.02419052 -0.01686123" rpy="0 0 0"/>
      <mass value="0.40915886"/>
      <inertia ixx="0.00054889" ixy="1e-07" ixz="1.9e-07" iyy="0.00045133" iyz="4.43e-05" izz="0.00023846"/>
    </inertial>
    <!-- wrist-pitch hub at the wrist centre, shifted towards the tool (-y) -->
    <visual>
      <origin xyz="0 -0.01 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="wam_grey"/>
    </visual>
    <collision>
      <origin xyz="0 -0.01 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>

  <!-- J7 palm_yaw: origin = Tx(a_6) Rx(alpha_6) Tz(d_7) with a_6 = 0, alpha_6 = pi/2, d_7 = 0.0609 -->
  <joint name="wam_j7" type="revolute">
    <parent link="wam_link6"/>
    <child link="wam_link7"/>
    <origin xyz="0 -0.0609 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="5" velocity="3"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="wam_link7">
    <inertial>
      <origin xyz="0.00014836 7.252e-05 -0.00335185" rpy="0 0 0"/>
      <mass value="0.0754827"/>
      <inertia ixx="3.911e-05" ixy="1.9e-07" ixz="0" iyy="3.877e-05" iyz="0" izz="7.614e-05"/>
    </inertial>
    <!-- tool flange (palm-yaw output plate), z = -0.02 .. 0 -->
    <visual>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry>
      <material name="wam_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry>
    </collision>
  </link>

  <!-- Hand, rigidly on the tool flange (wam_link7 = DH frame 7, z out of the flange). -->
  <joint name="wam_hand_joint" type="fixed">
    <parent link="wam_link7"/>
    <child link="hand"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00336" ixy="0" ixz="0" iyy="0.00336" iyz="0" izz="0.00384"/>
    </inertial>
    <!-- Barrett-hand envelope (BH8-280, fingers closed): 0.16 m across, 0.12 m from the flange (palm/finger surface at z = 0.12) -->
    <visual>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.12"/></geometry>
      <material name="bhand"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.12"/></geometry>
    </collision>
  </link>

  <!-- Palm depth camera. Body frame: x forward = hand/wam_link7 z (out of the palm), y left, z up.
       rpy = Ry(-pi/2): x_cam = z_7, y_cam = y_7, z_cam = -x_7; origin 0.03 m beyond the hand surface. -->
  <joint name="wam_camera_joint" type="fixed">
    <parent link="hand"/>
    <child link="camera"/>
    <origin xyz="0 0 0.15" rpy="0 -1.5707963267948966 0"/>
  </joint>
  <link name="camera">
    <inertial>
      <origin xyz="-0.02 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="7.27083e-05" ixy="0" ixz="0" iyy="8.5417e-06" iyz="0" izz="7.08333e-05"/>
    </inertial>
    <!-- depth-camera body behind the optical centre: x = -0.03 .. -0.01 (its back face rests on the hand surface; 0.01 m clear of the origin) -->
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