water_depth_m: 0.56
transducers: {file: transducers.csv, kind: elevation, units: metre, x_m: [1.0, 2.5, 4.0]}
floes: {shape: sphere, size_m: 0.04, thickness_m: 0.04, density_kg_m3: 917, friction: 0}
