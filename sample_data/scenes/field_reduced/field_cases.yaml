# The 27 field-scale DEM cases (PHYSICS.md section 5; Dai et al. 2004 Table 4) at the
# REDUCED preset (docs/twin.md "Field cases, reduced preset"; written by
# ../make_scenes.py; the groups interleaved), for `wavetank sweep field_cases.yaml --out DIR`;
# sample_data/field_reduced/results.csv is its shipped table.
cases:
  - {scene: field_mu0_H1.0_L100.scene.yaml, group: frictionless}
  - {scene: field_mu035_H2.5_L100.scene.yaml, group: frictional}
  - {scene: field_mu0_H1.0_L80.scene.yaml, group: frictionless}
  - {scene: field_mu035_H2.5_L80.scene.yaml, group: frictional}
  - {scene: field_mu0_H2.5_L100.scene.yaml, group: frictionless}
  - {scene: field_mu035_H3.0_L100.scene.yaml, group: frictional}
  - {scene: field_mu0_H2.5_L80.scene.yaml, group: frictionless}
  - {scene: field_mu035_H3.0_L120.scene.yaml, group: frictional}
  - {scene: field_mu0_H3.0_L100.scene.yaml, group: frictionless}
  - {scene: field_mu035_H3.5_L100.scene.yaml, group: frictional}
  - {scene: field_mu0_H3.0_L60.scene.yaml, group: frictionless}
  - {scene: field_mu035_H3.5_L120.scene.yaml, group: frictional}
  - {scene: field_mu0_H3.0_L80.scene.yaml, group: frictionless}
  - {scene: field_mu035_H3.5_L80.scene.yaml, group: frictional}
  - {scene: field_mu0_H3.5_L100.scene.yaml, group: frictionless}
  - {scene: field_mu035_H4.0_L100.scene.yaml, group: frictional}
  - {scene: field_mu0_H3.5_L80.scene.yaml, group: frictionless}
  - {scene: field_mu035_H4.0_L120.scene.yaml, group: frictional}
  - {scene: field_mu0_H4.0_L100.scene.yaml, group: frictionless}
  - {scene: field_mu035_H4.5_L100.scene.yaml, group: frictional}
  - {scene: field_mu0_H4.0_L120.scene.yaml, group: frictionless}
  - {scene: field_mu035_H4.5_L120.scene.yaml, group: frictional}
  - {scene: field_mu0_H4.0_L80.scene.yaml, group: frictionless}
  - {scene: field_mu0_H4.5_L100.scene.yaml, group: frictionless}
  - {scene: field_mu0_H4.5_L80.scene.yaml, group: frictionless}
  - {scene: field_mu0_H5.0_L100.scene.yaml, group: frictionless}
  - {scene: field_mu0_H5.0_L80.scene.yaml, group: frictionless}
