# written by wavetank synth run
id: run4
water_depth_m: 0.515
wave:
  frequency_hz: 0.82
  paddle_stroke: maximum
transducers:
  file: transducers.csv
  kind: pressure
  units: volt
  calibration: ../../../calib/transducers.yaml
  depth_m: 0.175
  x_m: [12, 12.25, 12.5, 12.75, 13, 13.25, 13.5, 13.75]
floes:
  shape: square
  size_m: 0.05
  thickness_m: 0.006
  density_kg_m3: 900
  friction: 0
  concentration: 1
barrier_x_m: 15
video:
  file: side_window.avi
  camera: side_camera.yaml
  t0_s: 37.5
