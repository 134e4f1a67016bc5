# SAKE EZGripper Dual Gen2: 4 joints, 1 actuated (one servo closes both fingers through tendons).
# Kinematics from SAKErobotics/EZGripper ezgripper_dual_gen2_articulated.urdf.xacro (BSD); how the
# model was built and why the coupling is what it is: README.md.
format_version: 1
name: ezgripper
side: right
urdf: ezgripper.urdf
description: "SAKE EZGripper Dual Gen2, 2 fingers x 2 links, 4 joints / 1 actuated; primitive collisions"
palm_link: palm               # the URDF root; origin at the centre of the palm's back face
approach: [1, 0, 0]           # closing swings both fingers toward +x
# Finger 2 (-y) stands for the index finger, finger 1 (+y) for the thumb.
fingers_axis: [0, -1, 0]

# The real finger is underactuated: a tendon over both joints, L2 spring-held straight until L1
# meets something. sdx models the unloaded closing path as one linear synergy: both base joints
# equal, both second joints 0.6 x the base joint. With 0.6 the L1 and L2 pads reach a ball of
# radius 30-50 mm centred in front of the palm within 0.02 rad of each other (an enveloping
# grasp rather than a tip pinch or a flat-finger scoop), the tips meet on the mid-plane at
# palm_L1_1 = 1.43 rad, and the second joints stay within 0 ... 1.164 of their 0 ... 1.94 range.
coupling:
  palm_L1_2: {ratio: {palm_L1_1: 1.0}}
  L1_L2_1: {ratio: {palm_L1_1: 0.6}}
  L1_L2_2: {ratio: {palm_L1_1: 0.6}}

presets:
  # Fingers 17 deg forward of fully open: the tips 0.26 m apart.
  open: {palm_L1_1: 0.3}
  # Closed with nothing in the hand: the fingertips 7 mm short of meeting on the mid-plane.
  closed: {palm_L1_1: 1.4}

fingers:
  thumb: [L1_1, L2_1, L2_1_tip]
  index: [L1_2, L2_2, L2_2_tip]
fingertips: [L2_1, L2_2]

contacts:
  auto:
    per_link: 5
    # Palmar sides: -z of each finger link, which is the approach (+x) at q = 0.
    links: [L1_1, L2_1, L1_2, L2_2]
  points:
    # The palm face between the finger hubs (x = 0.082).
    - {link: palm, xyz: [0.082, 0.0, 0.0], normal: [1, 0, 0]}
    - {link: palm, xyz: [0.082, 0.008, 0.007], normal: [1, 0, 0]}
    - {link: palm, xyz: [0.082, -0.008, 0.007], normal: [1, 0, 0]}
    - {link: palm, xyz: [0.082, 0.008, -0.007], normal: [1, 0, 0]}
    - {link: palm, xyz: [0.082, -0.008, -0.007], normal: [1, 0, 0]}

# Optional for a gripper. The wrist is the flange point; each base joint stands for the MCP; the
# second joint, 52 mm on (about one proximal phalanx), for the PIP (thumb: IP).
keypoints:
  wrist: {link: palm, xyz: [0, 0, 0]}
  thumb_mcp: {link: L1_1, xyz: [0, 0, 0]}
  thumb_ip: {link: L2_1, xyz: [0, 0, 0]}
  thumb_tip: {link: L2_1_tip, xyz: [0, 0, 0]}
  index_mcp: {link: L1_2, xyz: [0, 0, 0]}
  index_pip: {link: L2_2, xyz: [0, 0, 0]}
  index_tip: {link: L2_2_tip, xyz: [0, 0, 0]}

mass: 0.402                   # sum of the URDF's link masses (the source's 0.3 + 4 x 0.025)
# The palm's back face sits on the flange; the approach (+x) points along the flange axis.
mount: {xyz: [0, 0, 0], rpy: [0, -1.5708, 0]}
