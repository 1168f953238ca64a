<?xml version="1.0"?>
<!-- Clearance default humanoid: an HRP-2-class robot written for this project (see README.md).
     About 1.55 m tall, 58 kg, 32 actuated revolute joints (6 per leg, 2 chest, 2 neck, 7 per
     arm, 1 gripper per hand) plus one mimic finger per hand. Collision geometry is made of URDF
     primitives only, so the model needs no file from outside the repository.
     Frames: x forward, y left, z up. At q = 0 the robot stands straight with its arms down and
     the soles 0.805 m below base_link (the pelvis); no two links that are not joined by a joint
     touch. The floating base is added by the loader: there is no floating joint here. -->
<robot name="clearance_humanoid">
  <material name="dark"><color rgba="0.25 0.25 0.28 1"/></material>
  <material name="grey"><color rgba="0.55 0.55 0.58 1"/></material>
  <material name="light"><color rgba="0.85 0.85 0.88 1"/></material>

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.0581333" ixy="0" ixz="0" iyy="0.0346667" iyz="0" izz="0.0666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.18 0.26 0.14"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.18 0.26 0.14"/></geometry>
    </collision>
  </link>

  <link name="r_hip_y_link">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.000533333" ixy="0" ixz="0" iyy="0.000533333" iyz="0" izz="0.0008"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.04"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.04"/></geometry>
    </collision>
  </link>

  <link name="r_hip_r_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00096" ixy="0" ixz="0" iyy="0.00129" iyz="0" izz="0.00129"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.04" length="0.09"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.04" length="0.09"/></geometry>
    </collision>
  </link>

  <link name="r_hip_p_link">
    <inertial>
      <origin xyz="0 0 -0.130069" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.032498" ixy="0" ixz="0" iyy="0.0323718" iyz="0" izz="0.00673701"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.045" length="0.09"/></geometry>
      <material name="light"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.22"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.045" length="0.09"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.22"/></geometry>
    </collision>
  </link>

  <link name="r_knee_link">
    <inertial>
      <origin xyz="0 0 -0.119573" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.0218546" ixy="0" ixz="0" iyy="0.021823" iyz="0" izz="0.00364702"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.05" length="0.09"/></geometry>
      <material name="light"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.22"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.05" length="0.09"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.22"/></geometry>
    </collision>
  </link>

  <link name="r_ankle_p_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.000746667" ixy="0" ixz="0" iyy="0.00064" iyz="0" izz="0.000746667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
    </collision>
  </link>

  <link name="r_ankle_r_link">
    <inertial>
      <origin xyz="0.02 0 -0.0875" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00260313" ixy="0" ixz="0" iyy="0.00735312" iyz="0" izz="0.00965"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 -0.0875" rpy="0 0 0"/>
      <geometry><box size="0.24 0.14 0.035"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0.02 0 -0.0875" rpy="0 0 0"/>
      <geometry><box size="0.24 0.14 0.035"/></geometry>
    </collision>
  </link>

  <link name="l_hip_y_link">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.000533333" ixy="0" ixz="0" iyy="0.000533333" iyz="0" izz="0.0008"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.04"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.04"/></geometry>
    </collision>
  </link>

  <link name="l_hip_r_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00096" ixy="0" ixz="0" iyy="0.00129" iyz="0" izz="0.00129"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.04" length="0.09"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963267949 0"/>
      <geometry><cylinder radius="0.04" length="0.09"/></geometry>
    </collision>
  </link>

  <link name="l_hip_p_link">
    <inertial>
      <origin xyz="0 0 -0.130069" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.032498" ixy="0" ixz="0" iyy="0.0323718" iyz="0" izz="0.00673701"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.045" length="0.09"/></geometry>
      <material name="light"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.22"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.045" length="0.09"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.22"/></geometry>
    </collision>
  </link>

  <link name="l_knee_link">
    <inertial>
      <origin xyz="0 0 -0.119573" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.0218546" ixy="0" ixz="0" iyy="0.021823" iyz="0" izz="0.00364702"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.05" length="0.09"/></geometry>
      <material name="light"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.22"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.05" length="0.09"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.16" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.22"/></geometry>
    </collision>
  </link>

  <link name="l_ankle_p_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.000746667" ixy="0" ixz="0" iyy="0.00064" iyz="0" izz="0.000746667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
    </collision>
  </link>

  <link name="l_ankle_r_link">
    <inertial>
      <origin xyz="0.02 0 -0.0875" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00260313" ixy="0" ixz="0" iyy="0.00735312" iyz="0" izz="0.00965"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 -0.0875" rpy="0 0 0"/>
      <geometry><box size="0.24 0.14 0.035"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0.02 0 -0.0875" rpy="0 0 0"/>
      <geometry><box size="0.24 0.14 0.035"/></geometry>
    </collision>
  </link>

  <link name="chest_y_link">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.00365" ixy="0" ixz="0" iyy="0.00365" iyz="0" izz="0.0048"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.1"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.1"/></geometry>
    </collision>
  </link>

  <link name="chest_link">
    <inertial>
      <origin xyz="-0.01 0 0.18" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.15" ixy="0" ixz="0" iyy="0.115333" iyz="0" izz="0.115333"/>
    </inertial>
    <visual>
      <origin xyz="-0.01 0 0.18" rpy="0 0 0"/>
      <geometry><box size="0.22 0.3 0.3"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="-0.01 0 0.18" rpy="0 0 0"/>
      <geometry><box size="0.22 0.3 0.3"/></geometry>
    </collision>
  </link>

  <link name="neck_y_link">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.000219792" ixy="0" ixz="0" iyy="0.000219792" iyz="0" izz="0.00030625"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.04"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.04"/></geometry>
    </collision>
  </link>

  <link name="head_link">
    <inertial>
      <origin xyz="0.014216 0 0.110444" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.0166608" ixy="0" ixz="-0.000120866" iyy="0.0193971" iyz="0" izz="0.0168646"/>
    </inertial>
    <visual>
      <origin xyz="0.01 0 0.11" rpy="0 0 0"/>
      <geometry><box size="0.19 0.17 0.2"/></geometry>
      <material name="light"/>
    </visual>
    <visual>
      <origin xyz="0.105 0 0.12" rpy="0 0 0"/>
      <geometry><box size="0.05 0.12 0.05"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0.01 0 0.11" rpy="0 0 0"/>
      <geometry><box size="0.19 0.17 0.2"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.105 0 0.12" rpy="0 0 0"/>
      <geometry><box size="0.05 0.12 0.05"/></geometry>
    </collision>
  </link>

  <link name="r_shoulder_p_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00124" ixy="0" ixz="0" iyy="0.0015" iyz="0" izz="0.00124"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.05" length="0.07"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.05" length="0.07"/></geometry>
    </collision>
  </link>

  <link name="r_shoulder_r_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.000648" ixy="0" ixz="0" iyy="0.000648" iyz="0" izz="0.000648"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
  </link>

  <link name="r_shoulder_y_link">
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.00513" ixy="0" ixz="0" iyy="0.00513" iyz="0" izz="0.00162"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.18"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.18"/></geometry>
    </collision>
  </link>

  <link name="r_elbow_link">
    <inertial>
      <origin xyz="0 0 -0.0231405" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00198137" ixy="0" ixz="0" iyy="0.00196324" iyz="0" izz="0.000960382"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.045" length="0.08"/></geometry>
      <material name="light"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.045" length="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry>
    </collision>
  </link>

  <link name="r_wrist_y_link">
    <inertial>
      <origin xyz="0 0 -0.0625" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00120167" ixy="0" ixz="0" iyy="0.00120167" iyz="0" izz="0.00064"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.115"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.115"/></geometry>
    </collision>
  </link>

  <link name="r_wrist_p_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.000196" ixy="0" ixz="0" iyy="0.000196" iyz="0" izz="0.000196"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
    </collision>
  </link>

  <link name="r_wrist_link">
    <inertial>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.00050625" ixy="0" ixz="0" iyy="0.000725" iyz="0" izz="0.00042125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <geometry><box size="0.08 0.045 0.09"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <geometry><box size="0.08 0.045 0.09"/></geometry>
    </collision>
  </link>

  <link name="r_gripper_link">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="5.10417e-05" ixy="0" ixz="0" iyy="4.41667e-05" iyz="0" izz="1.35417e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.02 0.035 0.07"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.02 0.035 0.07"/></geometry>
    </collision>
  </link>

  <link name="r_gripper_mimic_link">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="5.10417e-05" ixy="0" ixz="0" iyy="4.41667e-05" iyz="0" izz="1.35417e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.02 0.035 0.07"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.02 0.035 0.07"/></geometry>
    </collision>
  </link>

  <link name="l_shoulder_p_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00124" ixy="0" ixz="0" iyy="0.0015" iyz="0" izz="0.00124"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.05" length="0.07"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.05" length="0.07"/></geometry>
    </collision>
  </link>

  <link name="l_shoulder_r_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.000648" ixy="0" ixz="0" iyy="0.000648" iyz="0" izz="0.000648"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
  </link>

  <link name="l_shoulder_y_link">
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.00513" ixy="0" ixz="0" iyy="0.00513" iyz="0" izz="0.00162"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.18"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.18"/></geometry>
    </collision>
  </link>

  <link name="l_elbow_link">
    <inertial>
      <origin xyz="0 0 -0.0231405" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00198137" ixy="0" ixz="0" iyy="0.00196324" iyz="0" izz="0.000960382"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.045" length="0.08"/></geometry>
      <material name="light"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267949 0 0"/>
      <geometry><cylinder radius="0.045" length="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry>
    </collision>
  </link>

  <link name="l_wrist_y_link">
    <inertial>
      <origin xyz="0 0 -0.0625" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00120167" ixy="0" ixz="0" iyy="0.00120167" iyz="0" izz="0.00064"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.115"/></geometry>
      <material name="light"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.115"/></geometry>
    </collision>
  </link>

  <link name="l_wrist_p_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.000196" ixy="0" ixz="0" iyy="0.000196" iyz="0" izz="0.000196"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
    </collision>
  </link>

  <link name="l_wrist_link">
    <inertial>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.00050625" ixy="0" ixz="0" iyy="0.000725" iyz="0" izz="0.00042125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <geometry><box size="0.08 0.045 0.09"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.065" rpy="0 0 0"/>
      <geometry><box size="0.08 0.045 0.09"/></geometry>
    </collision>
  </link>

  <link name="l_gripper_link">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="5.10417e-05" ixy="0" ixz="0" iyy="4.41667e-05" iyz="0" izz="1.35417e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.02 0.035 0.07"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.02 0.035 0.07"/></geometry>
    </collision>
  </link>

  <link name="l_gripper_mimic_link">
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="5.10417e-05" ixy="0" ixz="0" iyy="4.41667e-05" iyz="0" izz="1.35417e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.02 0.035 0.07"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><box size="0.02 0.035 0.07"/></geometry>
    </collision>
  </link>

  <joint name="r_hip_y_joint" type="revolute">
    <parent link="base_link"/>
    <child link="r_hip_y_link"/>
    <origin xyz="0 -0.09 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785" upper="0.524" velocity="4" effort="120"/>
  </joint>

  <joint name="r_hip_r_joint" type="revolute">
    <parent link="r_hip_y_link"/>
    <child link="r_hip_r_link"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.611" upper="0.349" velocity="4" effort="200"/>
  </joint>

  <joint name="r_hip_p_joint" type="revolute">
    <parent link="r_hip_r_link"/>
    <child link="r_hip_p_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.182" upper="0.733" velocity="5" effort="220"/>
  </joint>

  <joint name="r_knee_joint" type="revolute">
    <parent link="r_hip_p_link"/>
    <child link="r_knee_link"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.035" upper="2.618" velocity="6" effort="300"/>
  </joint>

  <joint name="r_ankle_p_joint" type="revolute">
    <parent link="r_knee_link"/>
    <child link="r_ankle_p_link"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.309" upper="0.733" velocity="5" effort="200"/>
  </joint>

  <joint name="r_ankle_r_joint" type="revolute">
    <parent link="r_ankle_p_link"/>
    <child link="r_ankle_r_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.349" upper="0.611" velocity="4" effort="150"/>
  </joint>

  <joint name="l_hip_y_joint" type="revolute">
    <parent link="base_link"/>
    <child link="l_hip_y_link"/>
    <origin xyz="0 0.09 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.524" upper="0.785" velocity="4" effort="120"/>
  </joint>

  <joint name="l_hip_r_joint" type="revolute">
    <parent link="l_hip_y_link"/>
    <child link="l_hip_r_link"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.349" upper="0.611" velocity="4" effort="200"/>
  </joint>

  <joint name="l_hip_p_joint" type="revolute">
    <parent link="l_hip_r_link"/>
    <child link="l_hip_p_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.182" upper="0.733" velocity="5" effort="220"/>
  </joint>

  <joint name="l_knee_joint" type="revolute">
    <parent link="l_hip_p_link"/>
    <child link="l_knee_link"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.035" upper="2.618" velocity="6" effort="300"/>
  </joint>

  <joint name="l_ankle_p_joint" type="revolute">
    <parent link="l_knee_link"/>
    <child link="l_ankle_p_link"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.309" upper="0.733" velocity="5" effort="200"/>
  </joint>

  <joint name="l_ankle_r_joint" type="revolute">
    <parent link="l_ankle_p_link"/>
    <child link="l_ankle_r_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.611" upper="0.349" velocity="4" effort="150"/>
  </joint>

  <joint name="chest_y_joint" type="revolute">
    <parent link="base_link"/>
    <child link="chest_y_link"/>
    <origin xyz="0 0 0.11" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785" upper="0.785" velocity="3.5" effort="200"/>
  </joint>

  <joint name="chest_p_joint" type="revolute">
    <parent link="chest_y_link"/>
    <child link="chest_link"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.087" upper="1.047" velocity="3.5" effort="250"/>
  </joint>

  <joint name="neck_y_joint" type="revolute">
    <parent link="chest_link"/>
    <child link="neck_y_link"/>
    <origin xyz="0 0 0.34" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785" upper="0.785" velocity="5" effort="20"/>
  </joint>

  <joint name="neck_p_joint" type="revolute">
    <parent link="neck_y_link"/>
    <child link="head_link"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.524" upper="0.785" velocity="5" effort="20"/>
  </joint>

  <joint name="r_shoulder_p_joint" type="revolute">
    <parent link="chest_link"/>
    <child link="r_shoulder_p_link"/>
    <origin xyz="0 -0.22 0.28" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14" upper="1.047" velocity="4.5" effort="120"/>
  </joint>

  <joint name="r_shoulder_r_joint" type="revolute">
    <parent link="r_shoulder_p_link"/>
    <child link="r_shoulder_r_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.658" upper="0.175" velocity="4.5" effort="120"/>
  </joint>

  <joint name="r_shoulder_y_joint" type="revolute">
    <parent link="r_shoulder_r_link"/>
    <child link="r_shoulder_y_link"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.571" upper="1.571" velocity="4.5" effort="60"/>
  </joint>

  <joint name="r_elbow_joint" type="revolute">
    <parent link="r_shoulder_y_link"/>
    <child link="r_elbow_link"/>
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.53" upper="0.035" velocity="4.5" effort="80"/>
  </joint>

  <joint name="r_wrist_y_joint" type="revolute">
    <parent link="r_elbow_link"/>
    <child link="r_wrist_y_link"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.571" upper="1.571" velocity="5" effort="30"/>
  </joint>

  <joint name="r_wrist_p_joint" type="revolute">
    <parent link="r_wrist_y_link"/>
    <child link="r_wrist_p_link"/>
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.658" upper="1.658" velocity="5" effort="30"/>
  </joint>

  <joint name="r_wrist_r_joint" type="revolute">
    <parent link="r_wrist_p_link"/>
    <child link="r_wrist_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.571" upper="1.571" velocity="5" effort="20"/>
  </joint>

  <joint name="r_gripper_joint" type="revolute">
    <parent link="r_wrist_link"/>
    <child link="r_gripper_link"/>
    <origin xyz="0.025 0 -0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.7" upper="0.18" velocity="3" effort="10"/>
  </joint>

  <joint name="r_gripper_mimic_joint" type="revolute">
    <parent link="r_wrist_link"/>
    <child link="r_gripper_mimic_link"/>
    <origin xyz="-0.025 0 -0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.18" upper="0.7" velocity="3" effort="10"/>
    <mimic joint="r_gripper_joint" multiplier="-1" offset="0"/>
  </joint>

  <joint name="l_shoulder_p_joint" type="revolute">
    <parent link="chest_link"/>
    <child link="l_shoulder_p_link"/>
    <origin xyz="0 0.22 0.28" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14" upper="1.047" velocity="4.5" effort="120"/>
  </joint>

  <joint name="l_shoulder_r_joint" type="revolute">
    <parent link="l_shoulder_p_link"/>
    <child link="l_shoulder_r_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.175" upper="1.658" velocity="4.5" effort="120"/>
  </joint>

  <joint name="l_shoulder_y_joint" type="revolute">
    <parent link="l_shoulder_r_link"/>
    <child link="l_shoulder_y_link"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.571" upper="1.571" velocity="4.5" effort="60"/>
  </joint>

  <joint name="l_elbow_joint" type="revolute">
    <parent link="l_shoulder_y_link"/>
    <child link="l_elbow_link"/>
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.53" upper="0.035" velocity="4.5" effort="80"/>
  </joint>

  <joint name="l_wrist_y_joint" type="revolute">
    <parent link="l_elbow_link"/>
    <child link="l_wrist_y_link"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.571" upper="1.571" velocity="5" effort="30"/>
  </joint>

  <joint name="l_wrist_p_joint" type="revolute">
    <parent link="l_wrist_y_link"/>
    <child link="l_wrist_p_link"/>
    <origin xyz="0 0 -0.15" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.658" upper="1.658" velocity="5" effort="30"/>
  </joint>

  <joint name="l_wrist_r_joint" type="revolute">
    <parent link="l_wrist_p_link"/>
    <child link="l_wrist_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.571" upper="1.571" velocity="5" effort="20"/>
  </joint>

  <joint name="l_gripper_joint" type="revolute">
    <parent link="l_wrist_link"/>
    <child link="l_gripper_link"/>
    <origin xyz="0.025 0 -0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.7" upper="0.18" velocity="3" effort="10"/>
  </joint>

  <joint name="l_gripper_mimic_joint" type="revolute">
    <parent link="l_wrist_link"/>
    <child link="l_gripper_mimic_link"/>
    <origin xyz="-0.025 0 -0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.18" upper="0.7" velocity="3" effort="10"/>
    <mimic joint="l_gripper_joint" multiplier="-1" offset="0"/>
  </joint>

</robot>
