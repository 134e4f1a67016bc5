# LEAP Hand, right: 16 revolute joints, all actuated, three fingers and a thumb.
# Kinematics and collision boxes from the published LEAP URDF; README.md.
format_version: 1
name: leap
side: right
urdf: leap.urdf
description: "LEAP Hand (right), 16 actuated joints, four fingers; primitive collisions"
palm_link: hand_base_link     # the URDF root; origin beside the index knuckle, fingers along +x
approach: [0, 0, -1]          # palm normal: flexion (j1, j2, j3 > 0) curls the fingertips to -z
fingers_axis: [1, 0, 0]

presets:
  # Fingers slightly curled; the thumb swung (j12) in front of the palm, its tip 0.1 m below
  # the palm plane and 0.1 m from the middle fingertip (the LEAP is large).
  open: {j1: 0.3, j2: 0.3, j3: 0.3, j5: 0.3, j6: 0.3, j7: 0.3, j9: 0.3, j10: 0.3, j11: 0.3,
         j12: 1.3, j13: 0.2, j14: 1.0, j15: 0.2}
  # Power grasp: fingers curled, the thumb opposed until its tip is 25 mm from the middle tip.
  closed: {j1: 1.0, j2: 0.9, j3: 0.7, j5: 1.0, j6: 0.9, j7: 0.7, j9: 1.0, j10: 0.9, j11: 0.7,
           j12: 1.87, j13: 0.39, j14: 0.13, j15: 0.49}

fingers:
  thumb: [pip_4, thumb_pip, thumb_dip, thumb_fingertip]
  index: [mcp_joint, pip, dip, fingertip]
  middle: [mcp_joint_2, pip_2, dip_2, fingertip_2]
  ring: [mcp_joint_3, pip_3, dip_3, fingertip_3]
fingertips: [thumb_fingertip, fingertip, fingertip_2, fingertip_3]

contacts:
  auto:
    per_link: 5
    links: [hand_base_link, pip, dip, fingertip, pip_2, dip_2, fingertip_2, pip_3, dip_3,
            fingertip_3, thumb_dip, thumb_fingertip]

keypoints:
  # Joint axes where they cross each finger's centre line (10-15 mm from the link origins,
  # which sit at the side of the finger); tips at the far end of the pads.
  wrist: {link: hand_base_link, xyz: [-0.095, -0.037, -0.012]}   # bottom centre of the palm
  thumb_cmc: {link: thumb_pip, xyz: [0, 0, 0]}                  # j13
  thumb_mcp: {link: thumb_dip, xyz: [0, 0, -0.0145]}            # j14
  thumb_ip: {link: thumb_fingertip, xyz: [0, 0, -0.0146]}       # j15
  thumb_tip: {link: thumb_fingertip, xyz: [-0.0008, -0.062, -0.0145]}
  index_mcp: {link: mcp_joint, xyz: [0, 0, 0.0145]}             # j1, flexion at the palm
  index_pip: {link: dip, xyz: [0, 0, 0.0144]}                   # j2
  index_dip: {link: fingertip, xyz: [0, 0, 0.0143]}             # j3
  index_tip: {link: fingertip, xyz: [-0.0008, -0.050, 0.0145]}
  middle_mcp: {link: mcp_joint_2, xyz: [0, 0, 0.0145]}
  middle_pip: {link: dip_2, xyz: [0, 0, 0.0144]}
  middle_dip: {link: fingertip_2, xyz: [0, 0, 0.0143]}
  middle_tip: {link: fingertip_2, xyz: [-0.0008, -0.050, 0.0145]}
  ring_mcp: {link: mcp_joint_3, xyz: [0, 0, 0.0145]}
  ring_pip: {link: dip_3, xyz: [0, 0, 0.0144]}
  ring_dip: {link: fingertip_3, xyz: [0, 0, 0.0143]}
  ring_tip: {link: fingertip_3, xyz: [-0.0008, -0.050, 0.0145]}

# The thumb's first links sit inside the palm's single collision box (the source's model);
# Menagerie's LEAP excludes the same pairs.
ignore_collisions: [[hand_base_link, thumb_pip], [hand_base_link, thumb_dip]]

friction: 0.8
mass: 0.746                   # the source URDF's link masses, summed
