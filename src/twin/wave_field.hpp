#pragma once
// The imposed wave as the floes feel it: linear finite-depth (or deep) kinematics of
// src/waves/linear_wave.hpp with a smooth (1 - cos) start-up ramp, and optionally the surface
// Stokes drift added to the water velocity. Two switchable models (off by default):
//  * wave.theory stokes2: second-order Stokes kinematics in finite depth (Dean & Dalrymple
//    1991, ch. 11): eta += A2 cos 2theta, A2 = (k A^2 / 4) cosh kh (2 + cosh 2kh) / sinh^3 kh,
//    and the potential's (3/8) A^2 omega cosh 2k(z+h) / sinh^4 kh sin 2theta term, all in
//    overflow-safe exponential form (deep water: A2 = k A^2 / 2, no second-order velocity).
//  * wave.attenuation: damping by the ice, A(x) = A0 exp(-alpha (x - x_e)) beyond x_e (in the
//    direction of travel), with the kinematics of the local amplitude (slowly varying amplitude,
//    alpha << k: the O(alpha / k) corrections to the phase and the profiles are left out;
//    second-order terms scale with A(x)^2).

#include <string>
#include <vector>

#include "twin/scene.hpp"
#include "twin/small_angle.hpp"
#include "waves/linear_wave.hpp"

namespace wavetank::twin {

/// The surface near a reference point x_ref, for fast elevation at many nearby points:
/// eta(x) = A_ramped cos(theta_ref + k (x - x_ref)) by angle addition, with a Taylor series
/// for the small angle k (x - x_ref) (exact to 1e-9 for |k dx| <= 0.1, std::cos beyond 0.5).
/// With the second order, + A2 cos 2theta; with attenuation, amplitudes x the decay at x.
struct LocalSurface {
  double amplitude_m = 0.0, k_rad_per_m = 0.0, x_ref_m = 0.0, cos_ref = 1.0, sin_ref = 0.0;
  double direction = 1.0;
  bool series = true;
  bool second_order = false;  // stokes2: amplitude2_m cos 2theta added
  double amplitude2_m = 0.0;
  bool attenuated = false;  // amplitudes x exp(-decay_per_m max(0, direction (x - from_x)))
  double decay_per_m = 0.0, decay_from_x_m = 0.0;
  double elevation(double x_m) const;
  /// A linear wave within the series' reach (no second order, no attenuation): elevation()
  /// is then plain_elevation(), inline for the quadrature's column loop.
  bool plain() const { return series && !second_order && !attenuated; }
  double plain_elevation(double x_m) const {
    double c, s;
    small_angle_cos_sin(k_rad_per_m * (x_m - x_ref_m), c, s);
    return amplitude_m * (cos_ref * c - sin_ref * s);
  }
  /// An upper bound of |d eta / dx| anywhere: A k, + A alpha with attenuation (the decay's
  /// slope; A(x) <= A), + 2 k A2 with the second order (a dry-floe test's slope bound).
  double slope_bound() const;
};

/// The wave's factors that depend on time alone (the start-up ramp and its rate), for the
/// many floes evaluated at one instant: WaveField::instant once, then local / kinematics.
struct WaveInstant {
  double t_s = 0.0;
  double ramp = 1.0;             // WaveField::ramp(t)
  double ramp_rate_per_s = 0.0;  // d ramp / dt (0 outside the ramp)
  // cos and sin of the phase's time part, phase - omega t (set by instant(): has_phase).
  bool has_phase = false;
  double cos_time = 1.0, sin_time = 0.0;
};

class WaveField {
 public:
  WaveField(const WaveSpec& spec, double depth_m, double gravity_m_per_s2);

  /// Ramp factor in [0, 1] at time t.
  double ramp(double t_s) const;
  /// The ramp and its rate at t (one cos and one sin inside the ramp, none after it).
  WaveInstant instant(double t_s) const;
  double elevation(double x_m, double t_s) const;
  /// Local expansion of the surface about x_ref for points within `reach_m` of it.
  LocalSurface local(double x_ref_m, double t_s, double reach_m) const;
  /// The same at an instant from instant(): with the phase table (tabulate_phase) covering
  /// x_ref, the reference phase k x_ref + (phase - omega t) by angle addition from the
  /// instant's cos / sin of the time part and the table's cos / sin of k x at the nearest node
  /// (the small-angle series over at most half a node spacing, |k dx| <= 0.025: truncation
  /// far below an ulp), no library call; a few ulps from std::cos / std::sin of the summed phase
  /// (whose own rounding, ulp(omega t), is the larger late in a run).
  LocalSurface local(double x_ref_m, const WaveInstant& now, double reach_m) const;
  /// Tabulate cos / sin of k x on nodes over [x_from_m, x_to_m] (spacing 0.05 / k) for local();
  /// outside the range (or if it would take over kMaxPhaseNodes nodes) local() calls the library.
  void tabulate_phase(double x_from_m, double x_to_m);
  /// Water velocity and acceleration at (x, z) (z clamped to calm water as LinearWave does).
  waves::Kinematics kinematics(double x_m, double z_m, double t_s) const;
  waves::Kinematics kinematics(double x_m, double z_m, const WaveInstant& now) const;
  /// The same at a point near the reference of `surface` (made by local() at the same
  /// instant): the phase by angle addition from the reference's cos / sin with the small-angle
  /// series when |k (x - x_ref)| <= 0.1 (truncation below 3e-17: rounding level), by the library
  /// beyond; and the deep-water profile e^{kz} by its series when |kz| <= 0.1 (the centre of
  /// buoyancy of a floating floe). Agrees with kinematics() to a few ulps.
  waves::Kinematics kinematics_near(const LocalSurface& surface, double x_m, double z_m,
                                    const WaveInstant& now) const;
  /// Surface Stokes drift (added to the horizontal velocity when the option is on); the
  /// upwave value (x A(x)^2 / A0^2 in the water velocity under an attenuating cover).
  double stokes_drift_m_per_s() const { return stokes_; }
  /// Orbital horizontal displacement of the surface particle whose mean position is x.
  double surface_displacement_x_m(double x_m, double t_s) const;
  const waves::LinearWave& wave() const { return wave_; }
  double period_s() const;
  /// Amplitude factor A(x) / A0 of the attenuation (1 without it or upwave of the edge).
  double attenuation_factor(double x_m) const;
  /// Second-harmonic amplitude A2 of the surface (0 for linear theory), unattenuated.
  double second_order_amplitude_m() const { return amplitude2_; }
  /// The scene's wave outside a model's range of validity (messages for the run's warnings).
  std::vector<std::string> validity_warnings() const;

 private:
  // The second-order terms alone (before attenuation and ramp).
  waves::Kinematics second_order(double x_m, double z_m, double t_s) const;
  // LinearWave::at's arithmetic from cos / sin of the phase and the depth profiles at z.
  waves::Kinematics linear_at(double cos_theta, double sin_theta, double z_m,
                              bool series_exp) const;
  // Everything kinematics() adds to the linear part: above-calm-water extrapolation,
  // attenuation, second order, ramp, Stokes drift.
  waves::Kinematics finish(waves::Kinematics k, double x_m, double z_m,
                           const WaveInstant& now) const;

  waves::LinearWave wave_;
  double ramp_s_;
  double stokes_;
  bool add_stokes_;
  double depth_m_;
  double bed_denominator_ = 1.0;  // -expm1(-2 k h): the profiles' 1 - e^{-2kh} (finite depth)
  // Above calm water the profiles rise as 1 + k tanh(kh) z (horizontal), 1 + k coth(kh) z.
  double rise_u_per_m_ = 0.0, rise_w_per_m_ = 0.0;
  // stokes2: A2 and the velocity amplitude B of u2 = B (e^{2k(z-h)} + e^{-2k(z+3h)}) cos 2theta
  bool second_order_ = false;
  double amplitude2_ = 0.0, velocity2_ = 0.0;
  // attenuation
  bool attenuated_ = false;
  double decay_per_m_ = 0.0, decay_from_x_m_ = 0.0;
  // The phase table (tabulate_phase): node j at x = phase_x_m_[j], cos / sin of direction k x.
  double phase_from_m_ = 0.0, phase_to_m_ = -1.0, phase_inv_step_per_m_ = 0.0;
  std::vector<double> phase_x_m_, phase_cos_, phase_sin_;
};

}  // namespace wavetank::twin
