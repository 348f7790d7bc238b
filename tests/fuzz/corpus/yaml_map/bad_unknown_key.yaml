water_depth_m: 0.515
wave: {frequency_hz: 0.86, amplitude: 0.02}
floes: {size_m: 0.05, thickness_m: 0.006}
