# Field-scale DEM case 22, REDUCED PRESET (docs/twin.md "Field cases, reduced preset"; not
# paper grade): H = 4.0 m, wavelength 100 m (deep water), floe friction 0.35.
# Table 4's physics as in ../field_mu035_H4.0_L100.scene.yaml (disc 1 m x 0.167 m, k_n 167 kN/m,
# e 0.25, form drag 0.6, linear damping 0.4, drag on the bottom layer, periodic 3.75 m), but
# the tank's default-fidelity reduction: a closed cover (C = 1) from the start and a
# closed-cover feeder (the single-layer drift-in and compaction are skipped), the strip
# and the run sized from the theory, and dt = 0.4 of the stability limit (the paper-grade
# scenes: 0.2). Sizing (make_scenes.py field_reduced_sizing; exact root at
# K_c/K_r' = 10^2.64, C = 1, beta = 0.0272):
#   h_pred = max(u / k, 1.5 d) = 0.422 m (2.5 d)
#   zone   = 3 D + 2 A (deep water: 2 A coth kh = H) = 7.00 m
#   strip  = max(8 D, zone (1 + h_pred / d) + 4 D) = 28.68 m
#   t_zone = zone (h_pred - d) / (V d), V = omega k A^2 (surface Stokes drift 0.197 m/s) = 54 s
#   run    = clamp(max(4/3 (ramp + t_zone), 40 T), 30 T, 60 T) = 320.1 s (40.0 periods of 8.00 s)
# Probes: the paper-grade scenes' 0.12 m spacing over the strip, a sample every quarter period.
# `fidelity: default`: the twin's default-fidelity numerics and supply (docs/twin.md), which a
# scene file only reports.
name: field_mu035_H4.0_L100
fidelity: default
domain:
  x_min_m: 571.32
  barrier_x_m: 600.0
  width_m: 3.75
  sides: periodic
  water_depth_m: deep
wave:
  height_m: 4.0
  wavelength_m: 100
  ramp_periods: 3
floes:
  shape: disc
  size_m: 1.0
  thickness_m: 0.167
  density_kg_m3: 900
  friction: 0.35
  restitution: 0.25
  stiffness_n_per_m: 167000
supply:
  initial: {concentration: 1.0, x_from_m: 572.32, x_to_m: 600.0}
  feeder: {concentration: 1.0, x_m: 572.32}
hydrodynamics:
  water_density_kg_m3: 1000
  form_drag: 0.6
  linear_damping: 0.4
  drag_on: bottom_layer   # only the bottom layer felt drag in the original model
  quadrature: 2
run:
  duration_s: 320.1
  dt_s: auto
  dt_safety: 0.4
probes:
  points: 239
  interval_s: 2.001
  smoothing_m: 2.0
