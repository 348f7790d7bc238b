id: run5
water_depth_m: 0.515
wave: {frequency_hz: 0.86, paddle_stroke: maximum}   # nominal settings only
transducers:
  file: transducers.csv
  units: volt
  calibration: calibration.yaml
  depth_m: 0.175
  x_m: [12.0, 12.2, 12.4, 12.6, 12.8, 13.0, 13.2, 13.4]
video: {file: side_window.avi, camera: side_camera.yaml, t0_s: 0.0}
floes: {shape: square, size_m: 0.05, thickness_m: 0.006, density_kg_m3: 900, friction: 0.3}
barrier_x_m: 15.0
