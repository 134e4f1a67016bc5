<?xml version="1.0"?>
<!-- LEAP Hand (right), written by sdx from the published LEAP URDF's numbers: joint origins, axes
     and limits, the 27 box collisions and the inertials; visuals dropped. Source: README.md. -->
<robot name="leap">
  <link name="hand_base_link">
    <collision><origin xyz="-0.048595 -0.037107 -0.011722" rpy="0 0 0"/><geometry><box size="0.103 0.125729 0.046"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.237"/>
      <inertia ixx="0.0003541" ixy="-1.193e-06" ixz="-2.445e-06" iyy="0.0002609" iyz="-2.905e-06" izz="0.0005293"/>
    </inertial>
  </link>
  <link name="mcp_joint">
    <collision><origin xyz="-0.027217 0.0398 0.01875" rpy="0 0 0"/><geometry><box size="0.031565 0.0456 0.0285"/></geometry></collision>
    <collision><origin xyz="0 0.006532 0.0145" rpy="0 0 0"/><geometry><box size="0.02 0.028937 0.0346"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.044"/>
      <inertia ixx="1.15e-05" ixy="3.049e-06" ixz="1.21e-07" iyy="7.796e-06" iyz="1.12e-07" izz="1.476e-05"/>
    </inertial>
  </link>
  <link name="pip">
    <collision><origin xyz="0.0075 0.0003 -0.0115" rpy="-1.570796327 -1.570796327 0"/><geometry><box size="0.023 0.034 0.029531"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.032"/>
      <inertia ixx="4.798e-06" ixy="1.2e-08" ixz="4e-09" iyy="2.862e-06" iyz="1.1e-08" izz="4.234e-06"/>
    </inertial>
  </link>
  <link name="dip">
    <collision><origin xyz="0.0075 -0.0346 0.0142" rpy="-3.141592654 0 0"/><geometry><box size="0.034 0.023 0.029531"/></geometry></collision>
    <collision><origin xyz="0 -0.007598 0.0145" rpy="-3.141592654 0 0"/><geometry><box size="0.02 0.031069 0.0346"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.037"/>
      <inertia ixx="5.542e-06" ixy="-6.07e-07" ixz="-1.7e-08" iyy="5.727e-06" iyz="-2.3e-08" izz="6.682e-06"/>
    </inertial>
  </link>
  <link name="fingertip">
    <collision><origin xyz="-0.000799 -0.034816 0.0145" rpy="3.141592654 0 0"/><geometry><box size="0.020598 0.029367 0.024"/></geometry></collision>
    <collision><origin xyz="-0.000216 -0.006089 0.0145" rpy="3.141592654 0 0"/><geometry><box size="0.020432 0.028051 0.0346"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.016"/>
      <inertia ixx="1.918e-05" ixy="0" ixz="0" iyy="1.334e-05" iyz="0" izz="1.716e-05"/>
    </inertial>
  </link>
  <link name="mcp_joint_2">
    <collision><origin xyz="-0.027217 0.0398 0.01875" rpy="0 0 0"/><geometry><box size="0.031565 0.0456 0.0285"/></geometry></collision>
    <collision><origin xyz="0 0.006532 0.0145" rpy="0 0 0"/><geometry><box size="0.02 0.028937 0.0346"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.044"/>
      <inertia ixx="1.15e-05" ixy="3.049e-06" ixz="1.21e-07" iyy="7.796e-06" iyz="1.12e-07" izz="1.476e-05"/>
    </inertial>
  </link>
  <link name="pip_2">
    <collision><origin xyz="0.0075 0.0003 -0.0115" rpy="-1.570796327 -1.570796327 0"/><geometry><box size="0.023 0.034 0.029531"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.032"/>
      <inertia ixx="4.798e-06" ixy="1.2e-08" ixz="4e-09" iyy="2.862e-06" iyz="1.1e-08" izz="4.234e-06"/>
    </inertial>
  </link>
  <link name="dip_2">
    <collision><origin xyz="0.0075 -0.0346 0.0142" rpy="-3.141592654 0 0"/><geometry><box size="0.034 0.023 0.029531"/></geometry></collision>
    <collision><origin xyz="0 -0.007598 0.0145" rpy="-3.141592654 0 0"/><geometry><box size="0.02 0.031069 0.0346"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.037"/>
      <inertia ixx="5.542e-06" ixy="-6.07e-07" ixz="-1.7e-08" iyy="5.727e-06" iyz="-2.3e-08" izz="6.682e-06"/>
    </inertial>
  </link>
  <link name="fingertip_2">
    <collision><origin xyz="-0.000799 -0.034816 0.0145" rpy="3.141592654 0 0"/><geometry><box size="0.020598 0.029367 0.024"/></geometry></collision>
    <collision><origin xyz="-0.000216 -0.006089 0.0145" rpy="3.141592654 0 0"/><geometry><box size="0.020432 0.028051 0.0346"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.016"/>
      <inertia ixx="1.918e-05" ixy="0" ixz="0" iyy="1.334e-05" iyz="0" izz="1.716e-05"/>
    </inertial>
  </link>
  <link name="mcp_joint_3">
    <collision><origin xyz="-0.027217 0.0398 0.01875" rpy="0 0 0"/><geometry><box size="0.031565 0.0456 0.0285"/></geometry></collision>
    <collision><origin xyz="0 0.006532 0.0145" rpy="0 0 0"/><geometry><box size="0.02 0.028937 0.0346"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.044"/>
      <inertia ixx="1.15e-05" ixy="3.049e-06" ixz="1.21e-07" iyy="7.796e-06" iyz="1.12e-07" izz="1.476e-05"/>
    </inertial>
  </link>
  <link name="pip_3">
    <collision><origin xyz="0.0075 0.0003 -0.0115" rpy="-1.570796327 -1.570796327 0"/><geometry><box size="0.023 0.034 0.029531"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.032"/>
      <inertia ixx="4.798e-06" ixy="1.2e-08" ixz="4e-09" iyy="2.862e-06" iyz="1.1e-08" izz="4.234e-06"/>
    </inertial>
  </link>
  <link name="dip_3">
    <collision><origin xyz="0.0075 -0.0346 0.0142" rpy="-3.141592654 0 0"/><geometry><box size="0.034 0.023 0.029531"/></geometry></collision>
    <collision><origin xyz="0 -0.007598 0.0145" rpy="-3.141592654 0 0"/><geometry><box size="0.02 0.031069 0.0346"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.037"/>
      <inertia ixx="5.542e-06" ixy="-6.07e-07" ixz="-1.7e-08" iyy="5.727e-06" iyz="-2.3e-08" izz="6.682e-06"/>
    </inertial>
  </link>
  <link name="fingertip_3">
    <collision><origin xyz="-0.000799 -0.034816 0.0145" rpy="3.141592654 0 0"/><geometry><box size="0.020598 0.029367 0.024"/></geometry></collision>
    <collision><origin xyz="-0.000216 -0.006089 0.0145" rpy="3.141592654 0 0"/><geometry><box size="0.020432 0.028051 0.0346"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.016"/>
      <inertia ixx="1.918e-05" ixy="0" ixz="0" iyy="1.334e-05" iyz="0" izz="1.716e-05"/>
    </inertial>
  </link>
  <link name="pip_4">
    <collision><origin xyz="-0.0075 0.0003 -0.0115" rpy="-1.570796327 -1.570796327 0"/><geometry><box size="0.023 0.034 0.029531"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.032"/>
      <inertia ixx="4.798e-06" ixy="1.2e-08" ixz="4e-09" iyy="2.862e-06" iyz="1.1e-08" izz="4.234e-06"/>
    </inertial>
  </link>
  <link name="thumb_pip">
    <collision><origin xyz="0 0 -0.012468" rpy="1.570796327 0 0"/><geometry><box size="0.02 0.024937 0.0346"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.003"/>
      <inertia ixx="5.93e-07" ixy="0" ixz="0" iyy="5.49e-07" iyz="0" izz="2.24e-07"/>
    </inertial>
  </link>
  <link name="thumb_dip">
    <collision><origin xyz="-0.00425 0.022518 -0.0143" rpy="0 0 0"/><geometry><box size="0.0285 0.064037 0.0346"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.038"/>
      <inertia ixx="8.474e-06" ixy="2.41e-07" ixz="2.6e-08" iyy="3.841e-06" iyz="2.5e-08" izz="7.679e-06"/>
    </inertial>
  </link>
  <link name="thumb_fingertip">
    <collision><origin xyz="0.00425 -0.01005 -0.0143" rpy="0 0 0"/><geometry><box size="0.0285 0.0391 0.033"/></geometry></collision>
    <collision><origin xyz="-0.000799 -0.0461 -0.0143" rpy="0 0 0"/><geometry><box size="0.020598 0.032 0.024"/></geometry></collision>
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.049"/>
      <inertia ixx="2.037e-05" ixy="-4.89e-07" ixz="-3e-08" iyy="4.336e-06" iyz="-9.7e-08" izz="1.985e-05"/>
    </inertial>
  </link>
  <joint name="j12" type="revolute">
    <origin xyz="-0.069395 -0.001242 -0.021622" rpy="0 1.570796327 0"/>
    <parent link="hand_base_link"/>
    <child link="pip_4"/>
    <axis xyz="0 0 -1"/>
    <limit effort="0.95" velocity="8.48" lower="-0.349" upper="2.094"/>
  </joint>
  <joint name="j13" type="revolute">
    <origin xyz="0 0.0143 -0.013" rpy="1.570796327 -1.570796327 0"/>
    <parent link="pip_4"/>
    <child link="thumb_pip"/>
    <axis xyz="0 0 -1"/>
    <limit effort="0.95" velocity="8.48" lower="-0.47" upper="2.443"/>
  </joint>
  <joint name="j14" type="revolute">
    <origin xyz="0 0.0145 -0.017" rpy="-1.570796327 0 0"/>
    <parent link="thumb_pip"/>
    <child link="thumb_dip"/>
    <axis xyz="0 0 -1"/>
    <limit effort="0.95" velocity="8.48" lower="-1.20" upper="1.90"/>
  </joint>
  <joint name="j15" type="revolute">
    <origin xyz="0 0.0466 0.0002" rpy="0 0 3.141592654"/>
    <parent link="thumb_dip"/>
    <child link="thumb_fingertip"/>
    <axis xyz="0 0 -1"/>
    <limit effort="0.95" velocity="8.48" lower="-1.34" upper="1.88"/>
  </joint>
  <joint name="j0" type="revolute">
    <origin xyz="-0.0122 0.0381 0.0145" rpy="-1.570796327 0 1.570796327"/>
    <parent link="mcp_joint"/>
    <child link="pip"/>
    <axis xyz="0 0 -1"/>
    <limit effort="0.95" velocity="8.48" lower="-1.047" upper="1.047"/>
  </joint>
  <joint name="j1" type="revolute">
    <origin xyz="-0.007095 0.023058 -0.018722" rpy="1.570796327 1.570796327 0"/>
    <parent link="hand_base_link"/>
    <child link="mcp_joint"/>
    <axis xyz="0 0 -1"/>
    <limit effort="0.95" velocity="8.48" lower="-0.314" upper="2.23"/>
  </joint>
  <joint name="j2" type="revolute">
    <origin xyz="0.015 0.0143 -0.013" rpy="1.570796327 -1.570796327 0"/>
    <parent link="pip"/>
    <child link="dip"/>
    <axis xyz="0 0 -1"/>
    <limit effort="0.95" velocity="8.48" lower="-0.506" upper="1.885"/>
  </joint>
  <joint name="j3" type="revolute">
    <origin xyz="0 -0.0361 0.0002" rpy="0 0 0"/>
    <parent link="dip"/>
    <child link="fingertip"/>
    <axis xyz="0 0 -1"/>
    <limit effort="0.95" velocity="8.48" lower="-0.366" upper="2.042"/>
  </joint>
  <joint name="j8" type="revolute">
    <origin xyz="-0.0122 0.0381 0.0145" rpy="-1.570796327 0 1.570796327"/>
    <parent link="mcp_joint_3"/>
    <child link="pip_3"/>
    <axis xyz="0 0 -1"/>
    <limit effort="0.95" velocity="8.48" lower="-1.047" upper="1.047"/>
  </joint>
  <joint name="j9" type="revolute">
    <origin xyz="-0.007095 -0.067842 -0.018722" rpy="1.570796327 1.570796327 0"/>
    <parent link="hand_base_link"/>
    <child link="mcp_joint_3"/>
    <axis xyz="0 0 -1"/>
    <limit effort="0.95" velocity="8.48" lower="-0.314" upper="2.23"/>
  </joint>
  <joint name="j10" type="revolute">
    <origin xyz="0.015 0.0143 -0.013" rpy="1.570796327 -1.570796327 0"/>
    <parent link="pip_3"/>
    <child link="dip_3"/>
    <axis xyz="0 0 -1"/>
    <limit effort="0.95" velocity="8.48" lower="-0.506" upper="1.885"/>
  </joint>
  <joint name="j11" type="revolute">
    <origin xyz="0 -0.0361 0.0002" rpy="0 0 0"/>
    <parent link="dip_3"/>
    <child link="fingertip_3"/>
    <axis xyz="0 0 -1"/>
    <limit effort="0.95" velocity="8.48" lower="-0.366" upper="2.042"/>
  </joint>
  <joint name="j4" type="revolute">
    <origin xyz="-0.0122 0.0381 0.0145" rpy="-1.570796327 0 1.570796327"/>
    <parent link="mcp_joint_2"/>
    <child link="pip_2"/>
    <axis xyz="0 0 -1"/>
    <limit effort="0.95" velocity="8.48" lower="-1.047" upper="1.047"/>
  </joint>
  <joint name="j5" type="revolute">
    <origin xyz="-0.007095 -0.022392 -0.018722" rpy="1.570796327 1.570796327 0"/>
    <parent link="hand_base_link"/>
    <child link="mcp_joint_2"/>
    <axis xyz="0 0 -1"/>
    <limit effort="0.95" velocity="8.48" lower="-0.314" upper="2.23"/>
  </joint>
  <joint name="j6" type="revolute">
    <origin xyz="0.015 0.0143 -0.013" rpy="1.570796327 -1.570796327 0"/>
    <parent link="pip_2"/>
    <child link="dip_2"/>
    <axis xyz="0 0 -1"/>
    <limit effort="0.95" velocity="8.48" lower="-0.506" upper="1.885"/>
  </joint>
  <joint name="j7" type="revolute">
    <origin xyz="0 -0.0361 0.0002" rpy="0 0 0"/>
    <parent link="dip_2"/>
    <child link="fingertip_2"/>
    <axis xyz="0 0 -1"/>
    <limit effort="0.95" velocity="8.48" lower="-0.366" upper="2.042"/>
  </joint>
</robot>
