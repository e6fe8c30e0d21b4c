<?xml version="1.0"?>
<!-- nnmlab David-like 4-DOF right arm (no hammer). Sources of every number: README.md in this folder.
     Frames: base frame at the shoulder centre, x forward, y to the robot's left, z up; every link frame at its
     joint with the base frame's orientation at zero configuration (arm hanging straight down).
     Joint effort/velocity limits are estimates (README.md); meshes are illustrative shapes, not CAD. -->
<robot name="david_arm">
  <material name="torso_grey"><color rgba="0.30 0.32 0.36 1"/></material>
  <material name="drive_grey"><color rgba="0.55 0.58 0.62 1"/></material>
  <material name="shell_white"><color rgba="0.88 0.88 0.86 1"/></material>
  <material name="glove_black"><color rgba="0.18 0.18 0.20 1"/></material>

  <!-- Torso / shoulder mount, fixed to the world; massless (the root link carries no inertia). -->
  <link name="base_link">
    <visual>
      <geometry><mesh filename="torso.obj"/></geometry>
      <material name="torso_grey"/>
    </visual>
  </link>

  <!-- q1 (R1-S1) shoulder flexion: positive swings the arm forward. -->
  <joint name="shoulder_1" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_1_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.50098315672" upper="2.37364778271" effort="67" velocity="8"/>
  </joint>
  <link name="shoulder_1_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/>
    </inertial>
    <visual>
      <geometry><mesh filename="shoulder_1.obj"/></geometry>
      <material name="drive_grey"/>
    </visual>
  </link>

  <!-- q2 (R2-S2) shoulder abduction: positive raises the arm outward, away from the body (-y). -->
  <joint name="shoulder_2" type="revolute">
    <parent link="shoulder_1_link"/>
    <child link="shoulder_2_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="2.98451302091" effort="67" velocity="8"/>
  </joint>
  <link name="shoulder_2_link">
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.003"/>
    </inertial>
    <visual>
      <geometry><mesh filename="shoulder_2.obj"/></geometry>
      <material name="shell_white"/>
    </visual>
  </link>

  <!-- q3 (R3-OA) upper-arm rotation about the upper arm's own axis. -->
  <joint name="upper_arm" type="revolute">
    <parent link="shoulder_2_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.54818070791" upper="1.41371669412" effort="67" velocity="8"/>
  </joint>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.0203" ixy="0" ixz="0" iyy="0.0203" iyz="0" izz="0.0031"/>
    </inertial>
    <visual>
      <geometry><mesh filename="upper_arm.obj"/></geometry>
      <material name="shell_white"/>
    </visual>
  </link>

  <!-- q4 (R4-EK) elbow flexion: positive lifts the forearm forward. -->
  <joint name="elbow" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 0 -0.30" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.541052068118" upper="2.46091424531" effort="67" velocity="8"/>
  </joint>
  <!-- Forearm R5-UA + R6-AB + R7-FL + solid hand merged (study Appendix A); the study's R5 frame is this frame
       translated to the wrist (0, 0, -0.28), where the COM reads (-0.000260759914, -0.000507, 0.145843236). -->
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.000260759914 -0.000507 -0.134156764" rpy="0 0 0"/>
      <mass value="5.44842504"/>
      <inertia ixx="0.0533822995885104" ixy="-7.46435603696223e-5" ixz="0.000425665159600031"
               iyy="0.0562655656155791" iyz="-0.000595565950015009" izz="0.00931217486198841"/>
    </inertial>
    <visual>
      <geometry><mesh filename="forearm.obj"/></geometry>
      <material name="shell_white"/>
    </visual>
    <visual>
      <geometry><mesh filename="hand.obj"/></geometry>
      <material name="glove_black"/>
    </visual>
  </link>

  <!-- Palm centre (the TCP): a massless frame 0.08 m below the wrist. -->
  <joint name="palm_joint" type="fixed">
    <parent link="forearm_link"/>
    <child link="palm"/>
    <origin xyz="0 0 -0.36" rpy="0 0 0"/>
  </joint>
  <link name="palm"/>
</robot>
