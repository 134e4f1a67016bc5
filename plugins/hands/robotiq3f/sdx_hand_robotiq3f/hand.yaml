# Robotiq 3-Finger Adaptive Gripper: 11 joints, 4 actuated (scissor + one motor per finger).
# Kinematics from ros-industrial-attic/robotiq's articulated 3F xacro (BSD); how the model was
# built and why the coupling is what it is: README.md.
format_version: 1
name: robotiq3f
side: right
urdf: robotiq3f.urdf
description: "Robotiq 3-Finger Adaptive Gripper, 11 joints / 4 actuated; primitive collisions"
palm_link: palm               # the URDF root, the source's palm frame; the palm face is at y = 0.051
approach: [0, 1, 0]           # the fingers stand up along +y and close over the palm
# The middle finger (+x) stands for the thumb, fingers 1 and 2 (x = -0.0455) for the others.
fingers_axis: [-1, 0, 0]

coupling:
  # One scissor motor turns fingers 1 and 2 symmetrically (same axis, mirrored ranges).
  palm_finger_2_joint: {ratio: {palm_finger_1_joint: -1.0}}
  # The real finger is an underactuated linkage (no public ratio). sdx models its unloaded
  # closing as a straight line in joint space, from the open pose (joint_1 0.0495, joint_2 0,
  # joint_3 -0.0523) to (1.2218, 1.1723, -0.6385) at joint_1's upper limit:
  #   joint_2 = joint_1 - 0.0495        (0 ... 1.1723 of 0 ... 1.5708)
  #   joint_3 = -0.5 joint_1 - 0.02755  (-0.0523 ... -0.6385 of -1.2217 ... -0.0523)
  # joint_3 turns back while joint_2 curls, as the linkage keeps the distal pad upright; the
  # whole finger still curls at 1.5 rad per rad of joint_1. README compares it with the
  # two-phase path of the Robotiq joint-state publisher.
  finger_1_joint_2: {ratio: {finger_1_joint_1: 1.0}, offset: -0.0495}
  finger_1_joint_3: {ratio: {finger_1_joint_1: -0.5}, offset: -0.02755}
  finger_2_joint_2: {ratio: {finger_2_joint_1: 1.0}, offset: -0.0495}
  finger_2_joint_3: {ratio: {finger_2_joint_1: -0.5}, offset: -0.02755}
  finger_middle_joint_2: {ratio: {finger_middle_joint_1: 1.0}, offset: -0.0495}
  finger_middle_joint_3: {ratio: {finger_middle_joint_1: -0.5}, offset: -0.02755}

presets:
  # Basic mode, fully open: every finger at the bottom of its range.
  open: {palm_finger_1_joint: 0.0, finger_1_joint_1: 0.0495, finger_2_joint_1: 0.0495,
         finger_middle_joint_1: 0.0495}
  # Basic-mode power grasp: the middle finger curls over the palm between fingers 1 and 2.
  closed: {palm_finger_1_joint: 0.0, finger_1_joint_1: 1.0, finger_2_joint_1: 1.0,
           finger_middle_joint_1: 1.0}

fingers:
  thumb: [finger_middle_link_0, finger_middle_link_1, finger_middle_link_2, finger_middle_link_3, finger_middle_tip]
  index: [finger_2_link_0, finger_2_link_1, finger_2_link_2, finger_2_link_3, finger_2_tip]    # the radial (-z) side
  middle: [finger_1_link_0, finger_1_link_1, finger_1_link_2, finger_1_link_3, finger_1_tip]
fingertips: [finger_1_link_3, finger_2_link_3, finger_middle_link_3]

contacts:
  auto:
    per_link: 5
    links: [finger_1_link_1, finger_1_link_2, finger_1_link_3, finger_2_link_1, finger_2_link_2,
            finger_2_link_3, finger_middle_link_1, finger_middle_link_2, finger_middle_link_3]
    # The fingers stand along the approach, so their pads face sideways, not along it: each
    # link's palmar side is +y of its own outline, which is turned -0.52 rad (link_1) or
    # +0.52 rad (link_3) in the link frame.
    palmar:
      finger_1_link_1: [0.49688, 0.86782, 0]
      finger_1_link_2: [0, 1, 0]
      finger_1_link_3: [-0.49688, 0.86782, 0]
      finger_2_link_1: [0.49688, 0.86782, 0]
      finger_2_link_2: [0, 1, 0]
      finger_2_link_3: [-0.49688, 0.86782, 0]
      finger_middle_link_1: [0.49688, 0.86782, 0]
      finger_middle_link_2: [0, 1, 0]
      finger_middle_link_3: [-0.49688, 0.86782, 0]
  points:
    # The palm face (y = 0.051), clear of the finger slots.
    - {link: palm, xyz: [0.0, 0.051, 0.0], normal: [0, 1, 0]}
    - {link: palm, xyz: [0.015, 0.051, 0.03], normal: [0, 1, 0]}
    - {link: palm, xyz: [0.015, 0.051, -0.03], normal: [0, 1, 0]}
    - {link: palm, xyz: [-0.015, 0.051, 0.03], normal: [0, 1, 0]}
    - {link: palm, xyz: [-0.015, 0.051, -0.03], normal: [0, 1, 0]}

# Optional for a gripper. The wrist is the flange point; joint_1, joint_2, joint_3 and the pad
# stand for MCP, PIP, DIP and tip (thumb: CMC, MCP, IP, tip).
keypoints:
  wrist: {link: palm, xyz: [0, -0.054, 0]}
  thumb_cmc: {link: finger_middle_link_1, xyz: [0, 0, 0]}
  thumb_mcp: {link: finger_middle_link_2, xyz: [0, 0, 0]}
  thumb_ip: {link: finger_middle_link_3, xyz: [0, 0, 0]}
  thumb_tip: {link: finger_middle_tip, xyz: [0, 0, 0]}
  index_mcp: {link: finger_2_link_1, xyz: [0, 0, 0]}
  index_pip: {link: finger_2_link_2, xyz: [0, 0, 0]}
  index_dip: {link: finger_2_link_3, xyz: [0, 0, 0]}
  index_tip: {link: finger_2_tip, xyz: [0, 0, 0]}
  middle_mcp: {link: finger_1_link_1, xyz: [0, 0, 0]}
  middle_pip: {link: finger_1_link_2, xyz: [0, 0, 0]}
  middle_dip: {link: finger_1_link_3, xyz: [0, 0, 0]}
  middle_tip: {link: finger_1_tip, xyz: [0, 0, 0]}

mass: 2.503                   # sum of the URDF's link masses (the source's); Robotiq quotes 2.3 kg
# The palm's base (y = -0.054) sits on the flange; the approach (+y) points along the flange axis.
mount: {xyz: [0, 0, 0.054], rpy: [1.5708, 0, 0]}
