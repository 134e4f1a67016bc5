name: funnel
title: "Admission funnel on {hand}"
kind: funnel
stages: [admit]
methods: [synmandex, bodex, dexgraspnet, dexonomy, optimization_only]
caption: >-
  Among grounded candidates (FC-valid after refinement): IK-valid = UR5e reaches pregrasp, grasp and
  lift within 5 mm / 0.05 rad, collision-free; lift-admitted = A_coll ∧ A_FC ∧ A_IK ∧ A_lift in
  {lift_sim}. Grounded FC is the share of all candidates. {candidates} candidates per object,
  {objects} objects.
paper:
  source: SynManDex (arXiv 2606.09798), funnel (240 candidates per object)
  rows:
    synmandex: {grounded: 0.864, ik_valid: 0.823, lift_admitted: 0.658}
