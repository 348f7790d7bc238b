id: "run8"
water_depth_m: 0.515
water_density_kg_m3: 1025
wave:
  frequency_hz: 0.90
  paddle_stroke: middle
transducers:
  file: ./transducers.csv
  kind: pressure
  units: pascal
  depth_m: [0.335, 0.335]
  x_m: [12.0, 12.2]
  window_s: [20.0, 80.0]
floes:
  shape: disc
  size_m: 0.05
  thickness_m: 0.006
  concentration: 0.8
barrier_x_m: 15.0
