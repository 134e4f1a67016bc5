name: multidex
title: "MultiDex hand set"
kind: per_hand
stages: [multidex]
hands: [ezgripper, barrett, robotiq3f, allegro, shadow]
method: bodex
columns:
  - {key: multidex_success, header: Success, stat: rate}
  - {key: joints, header: Diversity (rad), stat: joint_std, format: "{:.3f}"}
  - {key: time_per_grasp_s, header: Time (s), stat: time_per_grasp, format: "{:.2f}"}
caption: >-
  GenDexGrasp-style evaluation per hand: Success = MultiDex 6-axis disturbance test (0.5 m/s^2 for 1 s
  per axis, displacement < 2 cm) in {lift_sim}; Diversity = mean joint-angle standard deviation (rad);
  Time = wall-clock seconds per grasp on this CPU. Method {method}; {candidates} candidates per
  object, {objects} objects. Paper columns of the shadow row: GenDexGrasp on ShadowHand (MultiDex
  test set, GPU), not BODex.
paper:
  source: GenDexGrasp (Li et al. 2022), ShadowHand test set
  rows:
    shadow: {multidex_success: 0.7719, joints: 0.207, time_per_grasp_s: 16.42}
