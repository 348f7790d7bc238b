# Tank run 1 (PHYSICS.md Table 1): water depth 0.56 m, 0.86 Hz, paddle stroke maximum.
# Default-fidelity tank strip (docs/twin.md): the last 1.195 m before the barrier, periodic
# width of four blocks, 30 wave periods. The amplitude is a nominal value for the stroke;
# the campaign replaces it with the measured incident amplitude.
name: run1
fidelity: default
domain:
  x_min_m: 13.805
  barrier_x_m: 15.0
  width_m: 0.2
  sides: periodic
  water_depth_m: 0.56
wave:
  amplitude_m: 0.025
  frequency_hz: 0.86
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
  initial: {concentration: 0.8, x_from_m: 13.855, x_to_m: 15.0}
  feeder: {concentration: 0.8, x_m: 13.855}
hydrodynamics:
  quadrature: 1
run:
  duration_s: 34.884
  dt_s: auto
probes:
  points: 300
  interval_s: 0.2907
