#include "twin/wave_field.hpp"

#include <cmath>

namespace wavetank::twin {

WaveField::WaveField(const WaveSpec& spec, double depth_m, double g)
    : wave_([&] {
        waves::WaveParameters p =
            waves::wave_from_frequency(spec.amplitude_m, spec.frequency_hz, depth_m, g);
        p.phase_rad = spec.phase_rad;
        return p;
      }()),
      ramp_s_(spec.ramp_periods / spec.frequency_hz),
      stokes_(wave_.stokes_drift_surface_m_per_s()),
      add_stokes_(spec.stokes_drift),
      depth_m_(depth_m) {}

double WaveField::period_s() const { return 2.0 * waves::kPi / wave_.parameters().omega_rad_per_s; }

double WaveField::ramp(double t) const {
  if (ramp_s_ <= 0.0 || t >= ramp_s_) return 1.0;
  if (t <= 0.0) return 0.0;
  return 0.5 * (1.0 - std::cos(waves::kPi * t / ramp_s_));
}

double WaveField::elevation(double x, double t) const { return ramp(t) * wave_.elevation(x, t); }

namespace {
// Above this |k dx| the Taylor series of the local surface loses accuracy: use std::cos.
constexpr double kSeriesLimit = 0.5;
}  // namespace

LocalSurface WaveField::local(double x_ref, double t, double reach) const {
  const auto& p = wave_.parameters();
  LocalSurface s;
  s.amplitude_m = ramp(t) * p.amplitude_m;
  s.k_rad_per_m = p.direction * p.wave_number_rad_per_m;
  s.x_ref_m = x_ref;
  const double theta = s.k_rad_per_m * x_ref - p.omega_rad_per_s * t + p.phase_rad;
  s.cos_ref = std::cos(theta);
  s.sin_ref = std::sin(theta);
  s.series = std::fabs(p.wave_number_rad_per_m * reach) <= kSeriesLimit;
  return s;
}

double LocalSurface::elevation(double x) const {
  const double u = k_rad_per_m * (x - x_ref_m);
  double c, s;
  if (series) {
    const double u2 = u * u;
    c = 1.0 - u2 * (0.5 - u2 * (1.0 / 24.0 - u2 * (1.0 / 720.0 - u2 / 40320.0)));
    s = u * (1.0 - u2 * (1.0 / 6.0 - u2 * (1.0 / 120.0 - u2 * (1.0 / 5040.0 - u2 / 362880.0))));
  } else {
    c = std::cos(u);
    s = std::sin(u);
  }
  return amplitude_m * (cos_ref * c - sin_ref * s);
}

waves::Kinematics WaveField::kinematics(double x, double z, double t) const {
  waves::Kinematics k = wave_.at(x, z, t);
  if (z > 0.0) {
    // Above calm water: first-order Taylor extrapolation of the profiles (d/dz ln u = k tanh kh,
    // d/dz ln w = k coth kh). LinearWave's constant extrapolation would lose a quarter of the
    // Stokes drift of a surface-following floe in deep water (docs/twin.md).
    const auto& p = wave_.parameters();
    const double kk = p.wave_number_rad_per_m;
    const double kh = kk * depth_m_;
    const double th = std::isinf(depth_m_) || kh > 20.0 ? 1.0 : std::tanh(kh);
    const double fu = 1.0 + kk * th * z, fw = 1.0 + kk / th * z;
    k.u_m_per_s *= fu;
    k.ax_m_per_s2 *= fu;
    k.w_m_per_s *= fw;
    k.az_m_per_s2 *= fw;
  }
  const double r = ramp(t);
  // The acceleration is the time derivative of the ramped velocity (r a + r' u): with r a
  // alone a floe would leave the ramp with a spurious mean velocity of order A omega r'.
  double rate = 0.0;
  if (ramp_s_ > 0.0 && t > 0.0 && t < ramp_s_) {
    rate = 0.5 * waves::kPi / ramp_s_ * std::sin(waves::kPi * t / ramp_s_);
  }
  k.ax_m_per_s2 = r * k.ax_m_per_s2 + rate * k.u_m_per_s;
  k.az_m_per_s2 = r * k.az_m_per_s2 + rate * k.w_m_per_s;
  k.eta_m *= r;
  k.u_m_per_s *= r;
  k.w_m_per_s *= r;
  if (add_stokes_) k.u_m_per_s += r * r * stokes_;
  return k;
}

double WaveField::surface_displacement_x_m(double x, double t) const {
  const auto& p = wave_.parameters();
  const double theta = p.wave_number_rad_per_m * x - p.omega_rad_per_s * t + p.phase_rad;
  // xi = -A cosh(kh)/sinh(kh) sin(theta) at the surface (coth -> 1 in deep water).
  const double kh = p.wave_number_rad_per_m * depth_m_;
  const double coth = std::isinf(depth_m_) || kh > 20.0 ? 1.0 : 1.0 / std::tanh(kh);
  return -ramp(t) * p.amplitude_m * coth * std::sin(theta);
}

}  // namespace wavetank::twin
