#include "waves/linear_wave.hpp"

#include <cmath>

namespace wavetank::waves {
namespace {

// Depth profiles of linear wave kinematics at height zeta = z + h above the bed, as
// functions of the depth below calm water, written to avoid cosh/sinh overflow:
//   cosh(k(z+h))/sinh(kh) = e^{kz} (1 + e^{-2k(z+h)}) / (1 - e^{-2kh})
//   sinh(k(z+h))/sinh(kh) = e^{kz} (1 - e^{-2k(z+h)}) / (1 - e^{-2kh})
struct Profiles {
  double horizontal;  // cosh(k(z+h))/sinh(kh)
  double vertical;    // sinh(k(z+h))/sinh(kh)
};

Profiles profiles(double k, double h, double z) {
  const double decay = std::exp(k * z);
  if (std::isinf(h)) return {decay, decay};
  const double denom = -std::expm1(-2.0 * k * h);
  const double bed = std::exp(-2.0 * k * (z + h));
  return {decay * (1.0 + bed) / denom, decay * (-std::expm1(-2.0 * k * (z + h))) / denom};
}

}  // namespace

WaveParameters wave_from_frequency(double amplitude_m, double frequency_hz, double depth_m,
                                   double g) {
  WaveParameters p;
  p.amplitude_m = amplitude_m;
  p.omega_rad_per_s = 2.0 * kPi * frequency_hz;
  p.depth_m = depth_m;
  p.wave_number_rad_per_m = wave_number(p.omega_rad_per_s, depth_m, g);
  return p;
}

LinearWave::LinearWave(const WaveParameters& p) : p_(p), kh_(p.wave_number_rad_per_m * p.depth_m) {}

double LinearWave::elevation(double x, double t) const {
  const double theta =
      p_.direction * p_.wave_number_rad_per_m * x - p_.omega_rad_per_s * t + p_.phase_rad;
  return p_.amplitude_m * std::cos(theta);
}

Kinematics LinearWave::at(double x, double z, double t) const {
  const double k = p_.wave_number_rad_per_m;
  const double w = p_.omega_rad_per_s;
  const double theta = p_.direction * k * x - w * t + p_.phase_rad;
  const double zc = std::fmin(z, 0.0);
  const double h = p_.depth_m;
  const double zb = std::isinf(h) ? zc : std::fmax(zc, -h);
  const Profiles pr = profiles(k, h, zb);
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  const double a = p_.amplitude_m;
  Kinematics out;
  out.eta_m = a * c;
  out.u_m_per_s = p_.direction * a * w * pr.horizontal * c;
  out.w_m_per_s = a * w * pr.vertical * s;
  out.ax_m_per_s2 = p_.direction * a * w * w * pr.horizontal * s;
  out.az_m_per_s2 = -a * w * w * pr.vertical * c;
  return out;
}

double LinearWave::dynamic_pressure_pa(double x, double depth_below, double t, double rho) const {
  const double r = pressure_response(p_.wave_number_rad_per_m, p_.depth_m, depth_below);
  return rho * kGravity_m_per_s2 * r * elevation(x, t);
}

double LinearWave::stokes_drift_surface_m_per_s() const {
  // U_s(0) = omega k A^2 cosh(2kh) / (2 sinh^2 kh); -> omega k A^2 in deep water.
  const double base =
      p_.omega_rad_per_s * p_.wave_number_rad_per_m * p_.amplitude_m * p_.amplitude_m;
  if (std::isinf(p_.depth_m) || kh_ > 20.0) return base;
  const double e = std::exp(-2.0 * kh_);
  // cosh(2kh) / (2 sinh^2 kh) = (1 + e^2) / (1 - e)^2 with e = e^{-2kh}.
  const double one_minus = -std::expm1(-2.0 * kh_);
  return base * (1.0 + e * e) / (one_minus * one_minus);
}

}  // namespace wavetank::waves
