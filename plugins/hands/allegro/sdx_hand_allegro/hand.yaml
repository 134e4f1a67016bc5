# Allegro Hand v4, right: 16 revolute joints, all actuated, no little finger.
# Numbers from mani-skill assets/robots/allegro/allegro_hand_right.urdf; how they were used: README.md.
format_version: 1
name: allegro
side: right
urdf: allegro.urdf
description: "Allegro Hand v4 (right), 16 actuated joints, four fingers; primitive collisions"
palm_link: base_link          # the URDF root; origin at the top of the palm, between the knuckles
approach: [1, 0, 0]           # palm normal: flexion moves the fingertips to +x
fingers_axis: [0, 0, 1]

presets:
  # Fingers slightly curled, thumb turned in front of the palm with its pad up toward the
  # fingertips; about 16 cm between the thumb and first fingertips (the Allegro is large).
  open: {joint_1.0: 0.3, joint_2.0: 0.3, joint_3.0: 0.3, joint_5.0: 0.3, joint_6.0: 0.3, joint_7.0: 0.3,
         joint_9.0: 0.3, joint_10.0: 0.3, joint_11.0: 0.3,
         joint_12.0: 1.2, joint_13.0: 0.6, joint_14.0: 0.4, joint_15.0: 0.3}
  # Power grasp: fingers curled, thumb opposed until its tip meets the middle fingertip.
  closed: {joint_1.0: 1.0, joint_2.0: 1.0, joint_3.0: 0.8, joint_5.0: 1.0, joint_6.0: 1.0, joint_7.0: 0.8,
           joint_9.0: 1.0, joint_10.0: 1.0, joint_11.0: 0.8,
           joint_12.0: 1.3, joint_13.0: 0.8, joint_14.0: 0.8, joint_15.0: 0.8}

fingers:
  thumb: [link_12.0, link_13.0, link_14.0, link_15.0, link_15.0_tip]
  index: [link_0.0, link_1.0, link_2.0, link_3.0, link_3.0_tip]
  middle: [link_4.0, link_5.0, link_6.0, link_7.0, link_7.0_tip]
  ring: [link_8.0, link_9.0, link_10.0, link_11.0, link_11.0_tip]
fingertips: [link_15.0_tip, link_3.0_tip, link_7.0_tip, link_11.0_tip]

contacts:
  auto:
    per_link: 5
    links: [base_link,
            link_1.0, link_2.0, link_3.0, link_3.0_tip, link_5.0, link_6.0, link_7.0, link_7.0_tip,
            link_9.0, link_10.0, link_11.0, link_11.0_tip,
            link_14.0, link_15.0, link_15.0_tip]
    # The thumb's pad is its links' +x side (joints 14 and 15 flex toward +x); at q = 0
    # (outside joint_12.0's range) the palm normal would land on the thumb's side.
    palmar: {link_14.0: [1, 0, 0], link_15.0: [1, 0, 0], link_15.0_tip: [1, 0, 0]}

keypoints:
  wrist: {link: base_link, xyz: [0, 0, -0.095]}    # the source's `wrist` frame, bottom of the palm
  thumb_cmc: {link: link_13.0, xyz: [0, 0, 0]}     # joint_13.0, second thumb-base axis
  thumb_mcp: {link: link_14.0, xyz: [0, 0, 0]}     # joint_14.0
  thumb_ip: {link: link_15.0, xyz: [0, 0, 0]}      # joint_15.0
  thumb_tip: {link: link_15.0_tip, xyz: [0, 0, 0]}
  index_mcp: {link: link_1.0, xyz: [0, 0, 0]}
  index_pip: {link: link_2.0, xyz: [0, 0, 0]}
  index_dip: {link: link_3.0, xyz: [0, 0, 0]}
  index_tip: {link: link_3.0_tip, xyz: [0, 0, 0]}
  middle_mcp: {link: link_5.0, xyz: [0, 0, 0]}
  middle_pip: {link: link_6.0, xyz: [0, 0, 0]}
  middle_dip: {link: link_7.0, xyz: [0, 0, 0]}
  middle_tip: {link: link_7.0_tip, xyz: [0, 0, 0]}
  ring_mcp: {link: link_9.0, xyz: [0, 0, 0]}
  ring_pip: {link: link_10.0, xyz: [0, 0, 0]}
  ring_dip: {link: link_11.0, xyz: [0, 0, 0]}
  ring_tip: {link: link_11.0_tip, xyz: [0, 0, 0]}

mass: 0.9548                  # sum of the URDF's link masses

# DexGraspBench's grasp files store this hand as MuJoCo Menagerie's Allegro (DexGraspBench
# assets/hand/allegro/right_hand.xml): qpos = root xyz, root quat (w, x, y, z), then ffj0-3,
# mfj0-3, rfj0-3, thj0-3. Its palm body is turned by quat (0, 1, 0, 1)/√2 in its root frame;
# no joint turns the other way. Measured by FK of both models at 50 random joint vectors
# (±0.5 rad): link frames agree to 0.04°, link origins exactly beyond constant offsets.
dexgraspbench:
  root_from_palm: {xyz: [0, 0, 0], quat: [0, 1, 0, 1]}
  joints: [joint_0.0, joint_1.0, joint_2.0, joint_3.0, joint_4.0, joint_5.0, joint_6.0, joint_7.0,
           joint_8.0, joint_9.0, joint_10.0, joint_11.0, joint_12.0, joint_13.0, joint_14.0, joint_15.0]

# Grasp types for template generators (docs/hand-yaml.md "templates"): Dexonomy's own 7
# annotations (JYChen18/Dexonomy @ d561ff9, assets/hand/allegro/raw_anno/N_Name.yaml, numbered types), the
# qpos read in its MJCF joint order and signs (the `dexgraspbench` layout above; coupled joints
# take their actuated value), each body it annotates a contact on listed under its body group
# (body_group.yaml). Values outside this URDF's ranges are clamped when the template loads.
templates:
  large_diameter:
    description: "Dexonomy type 1 (Large Diameter), raw_anno/1_Large_Diameter.yaml"
    joints: {joint_0.0: 0.0, joint_1.0: 0.82, joint_2.0: 0.9, joint_3.0: 0.84, joint_4.0: 0.0, joint_5.0: 0.85, joint_6.0: 0.91, joint_7.0: 0.82, joint_8.0: 0.0, joint_9.0: 0.78, joint_10.0: 0.9, joint_11.0: 0.79, joint_12.0: 1.13, joint_13.0: 0.88, joint_14.0: 0.78, joint_15.0: 0.75}
    contacts: {index: [link_1.0, link_3.0_tip], middle: [link_5.0, link_7.0_tip], ring: [link_9.0, link_11.0_tip], thumb: [link_14.0, link_15.0_tip], palm: [base_link]}
  adducted_thumb:
    description: "Dexonomy type 4 (Adducted Thumb), raw_anno/4_Adducted_Thumb.yaml"
    joints: {joint_0.0: -0.01, joint_1.0: 0.77, joint_2.0: 0.64, joint_3.0: 1.12, joint_4.0: 0.0, joint_5.0: 1.0, joint_6.0: 1.03, joint_7.0: 1.03, joint_8.0: 0.0, joint_9.0: 1.47, joint_10.0: 0.89, joint_11.0: 0.87, joint_12.0: 0.42, joint_13.0: 0.57, joint_14.0: 0.86, joint_15.0: 0.32}
    contacts: {index: [link_1.0, link_3.0_tip], middle: [link_5.0, link_7.0_tip], ring: [link_9.0, link_11.0_tip], thumb: [link_15.0_tip], palm: [base_link]}
  prismatic_4_finger:
    description: "Dexonomy type 6 (Prismatic 4 Finger), raw_anno/6_Prismatic_4_Finger.yaml"
    joints: {joint_0.0: 0.0, joint_1.0: 0.6, joint_2.0: 0.6, joint_3.0: 0.6, joint_4.0: 0.0, joint_5.0: 0.6, joint_6.0: 0.6, joint_7.0: 0.6, joint_8.0: 0.0, joint_9.0: 0.6, joint_10.0: 0.6, joint_11.0: 0.6, joint_12.0: 1.05, joint_13.0: 0.9, joint_14.0: 0.7, joint_15.0: 0.75}
    contacts: {index: [link_3.0_tip], middle: [link_7.0_tip], ring: [link_11.0_tip], thumb: [link_15.0_tip]}
  power_disk:
    description: "Dexonomy type 10 (Power Disk), raw_anno/10_Power_Disk.yaml"
    joints: {joint_0.0: 0.0, joint_1.0: 0.5, joint_2.0: 1.2, joint_3.0: 1.24, joint_4.0: 0.0, joint_5.0: 0.5, joint_6.0: 1.23, joint_7.0: 1.3, joint_8.0: 0.0, joint_9.0: 0.5, joint_10.0: 1.39, joint_11.0: 1.27, joint_12.0: 0.88, joint_13.0: 0.69, joint_14.0: 0.79, joint_15.0: 1.37}
    contacts: {index: [link_1.0, link_3.0_tip], middle: [link_5.0, link_7.0_tip], ring: [link_9.0, link_11.0_tip], thumb: [link_15.0_tip], palm: [base_link]}
  precision_disk:
    description: "Dexonomy type 12 (Precision Disk), raw_anno/12_Precision_Disk.yaml"
    joints: {joint_0.0: 0.0, joint_1.0: 0.34, joint_2.0: 0.6, joint_3.0: 0.6, joint_4.0: 0.0, joint_5.0: 0.46, joint_6.0: 0.6, joint_7.0: 0.6, joint_8.0: 0.0, joint_9.0: 0.6, joint_10.0: 0.6, joint_11.0: 0.6, joint_12.0: 0.42, joint_13.0: 0.9, joint_14.0: 0.7, joint_15.0: 0.75}
    contacts: {index: [link_3.0_tip], middle: [link_7.0_tip], ring: [link_11.0_tip], thumb: [link_15.0_tip]}
  lateral:
    description: "Dexonomy type 16 (Lateral), raw_anno/16_Lateral.yaml"
    joints: {joint_0.0: 0.0, joint_1.0: 1.49, joint_2.0: 1.61, joint_3.0: 1.5, joint_4.0: 0.0, joint_5.0: 1.5, joint_6.0: 1.61, joint_7.0: 1.5, joint_8.0: 0.0, joint_9.0: 1.5, joint_10.0: 1.6, joint_11.0: 1.51, joint_12.0: 0.45, joint_13.0: 0.21, joint_14.0: 0.74, joint_15.0: 0.69}
    contacts: {index: [link_1.0], thumb: [link_15.0_tip]}
  extension_type:
    description: "Dexonomy type 18 (Extension Type), raw_anno/18_Extension_Type.yaml"
    joints: {joint_0.0: 0.0, joint_1.0: 0.24, joint_2.0: 0.3, joint_3.0: 0.23, joint_4.0: 0.0, joint_5.0: 0.25, joint_6.0: 0.3, joint_7.0: 0.24, joint_8.0: 0.0, joint_9.0: 0.26, joint_10.0: 0.29, joint_11.0: 0.21, joint_12.0: 1.29, joint_13.0: 0.52, joint_14.0: 0.97, joint_15.0: 0.51}
    contacts: {index: [link_1.0, link_2.0, link_3.0_tip], middle: [link_5.0, link_6.0, link_7.0_tip], ring: [link_9.0, link_10.0, link_11.0_tip], thumb: [link_15.0_tip], palm: [base_link]}
