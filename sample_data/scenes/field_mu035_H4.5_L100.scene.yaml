# Field-scale DEM case 23 (PHYSICS.md s. 5, Table 4 common values): H = 4.5 m,
# wavelength 100 m (deep water), floe friction 0.35, 8000 s simulated.
# Paper grade (fidelity full): about 6000 floes; hours of wall time. See docs/twin.md.
# Far feeder: the paper's setup (make_scenes.py's default). `--feeder near` writes the near
# feeder instead (supply.feeder.follow: pile at the far feeder's flux, docs/performance.md
# section 2a: within 5 % on two small cases, not yet checked at field scale).
name: field_mu035_H4.5_L100
fidelity: full
domain:
  x_min_m: 0.0
  barrier_x_m: 600.0
  width_m: 3.75
  sides: periodic
  water_depth_m: deep
wave:
  height_m: 4.5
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
  feeder: {concentration: 0.8, x_m: 1.0}
hydrodynamics:
  water_density_kg_m3: 1000
  form_drag: 0.6
  linear_damping: 0.4
  drag_on: bottom_layer   # only the bottom layer felt drag in the original model
  quadrature: 2
  every_steps: 4   # checked against every step (make_scenes.py)
run:
  duration_s: 8000
  dt_s: auto
probes:
  points: 5000
  interval_s: 10
  smoothing_m: 2.0
