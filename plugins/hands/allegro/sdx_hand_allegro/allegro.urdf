<?xml version="1.0"?>
<!--
  Allegro Hand v4 (right), written for sdx with primitive collision geometry.
  Kinematics, joint ranges and box sizes are the numbers of mani-skill
  assets/robots/allegro/allegro_hand_right.urdf (BSD; SimLab's allegro_hand_description);
  no file of it is copied; see README.md.
  Frame of the root link `base_link` (= sdx palm_link): origin at the top of the palm between
  the knuckles, fingers along +z, index finger on +y, palm normal +x (flexion moves tips to +x).
  The source's fixed frames `palm` and `wrist` are base_link + (0, 0, -0.065) and + (0, 0, -0.095).
  Tip links are the centres of the fingertip spheres (radius 0.012).
-->
<robot name="allegro_hand_right">
  <!-- palm (sdx palm_link): the upper box spans the full width; the lower one leaves the +y corner free for the thumb base -->
  <link name="base_link">
    <inertial>
      <origin xyz="-0.0091 0 -0.0467" rpy="0 0 0"/>
      <mass value="0.4154"/>
      <inertia ixx="7.689e-04" ixy="0" ixz="0" iyy="3.813e-04" iyz="0" izz="5.028e-04"/>
    </inertial>
    <collision>
      <origin xyz="-0.0091 0 -0.02165" rpy="0 0 0"/>
      <geometry><box size="0.0408 0.1134 0.0467"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.0091 -0.0187 -0.07" rpy="0 0 0"/>
      <geometry><box size="0.0408 0.076 0.05"/></geometry>
    </collision>
  </link>
  <!-- index finger (leans 5 deg toward +y) -->
  <link name="link_0.0">
    <inertial>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <mass value="0.0119"/>
      <inertia ixx="1.017e-06" ixy="0" ixz="0" iyy="6.477e-07" iyz="0" izz="1.131e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0164"/></geometry>
    </collision>
  </link>
  <!-- joint_0.0: abduction about the finger's own axis -->
  <joint name="joint_0.0" type="revolute">
    <parent link="base_link"/>
    <child link="link_0.0"/>
    <origin xyz="0 0.0435 -0.001542" rpy="-0.08727 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="3.14"/>
  </joint>
  <link name="link_1.0">
    <inertial>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <mass value="0.065"/>
      <inertia ixx="1.989e-05" ixy="0" ixz="0" iyy="1.788e-05" iyz="0" izz="6.177e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.054"/></geometry>
    </collision>
  </link>
  <!-- joint_1.0: MCP flexion (tip moves to +x) -->
  <joint name="joint_1.0" type="revolute">
    <parent link="link_0.0"/>
    <child link="link_1.0"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="3.14"/>
  </joint>
  <link name="link_2.0">
    <inertial>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <mass value="0.0355"/>
      <inertia ixx="6.599e-06" ixy="0" ixz="0" iyy="5.499e-06" iyz="0" izz="3.374e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0384"/></geometry>
    </collision>
  </link>
  <joint name="joint_2.0" type="revolute">
    <parent link="link_1.0"/>
    <child link="link_2.0"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="3.14"/>
  </joint>
  <link name="link_3.0">
    <inertial>
      <origin xyz="0 0 0.0047" rpy="0 0 0"/>
      <mass value="0.0096"/>
      <inertia ixx="9.661e-07" ixy="0" ixz="0" iyy="6.945e-07" iyz="0" izz="8.862e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0047" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0269 0.022"/></geometry>
    </collision>
  </link>
  <joint name="joint_3.0" type="revolute">
    <parent link="link_2.0"/>
    <child link="link_3.0"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="3.14"/>
  </joint>
  <!-- fingertip: rubber tip sphere, its centre is the tip frame -->
  <link name="link_3.0_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0168"/>
      <inertia ixx="9.677e-07" ixy="0" ixz="0" iyy="9.677e-07" iyz="0" izz="9.677e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="joint_3.0_tip" type="fixed">
    <parent link="link_3.0"/>
    <child link="link_3.0_tip"/>
    <origin xyz="0 0 0.0267" rpy="0 0 0"/>
  </joint>
  <!-- middle finger -->
  <link name="link_4.0">
    <inertial>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <mass value="0.0119"/>
      <inertia ixx="1.017e-06" ixy="0" ixz="0" iyy="6.477e-07" iyz="0" izz="1.131e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0164"/></geometry>
    </collision>
  </link>
  <!-- joint_4.0: abduction about the finger's own axis -->
  <joint name="joint_4.0" type="revolute">
    <parent link="base_link"/>
    <child link="link_4.0"/>
    <origin xyz="0 0 0.0007" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="3.14"/>
  </joint>
  <link name="link_5.0">
    <inertial>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <mass value="0.065"/>
      <inertia ixx="1.989e-05" ixy="0" ixz="0" iyy="1.788e-05" iyz="0" izz="6.177e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.054"/></geometry>
    </collision>
  </link>
  <!-- joint_5.0: MCP flexion (tip moves to +x) -->
  <joint name="joint_5.0" type="revolute">
    <parent link="link_4.0"/>
    <child link="link_5.0"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="3.14"/>
  </joint>
  <link name="link_6.0">
    <inertial>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <mass value="0.0355"/>
      <inertia ixx="6.599e-06" ixy="0" ixz="0" iyy="5.499e-06" iyz="0" izz="3.374e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0384"/></geometry>
    </collision>
  </link>
  <joint name="joint_6.0" type="revolute">
    <parent link="link_5.0"/>
    <child link="link_6.0"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="3.14"/>
  </joint>
  <link name="link_7.0">
    <inertial>
      <origin xyz="0 0 0.0047" rpy="0 0 0"/>
      <mass value="0.0096"/>
      <inertia ixx="9.661e-07" ixy="0" ixz="0" iyy="6.945e-07" iyz="0" izz="8.862e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0047" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0269 0.022"/></geometry>
    </collision>
  </link>
  <joint name="joint_7.0" type="revolute">
    <parent link="link_6.0"/>
    <child link="link_7.0"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="3.14"/>
  </joint>
  <!-- fingertip: rubber tip sphere, its centre is the tip frame -->
  <link name="link_7.0_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0168"/>
      <inertia ixx="9.677e-07" ixy="0" ixz="0" iyy="9.677e-07" iyz="0" izz="9.677e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="joint_7.0_tip" type="fixed">
    <parent link="link_7.0"/>
    <child link="link_7.0_tip"/>
    <origin xyz="0 0 0.0267" rpy="0 0 0"/>
  </joint>
  <!-- ring finger (leans 5 deg toward -y) -->
  <link name="link_8.0">
    <inertial>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <mass value="0.0119"/>
      <inertia ixx="1.017e-06" ixy="0" ixz="0" iyy="6.477e-07" iyz="0" izz="1.131e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0164"/></geometry>
    </collision>
  </link>
  <!-- joint_8.0: abduction about the finger's own axis -->
  <joint name="joint_8.0" type="revolute">
    <parent link="base_link"/>
    <child link="link_8.0"/>
    <origin xyz="0 -0.0435 -0.001542" rpy="0.08727 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.47" upper="0.47" effort="0.7" velocity="3.14"/>
  </joint>
  <link name="link_9.0">
    <inertial>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <mass value="0.065"/>
      <inertia ixx="1.989e-05" ixy="0" ixz="0" iyy="1.788e-05" iyz="0" izz="6.177e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.054"/></geometry>
    </collision>
  </link>
  <!-- joint_9.0: MCP flexion (tip moves to +x) -->
  <joint name="joint_9.0" type="revolute">
    <parent link="link_8.0"/>
    <child link="link_9.0"/>
    <origin xyz="0 0 0.0164" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="0.7" velocity="3.14"/>
  </joint>
  <link name="link_10.0">
    <inertial>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <mass value="0.0355"/>
      <inertia ixx="6.599e-06" ixy="0" ixz="0" iyy="5.499e-06" iyz="0" izz="3.374e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0384"/></geometry>
    </collision>
  </link>
  <joint name="joint_10.0" type="revolute">
    <parent link="link_9.0"/>
    <child link="link_10.0"/>
    <origin xyz="0 0 0.054" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="0.7" velocity="3.14"/>
  </joint>
  <link name="link_11.0">
    <inertial>
      <origin xyz="0 0 0.0047" rpy="0 0 0"/>
      <mass value="0.0096"/>
      <inertia ixx="9.661e-07" ixy="0" ixz="0" iyy="6.945e-07" iyz="0" izz="8.862e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0047" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0269 0.022"/></geometry>
    </collision>
  </link>
  <joint name="joint_11.0" type="revolute">
    <parent link="link_10.0"/>
    <child link="link_11.0"/>
    <origin xyz="0 0 0.0384" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="0.7" velocity="3.14"/>
  </joint>
  <!-- fingertip: rubber tip sphere, its centre is the tip frame -->
  <link name="link_11.0_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0168"/>
      <inertia ixx="9.677e-07" ixy="0" ixz="0" iyy="9.677e-07" iyz="0" izz="9.677e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="joint_11.0_tip" type="fixed">
    <parent link="link_11.0"/>
    <child link="link_11.0_tip"/>
    <origin xyz="0 0 0.0267" rpy="0 0 0"/>
  </joint>
  <!-- thumb base -->
  <link name="link_12.0">
    <inertial>
      <origin xyz="-0.0179 0.009 0.0145" rpy="0 0 0"/>
      <mass value="0.0176"/>
      <inertia ixx="4.732e-06" ixy="0" ixz="0" iyy="4.916e-06" iyz="0" izz="3.575e-06"/>
    </inertial>
    <collision>
      <origin xyz="-0.0179 0.009 0.0145" rpy="0 0 0"/>
      <geometry><box size="0.0358 0.034 0.0455"/></geometry>
    </collision>
  </link>
  <!-- joint_12.0: thumb rotation toward the palm (0 lies outside its range) -->
  <joint name="joint_12.0" type="revolute">
    <parent link="base_link"/>
    <child link="link_12.0"/>
    <origin xyz="-0.0182 0.019333 -0.045987" rpy="0 -1.65806 -1.5708"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0.263" upper="1.396" effort="0.7" velocity="3.14"/>
  </joint>
  <link name="link_13.0">
    <inertial>
      <origin xyz="0 0 0.00885" rpy="0 0 0"/>
      <mass value="0.0119"/>
      <inertia ixx="1.061e-06" ixy="0" ixz="0" iyy="6.916e-07" iyz="0" izz="1.131e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.00885" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0177"/></geometry>
    </collision>
  </link>
  <!-- joint_13.0: thumb twist about its own axis -->
  <joint name="joint_13.0" type="revolute">
    <parent link="link_12.0"/>
    <child link="link_13.0"/>
    <origin xyz="-0.027 0.005 0.0399" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.105" upper="1.163" effort="0.7" velocity="3.14"/>
  </joint>
  <link name="link_14.0">
    <inertial>
      <origin xyz="0 0 0.0257" rpy="0 0 0"/>
      <mass value="0.038"/>
      <inertia ixx="1.076e-05" ixy="0" ixz="0" iyy="9.583e-06" iyz="0" izz="3.611e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0257" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0275 0.0514"/></geometry>
    </collision>
  </link>
  <!-- joint_14.0: thumb MCP flexion (pad on the link's +x side) -->
  <joint name="joint_14.0" type="revolute">
    <parent link="link_13.0"/>
    <child link="link_14.0"/>
    <origin xyz="0 0 0.0177" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.189" upper="1.644" effort="0.7" velocity="3.14"/>
  </joint>
  <link name="link_15.0">
    <inertial>
      <origin xyz="0 0 0.01125" rpy="0 0 0"/>
      <mass value="0.0388"/>
      <inertia ixx="7.513e-06" ixy="0" ixz="0" iyy="6.415e-06" iyz="0" izz="3.582e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.01125" rpy="0 0 0"/>
      <geometry><box size="0.0196 0.0269 0.04"/></geometry>
    </collision>
  </link>
  <!-- joint_15.0: thumb IP flexion -->
  <joint name="joint_15.0" type="revolute">
    <parent link="link_14.0"/>
    <child link="link_15.0"/>
    <origin xyz="0 0 0.0514" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.162" upper="1.719" effort="0.7" velocity="3.14"/>
  </joint>
  <!-- thumb tip sphere -->
  <link name="link_15.0_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0168"/>
      <inertia ixx="9.677e-07" ixy="0" ixz="0" iyy="9.677e-07" iyz="0" izz="9.677e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="joint_15.0_tip" type="fixed">
    <parent link="link_15.0"/>
    <child link="link_15.0_tip"/>
    <origin xyz="0 0 0.0423" rpy="0 0 0"/>
  </joint>
</robot>
