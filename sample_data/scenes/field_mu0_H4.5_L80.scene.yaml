# Field-scale DEM case 7 (PHYSICS.md s. 5, Table 4 common values): H = 4.5 m,
# wavelength 80 m (deep water), floe friction 0.0, 8000 s simulated.
# Paper grade (fidelity full): about 6000 floes; hours of wall time. See docs/twin.md.
# Near feeder (make_scenes.py --feeder near, the default): the cover enters 30 m upwave of
# the rafted zone at C0 = 0.8 and at the far feeder's own flux (drift: far_flux: a far-feeder
# pre-run of ~35 periods on this strip measures it), and the clock starts when the paper's
# feeder at x = 1 m would have brought it there at that speed (docs/twin.md "Field cases at
# speed"; its error against the far feeder: docs/performance.md section 2a);
# `python3 make_scenes.py --feeder far` writes the paper's setup (feeder: {concentration: 0.8,
# x_m: 1.0}, the whole drift simulated).
name: field_mu0_H4.5_L80
fidelity: full
domain:
  x_min_m: 0.0
  barrier_x_m: 600.0
  width_m: 3.75
  sides: periodic
  water_depth_m: deep
wave:
  height_m: 4.5
  wavelength_m: 80
  ramp_periods: 3
floes:
  shape: disc
  size_m: 1.0
  thickness_m: 0.167
  density_kg_m3: 900
  friction: 0.0
  restitution: 0.25
  stiffness_n_per_m: 167000
supply:
  feeder: {concentration: 0.8, x_m: 1.0, follow: pile, gap_m: 30, drift: far_flux}
hydrodynamics:
  water_density_kg_m3: 1000
  form_drag: 0.6
  linear_damping: 0.4
  drag_on: bottom_layer   # only the bottom layer felt drag in the original model
  quadrature: 2
run:
  duration_s: 8000
  dt_s: auto
probes:
  points: 5000
  interval_s: 10
  smoothing_m: 2.0
