name: shadow-seed
title: "Shadow Hand seed diagnostic"
stages: [admit]
hand: shadow
methods: [bodex, bodex_human_seed]
# A variant is an existing method with parts of its spec replaced: a config change, not new code.
variants:
  bodex_human_seed: {base: bodex, seeder: human_prior}
labels: {bodex: BODex initialization, bodex_human_seed: Human (MANO-to-Shadow) seed}
columns:
  - {key: admitted, header: Valid, stat: count_of_total}
  - {key: fc_success, header: FC, stat: rate}
  - {key: penetration_mm, header: Pen. mm, stat: mean, format: "{:.2f}"}
caption: >-
  BODex's bilevel refiner on Shadow with its own convex-hull seeds and with the human prior's seeds
  (a config change: the seeder swapped). Valid = admitted (A_coll ∧ A_FC ∧ A_IK ∧ A_lift).
  {candidates} candidates per object, {objects} objects, seed {seed}.
paper:
  source: SynManDex (arXiv 2606.09798), Shadow Hand diagnostic (384 candidates)
  rows:
    bodex: {admitted: 96/384, fc_success: 0.443, penetration_mm: 1.8}
    bodex_human_seed: {admitted: 142/384, fc_success: 0.615, penetration_mm: 1.2}
