water_depth_m: 0.5
[a, b]: 1
