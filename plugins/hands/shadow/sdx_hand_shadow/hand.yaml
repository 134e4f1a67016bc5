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
