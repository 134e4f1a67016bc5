# Barrett BH8-282: 8 joints, 4 actuated (spread + one motor per finger). Kinematics from
# RobotnikAutomation/barrett_hand_common bh282.urdf.xacro (BSD); how the model was built: README.md.
format_version: 1
name: barrett
side: right
urdf: barrett.urdf
description: "Barrett BH8-282 three-finger hand, 8 joints / 4 actuated; primitive collisions"
palm_link: palm               # the URDF root; origin at the centre of the palm's base (flange side)
approach: [0, 0, 1]           # palm normal: the fingers close toward +z
# Fingers 1 and 2 (index, middle) lie along -y at zero spread, finger 3 (thumb) along +y;
# the human hand's wrist-to-fingers direction is therefore -y.
fingers_axis: [0, -1, 0]

coupling:
  # One spread motor turns fingers 1 and 2 symmetrically (their axes are -z and +z).
  j21: {ratio: {j11: 1.0}}
  # Each finger's motor drives both of its joints; 0.344262 = 0.84 / 2.44 (the often-quoted
  # 0.3443, rounded up, would put the distal 0.1 mrad past its 0.84 limit at full closure) maps
  # the proximal range onto the distal range. The gear train suggests 1/3 instead (README).
  # The coupling holds until the TorqueSwitch breaks away on contact, which sdx does not model.
  j13: {ratio: {j12: 0.344262}}
  j23: {ratio: {j22: 0.344262}}
  j33: {ratio: {j32: 0.344262}}

presets:
  # Fingers 1 and 2 opposite finger 3, all raised about 34 deg from flat: a cylindrical pre-grasp.
  open: {j11: 0.0, j12: 0.6, j22: 0.6, j32: 0.6}
  # Power grasp: proximal links 25 deg past vertical, fingertips curled over the palm.
  closed: {j11: 0.0, j12: 2.0, j22: 2.0, j32: 2.0}

fingers:
  thumb: [finger_31, finger_32, finger_33, finger_3_tip]    # the fixed finger opposes the other two
  index: [finger_11, finger_12, finger_13, finger_1_tip]    # on the radial (-x) side
  middle: [finger_21, finger_22, finger_23, finger_2_tip]
fingertips: [finger_13, finger_23, finger_33]

contacts:
  auto:
    per_link: 5
    links: [finger_12, finger_13, finger_22, finger_23, finger_32, finger_33]
    # The fingertip is bent 42 deg toward the palmar side: its pad faces (sin 42, cos 42, 0) in
    # the distal frame, not +y (the palm normal mapped into that frame at q = 0).
    palmar: {finger_13: [0.66913, 0.74314, 0], finger_23: [0.66913, 0.74314, 0],
             finger_33: [0.66913, 0.74314, 0]}
  points:
    # The raised palm face (z = 0.060); auto generation would also pick the round base's
    # recessed rim at z = 0.025.
    - {link: palm, xyz: [0.0, 0.0, 0.06], normal: [0, 0, 1]}
    - {link: palm, xyz: [-0.025, -0.015, 0.06], normal: [0, 0, 1]}
    - {link: palm, xyz: [0.025, -0.015, 0.06], normal: [0, 0, 1]}
    - {link: palm, xyz: [-0.025, 0.014, 0.06], normal: [0, 0, 1]}
    - {link: palm, xyz: [0.025, 0.014, 0.06], normal: [0, 0, 1]}

# Optional for a gripper. The wrist is the flange point; each finger's proximal axis stands for
# the MCP; the distal axis, 70 mm further on (about a proximal plus middle phalanx), for the DIP
# (thumb: IP).
keypoints:
  wrist: {link: palm, xyz: [0, 0, 0]}
  thumb_mcp: {link: finger_32, xyz: [0, 0, 0]}
  thumb_ip: {link: finger_33, xyz: [0, 0, 0]}
  thumb_tip: {link: finger_3_tip, xyz: [0, 0, 0]}
  index_mcp: {link: finger_12, xyz: [0, 0, 0]}
  index_dip: {link: finger_13, xyz: [0, 0, 0]}
  index_tip: {link: finger_1_tip, xyz: [0, 0, 0]}
  middle_mcp: {link: finger_22, xyz: [0, 0, 0]}
  middle_dip: {link: finger_23, xyz: [0, 0, 0]}
  middle_tip: {link: finger_2_tip, xyz: [0, 0, 0]}

mass: 1.213                   # sum of the URDF's link masses (sdx's estimate, README)
# The palm's base sits on the flange with its normal along the flange axis.
mount: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
