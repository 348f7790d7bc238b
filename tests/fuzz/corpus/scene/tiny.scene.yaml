name: k
wave: {amplitude_m: 0.015, frequency_hz: 1.0}
domain: {x_min_m: 0.0, barrier_x_m: 1.0, width_m: 0.3, sides: periodic, water_depth_m: 0.5}
floes: {shape: square, size_m: 0.05, thickness_m: 0.006, density_kg_m3: 900}
supply: {initial: {concentration: 0.5, x_from_m: 0.5, x_to_m: 1.0}}
run: {duration_s: 8.0}
