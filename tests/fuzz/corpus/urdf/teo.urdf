<?xml version="1.0"?>
<!-- TEO humanoid, torso and right arm: the cgda project's own minimal model.
     Joint origins, axes and limits are TEO's kinematic facts (see README.md in
     this folder for where each number came from); masses and inertias are
     this project's own rough estimates (uniform rods and boxes), used only by
     the Simbody system, never by the kinematics. No meshes: the tools (brush,
     iron) and their frames belong to the world descriptions in ../worlds/. -->
<robot name="teo_cgda">
  <!-- Root: the waist frame (x forward, y to the robot's left, z up). -->
  <link name="waist">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="8.0"/>
      <inertia ixx="0.060" ixy="0" ixz="0" iyy="0.060" iyz="0" izz="0.080"/>
    </inertial>
  </link>

  <link name="waist_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/>
    </inertial>
  </link>

  <joint name="waist_yaw" type="revolute">
    <parent link="waist"/>
    <child link="waist_yaw_link"/>
    <origin xyz="0 0 0.1932" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.0349802464" upper="0.8080874437" effort="30" velocity="3"/>
  </joint>

  <!-- The trunk: carries both shoulders and the head. -->
  <link name="waist_pitch_link">
    <inertial>
      <origin xyz="0.03 0 0.22" rpy="0 0 0"/>
      <mass value="12.0"/>
      <inertia ixx="0.400" ixy="0" ixz="0" iyy="0.300" iyz="0" izz="0.250"/>
    </inertial>
  </link>

  <joint name="waist_pitch" type="revolute">
    <parent link="waist_yaw_link"/>
    <child link="waist_pitch_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5777776438" upper="0.1762782545" effort="30" velocity="3"/>
  </joint>

  <link name="r_shoulder_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/>
    </inertial>
  </link>

  <joint name="r_shoulder_pitch" type="revolute">
    <parent link="waist_pitch_link"/>
    <child link="r_shoulder_pitch_link"/>
    <origin xyz="0 -0.34692 0.305" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.785398163397" upper="1.2217304764" effort="30" velocity="3"/>
  </joint>

  <link name="r_shoulder_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/>
    </inertial>
  </link>

  <joint name="r_shoulder_roll" type="revolute">
    <parent link="r_shoulder_pitch_link"/>
    <child link="r_shoulder_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2217304764" upper="0.261799387799" effort="30" velocity="3"/>
  </joint>

  <!-- Upper arm: a 0.329 m rod from the shoulder to the elbow. -->
  <link name="r_shoulder_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.165" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.0165" ixy="0" ixz="0" iyy="0.0165" iyz="0" izz="0.0010"/>
    </inertial>
  </link>

  <joint name="r_shoulder_yaw" type="revolute">
    <parent link="r_shoulder_roll_link"/>
    <child link="r_shoulder_yaw_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.174532925199" upper="1.308996939" effort="30" velocity="3"/>
  </joint>

  <!-- Forearm: a 0.202 m rod from the elbow to the wrist. -->
  <link name="r_elbow_pitch_link">
    <inertial>
      <origin xyz="0 0 -0.10" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0042" ixy="0" ixz="0" iyy="0.0042" iyz="0" izz="0.0006"/>
    </inertial>
  </link>

  <joint name="r_elbow_pitch" type="revolute">
    <parent link="r_shoulder_yaw_link"/>
    <child link="r_elbow_pitch_link"/>
    <origin xyz="0 0 -0.32901" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.174532925199" upper="1.74532925199" effort="30" velocity="3"/>
  </joint>

  <link name="r_wrist_yaw_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/>
    </inertial>
  </link>

  <joint name="r_wrist_yaw" type="revolute">
    <parent link="r_elbow_pitch_link"/>
    <child link="r_wrist_yaw_link"/>
    <origin xyz="0 0 -0.202" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="30" velocity="3"/>
  </joint>

  <!-- Wrist, force/torque sensor and hand: the tools attach to this link. -->
  <link name="r_wrist_pitch_link">
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.0012" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="0.0006"/>
    </inertial>
  </link>

  <joint name="r_wrist_pitch" type="revolute">
    <parent link="r_wrist_yaw_link"/>
    <child link="r_wrist_pitch_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174532925199" upper="1.74532925199" effort="30" velocity="3"/>
  </joint>
</robot>
