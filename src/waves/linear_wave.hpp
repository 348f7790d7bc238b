#pragma once
// A regular linear (Airy) wave in finite or infinite depth: surface elevation, particle
// velocity and acceleration, pressure. x along the tank, z up from calm water (bed at -h).
// Hyperbolic ratios are evaluated in overflow-safe form, so kh from 1e-4 to 1e3 is fine.

#include "waves/dispersion.hpp"

namespace wavetank::waves {

struct WaveParameters {
  double amplitude_m = 0.0;  // A = H / 2
  double wave_number_rad_per_m = 0.0;
  double omega_rad_per_s = 0.0;
  double depth_m = kDeepWater;  // kDeepWater for deep water
  double phase_rad = 0.0;       // eta = A cos(k x - omega t + phase)
  double direction = +1.0;      // +1 travels towards +x, -1 towards -x (a reflected wave)
};

/// Builds parameters from amplitude, frequency and depth (k from the dispersion relation).
WaveParameters wave_from_frequency(double amplitude_m, double frequency_hz, double depth_m,
                                   double g = kGravity_m_per_s2);

struct Kinematics {
  double eta_m = 0.0;      // surface elevation
  double u_m_per_s = 0.0;  // horizontal velocity
  double w_m_per_s = 0.0;  // vertical velocity
  double ax_m_per_s2 = 0.0;
  double az_m_per_s2 = 0.0;
};

class LinearWave {
 public:
  explicit LinearWave(const WaveParameters& p);

  const WaveParameters& parameters() const { return p_; }
  /// Surface elevation at (x, t).
  double elevation(double x_m, double t_s) const;
  /// Velocity and acceleration at (x, z, t). Above calm water (z > 0) the kinematics are
  /// those at z = 0 (constant extrapolation, the usual choice for floating bodies in linear
  /// theory: Wheeler-style stretching differs only at second order in steepness).
  Kinematics at(double x_m, double z_m, double t_s) const;
  /// Dynamic pressure (Pa, excluding hydrostatic) at depth z below calm water (z >= 0 down).
  double dynamic_pressure_pa(double x_m, double depth_below_calm_m, double t_s,
                             double rho_kg_m3) const;
  /// Stokes drift speed at the surface, omega k A^2 coth-corrected for finite depth.
  double stokes_drift_surface_m_per_s() const;

 private:
  WaveParameters p_;
  double kh_;
};

}  // namespace wavetank::waves
