# Main comparison (SynManDex, main table). Rates are over every candidate a method produced for
# the object set (fixed budget per object), as the paper counts them.
name: main
title: "Main comparison on {hand}"
stages: [bench, admit]
methods: [dexonomy, dexgraspnet, bodex, ultradexgrasp, synmandex]
columns:
  - {key: artifact, header: Artifact, from: spec}
  - {key: bimanual, header: Bimanual, from: spec}
  - {key: penetration_mm, header: Pen. mm, stat: mean, format: "{:.2f}"}
  - {key: fc_success, header: FC, stat: rate}
  - {key: bench_success, header: Bench success, stat: rate}
  - {key: bench_success_closing_push_mm, header: Closing push mm, stat: median, format: "{:.1f}"}
  - {key: bench_success_bodies_in_contact, header: Bodies in contact, stat: mean, format: "{:.1f}"}
  - {key: admitted, header: IK/lift, stat: rate}
  - {key: admitted, header: Objects solved, stat: objects_with_any}
caption: >-
  Pen. mm: mean penetration at the grasp keyframe; FC: share with Q_FC > 0 (Ferrari–Canny Q1, 8-edge
  cones, mu = {friction}); Bench success: floating-hand DexGraspBench disturbance test in {bench_sim};
  Closing push mm: in that test, the median over simulated candidates of how far the object moved
  from the pregrasp to the end of the squeeze; Bodies in contact: the mean number of hand bodies
  touching it (within 2 mm) then (0 where closing pushed it away);
  IK/lift: share passing A_coll ∧ A_FC ∧ A_IK ∧ A_lift on the UR5e in {lift_sim} (tau_z = 0.1 m);
  Objects solved: objects with at least one admitted grasp. {candidates} candidates per object,
  {objects} objects, seed {seed}. Paper columns are the SynManDex paper's XHand numbers
  (bimanual 36-DoF platform, 312 objects, 240 candidates), not measured here.
paper:
  source: SynManDex (arXiv 2606.09798), main comparison
  rows:
    dexonomy: {artifact: pose, bimanual: "no", penetration_mm: 4.7, fc_success: 0.425, bench_success: 0.368, admitted: 0.283}
    dexgraspnet: {artifact: pose, bimanual: "no", penetration_mm: 3.4, fc_success: 0.548, bench_success: 0.462, admitted: 0.339}
    bodex: {artifact: pose, bimanual: "no", penetration_mm: 1.4, fc_success: 0.746, bench_success: 0.635, admitted: 0.457}
    ultradexgrasp: {artifact: trajectory, bimanual: "yes", penetration_mm: 1.9, fc_success: 0.708, bench_success: 0.621, admitted: 0.586}
    synmandex: {artifact: trajectory, bimanual: "yes", penetration_mm: 0.6, fc_success: 0.864, bench_success: 0.789, admitted: 0.658}
