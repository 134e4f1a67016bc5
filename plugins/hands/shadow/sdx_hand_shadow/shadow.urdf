<?xml version="1.0"?>
<!--
  Shadow Dexterous Hand (right), written for sdx with primitive collision geometry.
  Kinematics, capsule/box sizes, joint ranges, link masses and actuator force ranges are the
  numbers of gymnasium-robotics envs/assets/hand/robot.xml + shared.xml (Apache-2.0; the
  OpenAI Shadow Hand model), except three ranges widened to the vendor's (Shadow Robot's E3M5
  model in MuJoCo Menagerie): J3 of each finger from -0.262, THJ2 +-0.698, THJ1 to 0.262.
  No file of either model is copied; see README.md.
  Frame of the root link `palm`: origin on the second wrist axis (WRJ1), fingers along +z,
  +x toward thumb and first finger, palm normal -y. The wrist joints are left out: sdx gives
  the palm pose directly (floating wrist).
  Joint names are Shadow's 1-based ones (the gym file numbers from 0: its FFJ0 is FFJ1 here).
  Every capsule is a cylinder plus two spheres at the ends of its segment.
-->
<robot name="shadow_hand_right">
  <!-- palm: main box and the ulnar box below the little-finger metacarpal -->
  <link name="palm">
    <inertial>
      <origin xyz="0.006 0 0.036" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="2.524e-04" ixy="0" ixz="0" iyy="4.250e-04" iyz="0" izz="1.972e-04"/>
    </inertial>
    <collision>
      <origin xyz="0.011 0 0.038" rpy="0 0 0"/>
      <geometry><box size="0.064 0.0222 0.098"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.032 0 0.014" rpy="0 0 0"/>
      <geometry><box size="0.022 0.0222 0.05"/></geometry>
    </collision>
  </link>
  <!-- first finger: knuckle carries the abduction axis; no geometry of its own (the proximal capsule covers it) -->
  <link name="ffknuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="2.048e-07" ixy="0" ixz="0" iyy="2.048e-07" iyz="0" izz="2.048e-07"/>
    </inertial>
  </link>
  <!-- FFJ4 abduction (positive moves the tip toward +x) -->
  <joint name="FFJ4" type="revolute">
    <parent link="palm"/>
    <child link="ffknuckle"/>
    <origin xyz="0.033 0 0.095" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.349" upper="0.349" effort="0.9" velocity="2"/>
  </joint>
  <link name="ffproximal">
    <inertial>
      <origin xyz="0 0 0.023" rpy="0 0 0"/>
      <mass value="0.014"/>
      <inertia ixx="5.279e-06" ixy="0" ixz="0" iyy="5.279e-06" iyz="0" izz="7.000e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.045"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <!-- FFJ3 MCP flexion (tips move to -y) -->
  <joint name="FFJ3" type="revolute">
    <parent link="ffknuckle"/>
    <child link="ffproximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.262" upper="1.571" effort="0.9" velocity="2"/>
  </joint>
  <link name="ffmiddle">
    <inertial>
      <origin xyz="0 0 0.012" rpy="0 0 0"/>
      <mass value="0.012"/>
      <inertia ixx="1.875e-06" ixy="0" ixz="0" iyy="1.875e-06" iyz="0" izz="3.888e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.00805" length="0.025"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.00805"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><sphere radius="0.00805"/></geometry>
    </collision>
  </link>
  <!-- FFJ2 PIP flexion -->
  <joint name="FFJ2" type="revolute">
    <parent link="ffproximal"/>
    <child link="ffmiddle"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.571" effort="0.7245" velocity="2"/>
  </joint>
  <link name="ffdistal">
    <inertial>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <mass value="0.009"/>
      <inertia ixx="1.195e-06" ixy="0" ixz="0" iyy="1.195e-06" iyz="0" izz="2.237e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.012" rpy="0 0 0"/>
      <geometry><cylinder radius="0.00705" length="0.024"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.00705"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.024" rpy="0 0 0"/>
      <geometry><sphere radius="0.00705"/></geometry>
    </collision>
  </link>
  <!-- FFJ1 DIP flexion: tendon-coupled to FFJ2 in the real hand (hand.yaml `coupling`) -->
  <joint name="FFJ1" type="revolute">
    <parent link="ffmiddle"/>
    <child link="ffdistal"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.571" effort="0.7245" velocity="2"/>
  </joint>
  <!-- fftip: fingertip frame (the source's S_fftip site) -->
  <link name="fftip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1.000e-08" ixy="0" ixz="0" iyy="1.000e-08" iyz="0" izz="1.000e-08"/>
    </inertial>
  </link>
  <joint name="fftip_joint" type="fixed">
    <parent link="ffdistal"/>
    <child link="fftip"/>
    <origin xyz="0 0 0.026" rpy="0 0 0"/>
  </joint>
  <!-- middle finger: knuckle carries the abduction axis; no geometry of its own (the proximal capsule covers it) -->
  <link name="mfknuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="2.048e-07" ixy="0" ixz="0" iyy="2.048e-07" iyz="0" izz="2.048e-07"/>
    </inertial>
  </link>
  <!-- MFJ4 abduction (positive moves the tip toward +x) -->
  <joint name="MFJ4" type="revolute">
    <parent link="palm"/>
    <child link="mfknuckle"/>
    <origin xyz="0.011 0 0.099" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.349" upper="0.349" effort="0.9" velocity="2"/>
  </joint>
  <link name="mfproximal">
    <inertial>
      <origin xyz="0 0 0.023" rpy="0 0 0"/>
      <mass value="0.014"/>
      <inertia ixx="5.279e-06" ixy="0" ixz="0" iyy="5.279e-06" iyz="0" izz="7.000e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.045"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <!-- MFJ3 MCP flexion (tips move to -y) -->
  <joint name="MFJ3" type="revolute">
    <parent link="mfknuckle"/>
    <child link="mfproximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.262" upper="1.571" effort="0.9" velocity="2"/>
  </joint>
  <link name="mfmiddle">
    <inertial>
      <origin xyz="0 0 0.012" rpy="0 0 0"/>
      <mass value="0.012"/>
      <inertia ixx="1.875e-06" ixy="0" ixz="0" iyy="1.875e-06" iyz="0" izz="3.888e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.00805" length="0.025"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.00805"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><sphere radius="0.00805"/></geometry>
    </collision>
  </link>
  <!-- MFJ2 PIP flexion -->
  <joint name="MFJ2" type="revolute">
    <parent link="mfproximal"/>
    <child link="mfmiddle"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.571" effort="0.7245" velocity="2"/>
  </joint>
  <link name="mfdistal">
    <inertial>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <mass value="0.009"/>
      <inertia ixx="1.195e-06" ixy="0" ixz="0" iyy="1.195e-06" iyz="0" izz="2.237e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.012" rpy="0 0 0"/>
      <geometry><cylinder radius="0.00705" length="0.024"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.00705"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.024" rpy="0 0 0"/>
      <geometry><sphere radius="0.00705"/></geometry>
    </collision>
  </link>
  <!-- MFJ1 DIP flexion: tendon-coupled to MFJ2 in the real hand (hand.yaml `coupling`) -->
  <joint name="MFJ1" type="revolute">
    <parent link="mfmiddle"/>
    <child link="mfdistal"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.571" effort="0.7245" velocity="2"/>
  </joint>
  <!-- mftip: fingertip frame (the source's S_mftip site) -->
  <link name="mftip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1.000e-08" ixy="0" ixz="0" iyy="1.000e-08" iyz="0" izz="1.000e-08"/>
    </inertial>
  </link>
  <joint name="mftip_joint" type="fixed">
    <parent link="mfdistal"/>
    <child link="mftip"/>
    <origin xyz="0 0 0.026" rpy="0 0 0"/>
  </joint>
  <!-- ring finger: knuckle carries the abduction axis; no geometry of its own (the proximal capsule covers it) -->
  <link name="rfknuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="2.048e-07" ixy="0" ixz="0" iyy="2.048e-07" iyz="0" izz="2.048e-07"/>
    </inertial>
  </link>
  <!-- RFJ4 abduction (positive moves the tip toward +x) -->
  <joint name="RFJ4" type="revolute">
    <parent link="palm"/>
    <child link="rfknuckle"/>
    <origin xyz="-0.011 0 0.095" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.349" upper="0.349" effort="0.9" velocity="2"/>
  </joint>
  <link name="rfproximal">
    <inertial>
      <origin xyz="0 0 0.023" rpy="0 0 0"/>
      <mass value="0.014"/>
      <inertia ixx="5.279e-06" ixy="0" ixz="0" iyy="5.279e-06" iyz="0" izz="7.000e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.045"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <!-- RFJ3 MCP flexion (tips move to -y) -->
  <joint name="RFJ3" type="revolute">
    <parent link="rfknuckle"/>
    <child link="rfproximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.262" upper="1.571" effort="0.9" velocity="2"/>
  </joint>
  <link name="rfmiddle">
    <inertial>
      <origin xyz="0 0 0.012" rpy="0 0 0"/>
      <mass value="0.012"/>
      <inertia ixx="1.875e-06" ixy="0" ixz="0" iyy="1.875e-06" iyz="0" izz="3.888e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.00805" length="0.025"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.00805"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><sphere radius="0.00805"/></geometry>
    </collision>
  </link>
  <!-- RFJ2 PIP flexion -->
  <joint name="RFJ2" type="revolute">
    <parent link="rfproximal"/>
    <child link="rfmiddle"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.571" effort="0.7245" velocity="2"/>
  </joint>
  <link name="rfdistal">
    <inertial>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <mass value="0.009"/>
      <inertia ixx="1.195e-06" ixy="0" ixz="0" iyy="1.195e-06" iyz="0" izz="2.237e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.012" rpy="0 0 0"/>
      <geometry><cylinder radius="0.00705" length="0.024"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.00705"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.024" rpy="0 0 0"/>
      <geometry><sphere radius="0.00705"/></geometry>
    </collision>
  </link>
  <!-- RFJ1 DIP flexion: tendon-coupled to RFJ2 in the real hand (hand.yaml `coupling`) -->
  <joint name="RFJ1" type="revolute">
    <parent link="rfmiddle"/>
    <child link="rfdistal"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.571" effort="0.7245" velocity="2"/>
  </joint>
  <!-- rftip: fingertip frame (the source's S_rftip site) -->
  <link name="rftip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1.000e-08" ixy="0" ixz="0" iyy="1.000e-08" iyz="0" izz="1.000e-08"/>
    </inertial>
  </link>
  <joint name="rftip_joint" type="fixed">
    <parent link="rfdistal"/>
    <child link="rftip"/>
    <origin xyz="0 0 0.026" rpy="0 0 0"/>
  </joint>
  <!-- little-finger metacarpal: palm box that folds with LFJ5 -->
  <link name="lfmetacarpal">
    <inertial>
      <origin xyz="-0.014 0.001 0.014" rpy="0 0 0"/>
      <mass value="0.075"/>
      <inertia ixx="1.871e-05" ixy="0" ixz="0" iyy="1.788e-05" iyz="0" izz="5.336e-06"/>
    </inertial>
    <collision>
      <origin xyz="-0.0165 0 0.01" rpy="0 0 0"/>
      <geometry><box size="0.019 0.0222 0.05"/></geometry>
    </collision>
  </link>
  <!-- LFJ5 palm cupping, axis tilted in the palm plane -->
  <joint name="LFJ5" type="revolute">
    <parent link="palm"/>
    <child link="lfmetacarpal"/>
    <origin xyz="-0.017 0 0.044" rpy="0 0 0"/>
    <axis xyz="0.570977 0 0.820966"/>
    <limit lower="0" upper="0.785" effort="0.9" velocity="2"/>
  </joint>
  <!-- little finger: knuckle carries the abduction axis; no geometry of its own (the proximal capsule covers it) -->
  <link name="lfknuckle">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="2.048e-07" ixy="0" ixz="0" iyy="2.048e-07" iyz="0" izz="2.048e-07"/>
    </inertial>
  </link>
  <!-- LFJ4 abduction (positive moves the tip toward +x) -->
  <joint name="LFJ4" type="revolute">
    <parent link="lfmetacarpal"/>
    <child link="lfknuckle"/>
    <origin xyz="-0.017 0 0.044" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.349" upper="0.349" effort="0.9" velocity="2"/>
  </joint>
  <link name="lfproximal">
    <inertial>
      <origin xyz="0 0 0.023" rpy="0 0 0"/>
      <mass value="0.014"/>
      <inertia ixx="5.279e-06" ixy="0" ixz="0" iyy="5.279e-06" iyz="0" izz="7.000e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.045"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <!-- LFJ3 MCP flexion (tips move to -y) -->
  <joint name="LFJ3" type="revolute">
    <parent link="lfknuckle"/>
    <child link="lfproximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.262" upper="1.571" effort="0.9" velocity="2"/>
  </joint>
  <link name="lfmiddle">
    <inertial>
      <origin xyz="0 0 0.012" rpy="0 0 0"/>
      <mass value="0.012"/>
      <inertia ixx="1.875e-06" ixy="0" ixz="0" iyy="1.875e-06" iyz="0" izz="3.888e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.00805" length="0.025"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.00805"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><sphere radius="0.00805"/></geometry>
    </collision>
  </link>
  <!-- LFJ2 PIP flexion -->
  <joint name="LFJ2" type="revolute">
    <parent link="lfproximal"/>
    <child link="lfmiddle"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.571" effort="0.7245" velocity="2"/>
  </joint>
  <link name="lfdistal">
    <inertial>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <mass value="0.009"/>
      <inertia ixx="1.195e-06" ixy="0" ixz="0" iyy="1.195e-06" iyz="0" izz="2.237e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.012" rpy="0 0 0"/>
      <geometry><cylinder radius="0.00705" length="0.024"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.00705"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.024" rpy="0 0 0"/>
      <geometry><sphere radius="0.00705"/></geometry>
    </collision>
  </link>
  <!-- LFJ1 DIP flexion: tendon-coupled to LFJ2 in the real hand (hand.yaml `coupling`) -->
  <joint name="LFJ1" type="revolute">
    <parent link="lfmiddle"/>
    <child link="lfdistal"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.571" effort="0.7245" velocity="2"/>
  </joint>
  <!-- lftip: fingertip frame (the source's S_lftip site) -->
  <link name="lftip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1.000e-08" ixy="0" ixz="0" iyy="1.000e-08" iyz="0" izz="1.000e-08"/>
    </inertial>
  </link>
  <joint name="lftip_joint" type="fixed">
    <parent link="lfdistal"/>
    <child link="lftip"/>
    <origin xyz="0 0 0.026" rpy="0 0 0"/>
  </joint>
  <!-- thumb base: carries THJ5 (rotation about the thumb's own axis at zero); no geometry -->
  <link name="thbase">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="4.000e-07" ixy="0" ixz="0" iyy="4.000e-07" iyz="0" izz="4.000e-07"/>
    </inertial>
  </link>
  <!-- THJ5: base frame turned 0.785 rad about y, so the thumb points along (sin, 0, cos)(0.785) -->
  <joint name="THJ5" type="revolute">
    <parent link="palm"/>
    <child link="thbase"/>
    <origin xyz="0.034 -0.009 0.029" rpy="0 0.785 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.047" upper="1.047" effort="2.3722" velocity="2"/>
  </joint>
  <link name="thproximal">
    <inertial>
      <origin xyz="0 0 0.017" rpy="0 0 0"/>
      <mass value="0.016"/>
      <inertia ixx="6.137e-06" ixy="0" ixz="0" iyy="6.137e-06" iyz="0" izz="1.352e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.019" rpy="0 0 0"/>
      <geometry><cylinder radius="0.013" length="0.038"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.038" rpy="0 0 0"/>
      <geometry><sphere radius="0.013"/></geometry>
    </collision>
  </link>
  <!-- THJ4: swings the thumb out of the palm plane toward the palmar side -->
  <joint name="THJ4" type="revolute">
    <parent link="thbase"/>
    <child link="thproximal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1.222" effort="1.45" velocity="2"/>
  </joint>
  <!-- thumb hub: between THJ3 and THJ2; no geometry -->
  <link name="thhub">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.002"/>
      <inertia ixx="5.120e-08" ixy="0" ixz="0" iyy="5.120e-08" iyz="0" izz="5.120e-08"/>
    </inertial>
  </link>
  <joint name="THJ3" type="revolute">
    <parent link="thproximal"/>
    <child link="thhub"/>
    <origin xyz="0 0 0.038" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.209" upper="0.209" effort="0.99" velocity="2"/>
  </joint>
  <link name="thmiddle">
    <inertial>
      <origin xyz="0 0 0.016" rpy="0 0 0"/>
      <mass value="0.016"/>
      <inertia ixx="4.372e-06" ixy="0" ixz="0" iyy="4.372e-06" iyz="0" izz="9.680e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.016" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.032"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.032" rpy="0 0 0"/>
      <geometry><sphere radius="0.011"/></geometry>
    </collision>
  </link>
  <joint name="THJ2" type="revolute">
    <parent link="thhub"/>
    <child link="thmiddle"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.698" upper="0.698" effort="0.99" velocity="2"/>
  </joint>
  <link name="thdistal">
    <inertial>
      <origin xyz="0 0 0.016" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.736e-06" ixy="0" ixz="0" iyy="2.736e-06" iyz="0" izz="6.320e-07"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.013" rpy="0 0 0"/>
      <geometry><cylinder radius="0.00918" length="0.026"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.00918"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.026" rpy="0 0 0"/>
      <geometry><sphere radius="0.00918"/></geometry>
    </collision>
  </link>
  <!-- THJ1: flexion is negative about +y; the pad is the distal's -x side -->
  <joint name="THJ1" type="revolute">
    <parent link="thmiddle"/>
    <child link="thdistal"/>
    <origin xyz="0 0 0.032" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.571" upper="0.262" effort="0.81" velocity="2"/>
  </joint>
  <!-- thtip: thumb tip frame (the source's S_thtip site) -->
  <link name="thtip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1.000e-08" ixy="0" ixz="0" iyy="1.000e-08" iyz="0" izz="1.000e-08"/>
    </inertial>
  </link>
  <joint name="thtip_joint" type="fixed">
    <parent link="thdistal"/>
    <child link="thtip"/>
    <origin xyz="0 0 0.0275" rpy="0 0 0"/>
  </joint>
</robot>
