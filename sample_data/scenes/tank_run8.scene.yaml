# Tank run 8 (PHYSICS.md Table 1): water depth 0.515 m, 0.9 Hz, paddle stroke middle.
# Default-fidelity tank strip (docs/twin.md): the last 1.092 m before the barrier, periodic
# width of four blocks, 30 wave periods. The amplitude is a nominal value for the stroke;
# the campaign replaces it with the measured incident amplitude.
name: run8
fidelity: default
domain:
  x_min_m: 13.908
  barrier_x_m: 15.0
  width_m: 0.2
  sides: periodic
  water_depth_m: 0.515
wave:
  amplitude_m: 0.018
  frequency_hz: 0.9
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
  initial: {concentration: 0.8, x_from_m: 13.958, x_to_m: 15.0}
  feeder: {concentration: 0.8, x_m: 13.958}
hydrodynamics:
  quadrature: 1
run:
  duration_s: 33.333
  dt_s: auto
probes:
  points: 300
  interval_s: 0.2778
