#pragma once
// The imposed wave as the floes feel it: linear finite-depth (or deep) kinematics of
// src/waves/linear_wave.hpp with a smooth (1 - cos) start-up ramp, and optionally the surface
// Stokes drift added to the water velocity.

#include "twin/scene.hpp"
#include "waves/linear_wave.hpp"

namespace wavetank::twin {

/// The surface near a reference point x_ref, for fast elevation at many nearby points:
/// eta(x) = A_ramped cos(theta_ref + k (x - x_ref)) by angle addition, with a Taylor series
/// for the small angle k (x - x_ref) (exact to 1e-9 for |k dx| <= 0.1, std::cos beyond 0.5).
struct LocalSurface {
  double amplitude_m = 0.0, k_rad_per_m = 0.0, x_ref_m = 0.0, cos_ref = 1.0, sin_ref = 0.0;
  double direction = 1.0;
  bool series = true;
  double elevation(double x_m) const;
};

class WaveField {
 public:
  WaveField(const WaveSpec& spec, double depth_m, double gravity_m_per_s2);

  /// Ramp factor in [0, 1] at time t.
  double ramp(double t_s) const;
  double elevation(double x_m, double t_s) const;
  /// Local expansion of the surface about x_ref for points within `reach_m` of it.
  LocalSurface local(double x_ref_m, double t_s, double reach_m) const;
  /// Water velocity and acceleration at (x, z) (z clamped to calm water as LinearWave does).
  waves::Kinematics kinematics(double x_m, double z_m, double t_s) const;
  /// Surface Stokes drift (added to the horizontal velocity when the option is on).
  double stokes_drift_m_per_s() const { return stokes_; }
  /// Orbital horizontal displacement of the surface particle whose mean position is x.
  double surface_displacement_x_m(double x_m, double t_s) const;
  const waves::LinearWave& wave() const { return wave_; }
  double period_s() const;

 private:
  waves::LinearWave wave_;
  double ramp_s_;
  double stokes_;
  bool add_stokes_;
  double depth_m_;
};

}  // namespace wavetank::twin
