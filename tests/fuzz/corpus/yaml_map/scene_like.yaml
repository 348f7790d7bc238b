# a twin scene: nested maps, lists of maps, anchors
tank: {length_m: 30.0, width_m: 1.0, water_depth_m: 0.515}
wave: &w {amplitude_m: 0.018, frequency_hz: 0.86, theory: linear, ramp_s: 5}
floes:
  shape: square
  size_m: 0.05
  supply:
    - {kind: initial_cover, x_m: [14.0, 15.0], concentration: 0.9}
    - {kind: feeder, rate_per_s: 2, enabled: true}
probes: [{name: p1, x_m: 12.0}, {name: p2, x_m: 12.2}]
dt_s: auto
steps: 1e6
copy: *w
