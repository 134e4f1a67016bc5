name: ablation
title: "Ablation on {hand}"
stages: [human_likeness]
methods: [synmandex, synmandex_geort, optimization_only, retarget_only]
# GeoRT's learned retargeting map in place of sdx's flexion map (docs/methods.md, "Retargeting").
variants:
  synmandex_geort: {base: synmandex, seeder_config: {joint_map: geort}}
labels: {synmandex: SynManDex full, synmandex_geort: "SynManDex, GeoRT map", optimization_only: Optimization-only, retarget_only: Retarget-only}
columns:
  - {key: penetration_mm, header: Pen. mm, stat: mean, format: "{:.2f}"}
  - {key: contact_success, header: Contact, stat: rate}
  - {key: fc_success, header: FC, stat: rate}
  - {key: human_likeness, header: Human-likeness (proxy), stat: mean, format: "{:.2f}"}
caption: >-
  Contact: share of candidates with at least 3 fingertip contacts (|sdf| <= 2 mm). Human-likeness is
  sdx's computed proxy on a 1-5 scale (docs/metrics.md), not the paper's human ratings. G1 and PCD
  are not defined in the source and are not reproduced. {candidates} candidates per object,
  {objects} objects, seed {seed}.
paper:
  source: SynManDex (arXiv 2606.09798), ablation (human-likeness there is rated, here a proxy)
  rows:
    synmandex: {penetration_mm: 0.6, contact_success: 0.892, fc_success: 0.864, human_likeness: 4.67}
    optimization_only: {penetration_mm: 0.67, contact_success: 0.716, fc_success: 0.791, human_likeness: 2.81}
    retarget_only: {penetration_mm: 8.3, contact_success: 0.347, fc_success: 0.123, human_likeness: 4.18}
