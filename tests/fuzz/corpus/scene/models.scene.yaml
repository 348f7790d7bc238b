# The switchable models (docs/twin.md): second-order Stokes, damping by the ice, added mass.
name: models
domain: {x_min_m: 0, barrier_x_m: 3, width_m: 0.2, water_depth_m: 0.515}
wave:
  amplitude_m: 0.02
  frequency_hz: 0.86
  theory: stokes2
  attenuation: {rate_per_m: 0.2}
floes: {shape: disc, size_m: 0.05, thickness_m: 0.006}
supply:
  initial: {concentration: 0.8, x_from_m: 1.0, x_to_m: 3.0}
hydrodynamics:
  added_mass: {heave: 2.0, surge: 0.1}
run: {duration_s: 1}
