# Tank run 3 (PHYSICS.md Table 1): water depth 0.515 m, 0.78 Hz, paddle stroke maximum.
# Default-fidelity tank strip (docs/twin.md): the last 1.369 m before the barrier, periodic
# width of four blocks, 40.0 wave periods, closed cover (C = 1) plus a closed-cover
# feeder (the compaction phase skipped); strip and duration sized from the theory's
# h = 13.7 mm. The amplitude is a nominal value for the stroke; the campaign
# replaces it with the measured incident amplitude (and re-sizes the strip).
name: run3
fidelity: default
domain:
  x_min_m: 13.631
  barrier_x_m: 15.0
  width_m: 0.2
  sides: periodic
  water_depth_m: 0.515
wave:
  amplitude_m: 0.025
  frequency_hz: 0.78
  ramp_periods: 2
floes:
  shape: square
  size_m: 0.05
  thickness_m: 0.006
  density_kg_m3: 900     # not given for the plastic: 900 assumed (PHYSICS.md s. 4)
  friction: 0.0
  restitution: 0.25
  collision_time_s: 0.015
supply:
  initial: {concentration: 1.0, x_from_m: 13.681, x_to_m: 15.0}
  feeder: {concentration: 1.0, x_m: 13.681}
  heave_jitter_m: 0.00012   # the presets' seeded pose: the seed's only room at C = 1
  tilt_jitter_deg: 0.275
hydrodynamics:
  quadrature: 1
run:
  duration_s: 51.282
  max_duration_s: 102.564   # on to the plateau, as the preset
  dt_s: auto
  dt_safety: 0.4
probes:
  points: 300
  interval_s: 0.3205
