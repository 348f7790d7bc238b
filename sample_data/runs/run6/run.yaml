# written by wavetank synth run
id: run6
water_depth_m: 0.515
wave:
  frequency_hz: 1.02
  paddle_stroke: middle
transducers:
  file: transducers.csv
  kind: pressure
  units: volt
  calibration: ../../../calib/transducers.yaml
  depth_m: 0.175
  x_m: [12, 12.2, 12.4, 12.6, 12.8, 13, 13.2, 13.4]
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
  t0_s: 44.2
