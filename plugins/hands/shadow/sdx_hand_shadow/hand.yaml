# Shadow Dexterous Hand, right: 22 joints, 18 actuated, floating wrist (no WRJ1/WRJ2).
# Numbers from gymnasium-robotics envs/assets/hand/robot.xml; how they were used: README.md.
format_version: 1
name: shadow
side: right
urdf: shadow.urdf
description: "Shadow Dexterous Hand (right), 22 joints / 18 actuated, floating wrist; primitive collisions"
palm_link: palm               # the URDF root; origin on the WRJ1 axis, at the heel of the palm
approach: [0, -1, 0]          # palm normal: flexion moves the fingertips to -y
fingers_axis: [0, 0, 1]

# The distal joint (J1) of each finger is tendon-driven with its middle joint (J2). The source
# bounds them by |q_J1 - 1.142 q_J2| <= 0.142 (shared.xml, fixed tendons T_xFJ1c); sdx uses the
# usual simplification J1 = J2, which lies inside that band for q_J2 <= 1.0 rad and at most
# 0.08 rad below it at full flexion (1.571).
coupling:
  FFJ1: {ratio: {FFJ2: 1.0}}
  MFJ1: {ratio: {MFJ2: 1.0}}
  RFJ1: {ratio: {RFJ2: 1.0}}
  LFJ1: {ratio: {LFJ2: 1.0}}

presets:
  # Fingers nearly straight; thumb swung in front of the palm, pad toward the fingers,
  # about 9 cm from the first fingertip.
  open: {FFJ3: 0.15, FFJ2: 0.15, MFJ3: 0.15, MFJ2: 0.15, RFJ3: 0.15, RFJ2: 0.15,
         LFJ3: 0.15, LFJ2: 0.15, THJ5: 0.7, THJ4: 0.9, THJ1: -0.2}
  # Power grasp: fingers curled, little finger cupped, thumb opposed and wrapped over the
  # middle phalanges (with no object between them the thumb overlaps the fingers by ~8 mm).
  closed: {FFJ3: 1.2, FFJ2: 1.1, MFJ3: 1.2, MFJ2: 1.1, RFJ3: 1.2, RFJ2: 1.1,
           LFJ5: 0.2, LFJ4: -0.1, LFJ3: 1.2, LFJ2: 1.1, THJ5: 1.0, THJ4: 1.2, THJ2: 0.3, THJ1: -0.6}

fingers:
  thumb: [thbase, thproximal, thhub, thmiddle, thdistal, thtip]
  index: [ffknuckle, ffproximal, ffmiddle, ffdistal, fftip]
  middle: [mfknuckle, mfproximal, mfmiddle, mfdistal, mftip]
  ring: [rfknuckle, rfproximal, rfmiddle, rfdistal, rftip]
  little: [lfknuckle, lfproximal, lfmiddle, lfdistal, lftip]   # lfmetacarpal counts as palm
fingertips: [thdistal, ffdistal, mfdistal, rfdistal, lfdistal]

contacts:
  auto:
    per_link: 5
    links: [palm, lfmetacarpal,
            ffproximal, ffmiddle, ffdistal, mfproximal, mfmiddle, mfdistal,
            rfproximal, rfmiddle, rfdistal, lfproximal, lfmiddle, lfdistal,
            thproximal, thmiddle, thdistal]
    # The thumb's pad is its links' -x side (THJ1 flexes the tip toward -x); at q = 0 the
    # palm normal -y would put the thumb's candidates on its side instead.
    palmar: {thproximal: [-1, 0, 0], thmiddle: [-1, 0, 0], thdistal: [-1, 0, 0]}

keypoints:
  wrist: {link: palm, xyz: [0, 0, 0]}
  thumb_cmc: {link: thbase, xyz: [0, 0, 0]}          # THJ5 / THJ4
  thumb_mcp: {link: thmiddle, xyz: [0, 0, 0]}        # THJ3 / THJ2 (the hub)
  thumb_ip: {link: thdistal, xyz: [0, 0, 0]}         # THJ1
  thumb_tip: {link: thtip, xyz: [0, 0, 0]}
  index_mcp: {link: ffproximal, xyz: [0, 0, 0]}
  index_pip: {link: ffmiddle, xyz: [0, 0, 0]}
  index_dip: {link: ffdistal, xyz: [0, 0, 0]}
  index_tip: {link: fftip, xyz: [0, 0, 0]}
  middle_mcp: {link: mfproximal, xyz: [0, 0, 0]}
  middle_pip: {link: mfmiddle, xyz: [0, 0, 0]}
  middle_dip: {link: mfdistal, xyz: [0, 0, 0]}
  middle_tip: {link: mftip, xyz: [0, 0, 0]}
  ring_mcp: {link: rfproximal, xyz: [0, 0, 0]}
  ring_pip: {link: rfmiddle, xyz: [0, 0, 0]}
  ring_dip: {link: rfdistal, xyz: [0, 0, 0]}
  ring_tip: {link: rftip, xyz: [0, 0, 0]}
  little_mcp: {link: lfproximal, xyz: [0, 0, 0]}
  little_pip: {link: lfmiddle, xyz: [0, 0, 0]}
  little_dip: {link: lfdistal, xyz: [0, 0, 0]}
  little_tip: {link: lftip, xyz: [0, 0, 0]}

mass: 0.611                   # sum of the URDF's link masses (the source's), forearm excluded

# DexGraspBench's grasp files (and BODex's, Dexonomy's) store this hand as MuJoCo Menagerie's
# Shadow (DexGraspBench assets/hand/shadow/right_hand.xml): qpos = root xyz, root quat (w, x, y,
# z), then 22 joints in that file's order. Its root frame holds rh_palm 34 mm up z; four joints
# turn the other way there. Measured by FK of both models at 50 random joint vectors (±0.5 rad):
# link frames agree to 0.08°; link origins to 1.6 mm beyond constant per-link offsets (the
# little finger sits 1.8 mm from Menagerie's, the thumb 0.4 mm; docs/hand-yaml.md).
dexgraspbench:
  root_from_palm: {xyz: [0, 0, 0.034], quat: [1, 0, 0, 0]}
  joints: [FFJ4, FFJ3, FFJ2, FFJ1, MFJ4, MFJ3, MFJ2, MFJ1, RFJ4, RFJ3, RFJ2, RFJ1,
           LFJ5, LFJ4, LFJ3, LFJ2, LFJ1, THJ5, THJ4, THJ3, THJ2, THJ1]
  flipped: [FFJ4, MFJ4, THJ2, THJ1]

# Grasp types for template generators (docs/hand-yaml.md "templates"): Dexonomy's own 33
# annotations (JYChen18/Dexonomy @ d561ff9, assets/hand/shadow/raw_anno/N_Name.yaml, numbered types), the
# qpos read in its MJCF joint order and signs (the `dexgraspbench` layout above; coupled joints
# take their actuated value), each body it annotates a contact on listed under its body group
# (body_group.yaml). Values outside this URDF's ranges are clamped when the template loads.
templates:
  large_diameter:
    description: "Dexonomy type 1 (Large Diameter), raw_anno/1_Large_Diameter.yaml"
    joints: {FFJ4: 0.017, FFJ3: 0.47, FFJ2: 0.74, MFJ4: 0.02, MFJ3: 0.49, MFJ2: 0.74, RFJ4: 0.03, RFJ3: 0.47, RFJ2: 0.74, LFJ5: 0.0, LFJ4: 0.05, LFJ3: 0.36, LFJ2: 0.74, THJ5: 0.1, THJ4: 1.22, THJ3: 0.16, THJ2: -0.11, THJ1: -0.7}
    contacts: {index: [ffdistal, ffmiddle, ffproximal], middle: [mfdistal, mfmiddle, mfproximal], ring: [rfdistal, rfmiddle, rfproximal], little: [lfdistal, lfmiddle, lfproximal], thumb: [thdistal, thmiddle], palm: [palm, lfmetacarpal]}
  small_diameter:
    description: "Dexonomy type 2 (Small Diameter), raw_anno/2_Small_Diameter.yaml"
    joints: {FFJ4: 0.2, FFJ3: 1.5, FFJ2: 1.4, MFJ4: 0.1, MFJ3: 1.5, MFJ2: 1.4, RFJ4: 0.08, RFJ3: 1.5, RFJ2: 1.4, LFJ5: 0.0, LFJ4: 0.03, LFJ3: 1.3, LFJ2: 1.4, THJ5: 0.2, THJ4: 1.22, THJ3: 0.04, THJ2: -0.4, THJ1: -0.9}
    contacts: {index: [ffdistal, ffmiddle, ffproximal], middle: [mfdistal, mfmiddle, mfproximal], ring: [rfdistal, rfmiddle, rfproximal], little: [lfdistal, lfmiddle, lfproximal], palm: [palm]}
  medium_wrap:
    description: "Dexonomy type 3 (Medium Wrap), raw_anno/3_Medium_Wrap.yaml"
    joints: {FFJ4: 0.09, FFJ3: 1.0, FFJ2: 0.8, MFJ4: 0.1, MFJ3: 1.06, MFJ2: 0.8, RFJ4: 0.08, RFJ3: 1.02, RFJ2: 0.8, LFJ5: 0.0, LFJ4: 0.03, LFJ3: 0.88, LFJ2: 0.8, THJ5: -0.05, THJ4: 1.0, THJ3: -0.12, THJ2: -0.32, THJ1: -0.56}
    contacts: {index: [ffdistal, ffmiddle, ffproximal], middle: [mfdistal, mfmiddle, mfproximal], ring: [rfdistal, rfmiddle, rfproximal], little: [lfdistal, lfmiddle, lfproximal], thumb: [thdistal], palm: [palm]}
  adducted_thumb:
    description: "Dexonomy type 4 (Adducted Thumb), raw_anno/4_Adducted_Thumb.yaml"
    joints: {FFJ4: 0.33, FFJ3: 0.31, FFJ2: 1.01, MFJ4: 0.26, MFJ3: 0.61, MFJ2: 1.14, RFJ4: 0.17, RFJ3: 0.85, RFJ2: 1.04, LFJ5: 0.05, LFJ4: 0.11, LFJ3: 0.98, LFJ2: 0.97, THJ5: 0.05, THJ4: 0.46, THJ3: -0.13, THJ2: -0.02, THJ1: -0.23}
    contacts: {index: [ffdistal, ffproximal], middle: [mfdistal, mfproximal], ring: [rfdistal, rfproximal], little: [lfdistal, lfproximal], thumb: [thdistal], palm: [palm, lfmetacarpal]}
  light_tool:
    description: "Dexonomy type 5 (Light Tool), raw_anno/5_Light_Tool.yaml"
    joints: {FFJ4: 0.0, FFJ3: 0.6, FFJ2: 1.4, MFJ4: 0.0, MFJ3: 0.6, MFJ2: 1.4, RFJ4: 0.0, RFJ3: 0.6, RFJ2: 1.4, LFJ5: 0.0, LFJ4: 0.0, LFJ3: 0.6, LFJ2: 1.4, THJ5: -0.06, THJ4: 0.2, THJ3: -0.05, THJ2: -0.36, THJ1: 0.06}
    contacts: {index: [ffdistal, ffmiddle, ffproximal], middle: [mfdistal, mfmiddle, mfproximal], ring: [rfdistal, rfmiddle, rfproximal], little: [lfdistal, lfmiddle, lfproximal], thumb: [thdistal]}
  prismatic_4_finger:
    description: "Dexonomy type 6 (Prismatic 4 Finger), raw_anno/6_Prismatic_4_Finger.yaml"
    joints: {FFJ4: 0.25, FFJ3: 0.8, FFJ2: 0.7, MFJ4: -0.02, MFJ3: 0.9, MFJ2: 0.7, RFJ4: -0.13, RFJ3: 0.9, RFJ2: 0.65, LFJ5: 0.0, LFJ4: -0.28, LFJ3: 0.9, LFJ2: 0.7, THJ5: -0.03, THJ4: 1.2, THJ3: 0.14, THJ2: -0.6, THJ1: -0.4}
    contacts: {index: [ffdistal], middle: [mfdistal], ring: [rfdistal], little: [lfdistal], thumb: [thdistal]}
  prismatic_3_finger:
    description: "Dexonomy type 7 (Prismatic 3 Finger), raw_anno/7_Prismatic_3_Finger.yaml"
    joints: {FFJ4: 0.25, FFJ3: 0.8, FFJ2: 0.7, MFJ4: -0.02, MFJ3: 0.9, MFJ2: 0.7, RFJ4: -0.13, RFJ3: 0.9, RFJ2: 0.65, LFJ5: 0.0, LFJ4: -0.28, LFJ3: 1.5, LFJ2: 1.5, THJ5: -0.03, THJ4: 1.2, THJ3: 0.14, THJ2: -0.6, THJ1: -0.4}
    contacts: {index: [ffdistal], middle: [mfdistal], ring: [rfdistal], thumb: [thdistal]}
  prismatic_2_finger:
    description: "Dexonomy type 8 (Prismatic 2 Finger), raw_anno/8_Prismatic_2_Finger.yaml"
    joints: {FFJ4: 0.25, FFJ3: 0.8, FFJ2: 0.7, MFJ4: -0.02, MFJ3: 0.9, MFJ2: 0.7, RFJ4: -0.13, RFJ3: 1.5, RFJ2: 1.5, LFJ5: 0.0, LFJ4: -0.28, LFJ3: 1.5, LFJ2: 1.5, THJ5: -0.03, THJ4: 1.2, THJ3: 0.14, THJ2: -0.6, THJ1: -0.4}
    contacts: {index: [ffdistal], middle: [mfdistal], thumb: [thdistal]}
  palmar_pinch:
    description: "Dexonomy type 9 (Palmar Pinch), raw_anno/9_Palmar_Pinch.yaml"
    joints: {FFJ4: -0.09, FFJ3: 1.26, FFJ2: 0.33, MFJ4: 0.06, MFJ3: 0.29, MFJ2: 0.7, RFJ4: 0.08, RFJ3: 0.29, RFJ2: 0.79, LFJ5: 0.0, LFJ4: 0.12, LFJ3: 0.47, LFJ2: 0.68, THJ5: 0.67, THJ4: 1.12, THJ3: 0.07, THJ2: 0.49, THJ1: 0.16}
    contacts: {index: [ffdistal], thumb: [thdistal]}
  power_disk:
    description: "Dexonomy type 10 (Power Disk), raw_anno/10_Power_Disk.yaml"
    joints: {FFJ4: 0.35, FFJ3: 0.87, FFJ2: 1.02, MFJ4: 0.01, MFJ3: 0.76, MFJ2: 1.02, RFJ4: -0.25, RFJ3: 0.75, RFJ2: 1.02, LFJ5: 0.0, LFJ4: -0.35, LFJ3: 0.87, LFJ2: 1.02, THJ5: 0.04, THJ4: 1.22, THJ3: 0.17, THJ2: -0.61, THJ1: -1.16}
    contacts: {index: [ffdistal, ffmiddle], middle: [mfdistal, mfmiddle], ring: [rfdistal, rfmiddle], little: [lfdistal, lfmiddle], thumb: [thdistal, thmiddle], palm: [palm]}
  power_sphere:
    description: "Dexonomy type 11 (Power Sphere), raw_anno/11_Power_Sphere.yaml"
    joints: {FFJ4: 0.35, FFJ3: 1.16, FFJ2: 0.55, MFJ4: 0.01, MFJ3: 1.02, MFJ2: 0.55, RFJ4: -0.25, RFJ3: 1.0, RFJ2: 0.55, LFJ5: 0.0, LFJ4: -0.35, LFJ3: 1.09, LFJ2: 0.55, THJ5: 0.19, THJ4: 1.22, THJ3: 0.13, THJ2: -0.06, THJ1: -0.42}
    contacts: {index: [ffdistal, ffmiddle], middle: [mfdistal, mfmiddle], ring: [rfdistal, rfmiddle], little: [lfdistal, lfmiddle], thumb: [thdistal, thmiddle]}
  precision_disk:
    description: "Dexonomy type 12 (Precision Disk), raw_anno/12_Precision_Disk.yaml"
    joints: {FFJ4: 0.23, FFJ3: 0.03, FFJ2: 0.75, MFJ4: -0.01, MFJ3: 0.03, MFJ2: 0.75, RFJ4: -0.17, RFJ3: 0.0, RFJ2: 0.8, LFJ5: 0.09, LFJ4: -0.32, LFJ3: -0.01, LFJ2: 0.86, THJ5: -0.21, THJ4: 0.63, THJ3: -0.16, THJ2: -0.38, THJ1: -0.42}
    contacts: {index: [ffdistal], middle: [mfdistal], ring: [rfdistal], little: [lfdistal], thumb: [thdistal, thmiddle], palm: [palm]}
  precision_sphere:
    description: "Dexonomy type 13 (Precision Sphere), raw_anno/13_Precision_Sphere.yaml"
    joints: {FFJ4: 0.21, FFJ3: 1.15, FFJ2: 0.4, MFJ4: 0.01, MFJ3: 0.99, MFJ2: 0.44, RFJ4: -0.1, RFJ3: 1.07, RFJ2: 0.35, LFJ5: 0.19, LFJ4: -0.35, LFJ3: 0.87, LFJ2: 0.55, THJ5: 0.25, THJ4: 1.22, THJ3: 0.21, THJ2: 0.14, THJ1: -0.42}
    contacts: {index: [ffdistal], middle: [mfdistal], ring: [rfdistal], little: [lfdistal], thumb: [thdistal]}
  tripod:
    description: "Dexonomy type 14 (Tripod), raw_anno/14_Tripod.yaml"
    joints: {FFJ4: 0.35, FFJ3: 0.57, FFJ2: 0.78, MFJ4: 0.08, MFJ3: 0.98, MFJ2: 0.77, RFJ4: -0.1, RFJ3: 1.4, RFJ2: 1.4, LFJ5: 0.0, LFJ4: -0.35, LFJ3: 1.4, LFJ2: 1.4, THJ5: -0.02, THJ4: 0.93, THJ3: 0.03, THJ2: -0.2, THJ1: -0.42}
    contacts: {index: [ffdistal], middle: [mfdistal], thumb: [thdistal]}
  fixed_hook:
    description: "Dexonomy type 15 (Fixed Hook), raw_anno/15_Fixed_Hook.yaml"
    joints: {FFJ4: 0.09, FFJ3: 1.39, FFJ2: 0.99, MFJ4: 0.1, MFJ3: 1.44, MFJ2: 0.98, RFJ4: 0.08, RFJ3: 1.34, RFJ2: 1.01, LFJ5: 0.0, LFJ4: 0.03, LFJ3: 1.19, LFJ2: 1.04, THJ5: -0.87, THJ4: 0.52, THJ3: -0.12, THJ2: 0.57, THJ1: -0.09}
    contacts: {index: [ffdistal, ffmiddle, ffproximal], middle: [mfdistal, mfmiddle, mfproximal], ring: [rfdistal, rfmiddle, rfproximal], little: [lfdistal, lfmiddle, lfproximal], thumb: [thmiddle], palm: [palm]}
  lateral:
    description: "Dexonomy type 16 (Lateral), raw_anno/16_Lateral.yaml"
    joints: {FFJ4: 0.01, FFJ3: 0.98, FFJ2: 1.25, MFJ4: -0.03, MFJ3: 1.55, MFJ2: 1.34, RFJ4: -0.1, RFJ3: 1.57, RFJ2: 1.35, LFJ5: 0.0, LFJ4: -0.25, LFJ3: 1.57, LFJ2: 1.36, THJ5: -0.14, THJ4: 0.27, THJ3: 0.03, THJ2: -0.45, THJ1: -0.46}
    contacts: {index: [ffmiddle], thumb: [thdistal]}
  index_finger_extension:
    description: "Dexonomy type 17 (Index Finger Extension), raw_anno/17_Index_Finger_Extension.yaml"
    joints: {FFJ4: 0.32, FFJ3: 0.04, FFJ2: 0.37, MFJ4: -0.14, MFJ3: 0.61, MFJ2: 1.14, RFJ4: -0.2, RFJ3: 0.85, RFJ2: 1.04, LFJ5: 0.08, LFJ4: -0.16, LFJ3: 0.98, LFJ2: 0.97, THJ5: 0.12, THJ4: 0.36, THJ3: -0.09, THJ2: -0.16, THJ1: -0.23}
    contacts: {index: [ffdistal, ffmiddle, ffproximal], middle: [mfdistal, mfproximal], ring: [rfdistal, rfproximal], little: [lfdistal, lfproximal], thumb: [thdistal], palm: [palm, lfmetacarpal]}
  extensior_type:
    description: "Dexonomy type 18 (Extensior Type), raw_anno/18_Extensior_Type.yaml"
    joints: {FFJ4: 0.12, FFJ3: 0.16, FFJ2: 0.41, MFJ4: 0.01, MFJ3: 0.1, MFJ2: 0.48, RFJ4: -0.1, RFJ3: 0.12, RFJ2: 0.48, LFJ5: 0.0, LFJ4: -0.17, LFJ3: 0.13, LFJ2: 0.46, THJ5: 0.3, THJ4: 1.22, THJ3: 0.15, THJ2: -0.36, THJ1: -0.8}
    contacts: {index: [ffdistal], middle: [mfdistal], ring: [rfdistal], little: [lfdistal], thumb: [thdistal, thmiddle], palm: [palm]}
  distal:
    description: "Dexonomy type 19 (Distal), raw_anno/19_Distal.yaml"
    joints: {FFJ4: 0.27, FFJ3: -0.1, FFJ2: 0.77, MFJ4: -0.28, MFJ3: 1.11, MFJ2: 1.38, RFJ4: -0.27, RFJ3: 1.31, RFJ2: 1.39, LFJ5: 0.04, LFJ4: -0.28, LFJ3: 1.28, LFJ2: 1.41, THJ5: 0.17, THJ4: 1.09, THJ3: 0.01, THJ2: -0.43, THJ1: -0.71}
    contacts: {index: [ffmiddle], middle: [mfdistal, mfproximal], ring: [rfdistal, rfproximal], little: [lfdistal, lfproximal], thumb: [thmiddle]}
  writing_tripod:
    description: "Dexonomy type 20 (Writing Tripod), raw_anno/20_Writing_Tripod.yaml"
    joints: {FFJ4: -0.02, FFJ3: 0.62, FFJ2: 0.53, MFJ4: -0.3, MFJ3: 1.43, MFJ2: 1.07, RFJ4: -0.29, RFJ3: 1.57, RFJ2: 1.57, LFJ5: 0.0, LFJ4: -0.35, LFJ3: 1.57, LFJ2: 1.57, THJ5: -0.27, THJ4: 0.54, THJ3: -0.02, THJ2: -0.53, THJ1: -1.01}
    contacts: {index: [ffdistal], middle: [mfmiddle], thumb: [thdistal], palm: [palm]}
  tripod_variation:
    description: "Dexonomy type 21 (Tripod Variation), raw_anno/21_Tripod_Variation.yaml"
    joints: {FFJ4: -0.21, FFJ3: 0.63, FFJ2: 0.9, MFJ4: -0.17, MFJ3: 0.9, MFJ2: 0.87, RFJ4: -0.18, RFJ3: 1.14, RFJ2: 0.82, LFJ5: 0.0, LFJ4: -0.17, LFJ3: 1.57, LFJ2: 1.5, THJ5: 0.09, THJ4: 0.68, THJ3: -0.21, THJ2: -0.7, THJ1: -0.43}
    contacts: {index: [ffdistal], middle: [mfdistal], ring: [rfdistal], thumb: [thdistal], palm: [palm]}
  parallel_extension:
    description: "Dexonomy type 22 (Parallel Extension), raw_anno/22_Parallel_Extension.yaml"
    joints: {FFJ4: -0.21, FFJ3: 1.35, FFJ2: 0.2, MFJ4: -0.15, MFJ3: 1.42, MFJ2: 0.2, RFJ4: -0.27, RFJ3: 1.39, RFJ2: 0.24, LFJ5: 0.0, LFJ4: -0.19, LFJ3: 1.35, LFJ2: 0.21, THJ5: 0.48, THJ4: 1.22, THJ3: 0.2, THJ2: 0.16, THJ1: 0.08}
    contacts: {index: [ffdistal, ffmiddle], middle: [mfdistal, mfmiddle], ring: [rfdistal, rfmiddle], little: [lfdistal, lfmiddle], thumb: [thdistal, thmiddle], palm: [palm]}
  adduction_grip:
    description: "Dexonomy type 23 (Adduction Grip), raw_anno/23_Adduction_Grip.yaml"
    joints: {FFJ4: 0.35, FFJ3: 0.26, FFJ2: 0.93, MFJ4: 0.07, MFJ3: 0.29, MFJ2: 1.03, RFJ4: -0.07, RFJ3: 0.66, RFJ2: 1.32, LFJ5: 0.0, LFJ4: -0.08, LFJ3: 1.11, LFJ2: 1.3, THJ5: -0.35, THJ4: 0.77, THJ3: 0.06, THJ2: -0.5, THJ1: -0.6}
    contacts: {index: [ffdistal, ffmiddle], middle: [mfdistal, mfmiddle]}
  tip_pinch:
    description: "Dexonomy type 24 (Tip Pinch), raw_anno/24_Tip_Pinch.yaml"
    joints: {FFJ4: 0.12, FFJ3: 0.78, FFJ2: 0.71, MFJ4: 0.06, MFJ3: 0.29, MFJ2: 0.7, RFJ4: 0.08, RFJ3: 0.29, RFJ2: 0.79, LFJ5: 0.0, LFJ4: 0.12, LFJ3: 0.43, LFJ2: 0.68, THJ5: -0.09, THJ4: 1.04, THJ3: 0.04, THJ2: -0.57, THJ1: -0.41}
    contacts: {index: [ffdistal], thumb: [thdistal]}
  lateral_tripod:
    description: "Dexonomy type 25 (Lateral Tripod), raw_anno/25_Lateral_Tripod.yaml"
    joints: {FFJ4: 0.0, FFJ3: 0.74, FFJ2: 0.99, MFJ4: -0.03, MFJ3: 1.39, MFJ2: 1.26, RFJ4: 0.0, RFJ3: 1.42, RFJ2: 1.39, LFJ5: 0.0, LFJ4: 0.0, LFJ3: 1.57, LFJ2: 1.57, THJ5: 0.13, THJ4: 0.59, THJ3: 0.02, THJ2: -0.41, THJ1: -0.54}
    contacts: {index: [ffdistal], middle: [mfmiddle], thumb: [thdistal]}
  sphere_4_finger:
    description: "Dexonomy type 26 (Sphere 4 Finger), raw_anno/26_Sphere_4_Finger.yaml"
    joints: {FFJ4: 0.22, FFJ3: 1.06, FFJ2: 0.6, MFJ4: -0.07, MFJ3: 1.09, MFJ2: 0.55, RFJ4: -0.05, RFJ3: 1.23, RFJ2: 0.53, LFJ5: 0.05, LFJ4: -0.24, LFJ3: 1.53, LFJ2: 1.0, THJ5: 0.0, THJ4: 1.22, THJ3: 0.14, THJ2: -0.26, THJ1: -0.48}
    contacts: {index: [ffdistal, ffmiddle, ffproximal], middle: [mfdistal, mfmiddle, mfproximal], ring: [rfdistal, rfmiddle, rfproximal], little: [lfdistal, lfmiddle, lfproximal], thumb: [thdistal, thmiddle], palm: [palm]}
  quadpod:
    description: "Dexonomy type 27 (Quadpod), raw_anno/27_Quadpod.yaml"
    joints: {FFJ4: 0.35, FFJ3: 0.99, FFJ2: 0.5, MFJ4: 0.08, MFJ3: 0.95, MFJ2: 0.46, RFJ4: -0.35, RFJ3: 1.19, RFJ2: 0.47, LFJ5: 0.0, LFJ4: -0.35, LFJ3: 1.32, LFJ2: 1.28, THJ5: 0.06, THJ4: 1.22, THJ3: 0.09, THJ2: -0.28, THJ1: -0.42}
    contacts: {index: [ffdistal], middle: [mfdistal], ring: [rfdistal], thumb: [thdistal]}
  sphere_3_finger:
    description: "Dexonomy type 28 (Sphere 3 Finger), raw_anno/28_Sphere_3_Finger.yaml"
    joints: {FFJ4: 0.35, FFJ3: 0.87, FFJ2: 0.64, MFJ4: -0.3, MFJ3: 1.2, MFJ2: 0.55, RFJ4: 0.02, RFJ3: 1.45, RFJ2: 1.13, LFJ5: 0.0, LFJ4: -0.02, LFJ3: 1.34, LFJ2: 1.37, THJ5: -0.3, THJ4: 0.92, THJ3: -0.05, THJ2: -0.24, THJ1: -0.53}
    contacts: {index: [ffdistal, ffmiddle, ffproximal], middle: [mfdistal, mfmiddle, mfproximal], ring: [rfdistal, rfmiddle, rfproximal], thumb: [thdistal, thmiddle], palm: [palm]}
  stick:
    description: "Dexonomy type 29 (Stick), raw_anno/29_Stick.yaml"
    joints: {FFJ4: 0.35, FFJ3: 0.51, FFJ2: 0.86, MFJ4: -0.08, MFJ3: 1.33, MFJ2: 1.14, RFJ4: -0.2, RFJ3: 1.57, RFJ2: 1.01, LFJ5: 0.13, LFJ4: -0.14, LFJ3: 1.57, LFJ2: 1.04, THJ5: 0.81, THJ4: 0.52, THJ3: -0.03, THJ2: 0.11, THJ1: 0.0}
    contacts: {index: [ffproximal], middle: [mfdistal, mfmiddle, mfproximal], ring: [rfdistal, rfmiddle, rfproximal], little: [lfdistal, lfmiddle, lfproximal], thumb: [thdistal], palm: [palm, lfmetacarpal]}
  palmar:
    description: "Dexonomy type 30 (Palmar), raw_anno/30_Palmar.yaml"
    joints: {FFJ4: 0.0, FFJ3: 1.43, FFJ2: 0.0, MFJ4: 0.02, MFJ3: 1.5, MFJ2: 0.0, RFJ4: -0.15, RFJ3: 1.5, RFJ2: 0.0, LFJ5: 0.0, LFJ4: -0.21, LFJ3: 1.42, LFJ2: 0.0, THJ5: 0.58, THJ4: 0.84, THJ3: -0.07, THJ2: 0.63, THJ1: -0.01}
    contacts: {index: [ffdistal, ffmiddle, ffproximal], middle: [mfdistal, mfmiddle, mfproximal], ring: [rfdistal, rfmiddle, rfproximal], little: [lfdistal, lfmiddle, lfproximal], thumb: [thdistal, thmiddle], palm: [palm]}
  ring:
    description: "Dexonomy type 31 (Ring), raw_anno/31_Ring.yaml"
    joints: {FFJ4: 0.0, FFJ3: 0.9, FFJ2: 0.64, MFJ4: 0.0, MFJ3: 0.9, MFJ2: 0.23, RFJ4: 0.0, RFJ3: 0.38, RFJ2: 0.53, LFJ5: 0.0, LFJ4: -0.15, LFJ3: 0.37, LFJ2: 0.42, THJ5: -0.4, THJ4: 1.22, THJ3: -0.1, THJ2: -0.45, THJ1: -0.55}
    contacts: {index: [ffdistal, ffmiddle, ffproximal], middle: [mfproximal], thumb: [thdistal, thmiddle], palm: [palm]}
  ventral:
    description: "Dexonomy type 32 (Ventral), raw_anno/32_Ventral.yaml"
    joints: {FFJ4: 0.35, FFJ3: 0.36, FFJ2: 0.53, MFJ4: -0.12, MFJ3: 1.34, MFJ2: 1.25, RFJ4: -0.2, RFJ3: 1.57, RFJ2: 1.2, LFJ5: 0.13, LFJ4: -0.16, LFJ3: 1.57, LFJ2: 1.23, THJ5: 0.94, THJ4: 0.7, THJ3: -0.08, THJ2: 0.02, THJ1: 0.0}
    contacts: {index: [ffmiddle], middle: [mfdistal], ring: [rfdistal], little: [lfdistal], thumb: [thdistal], palm: [palm, lfmetacarpal]}
  inferior_pincer:
    description: "Dexonomy type 33 (Inferior Pincer), raw_anno/33_Inferior_Pincer.yaml"
    joints: {FFJ4: -0.03, FFJ3: 1.21, FFJ2: 0.35, MFJ4: -0.02, MFJ3: 0.53, MFJ2: 0.77, RFJ4: 0.0, RFJ3: 0.25, RFJ2: 0.52, LFJ5: 0.0, LFJ4: -0.03, LFJ3: 0.38, LFJ2: 0.41, THJ5: 0.48, THJ4: 1.19, THJ3: 0.07, THJ2: 0.4, THJ1: -0.1}
    contacts: {index: [ffdistal, ffmiddle], thumb: [thdistal, thmiddle]}
