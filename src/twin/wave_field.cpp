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

waves::Kinematics WaveField::kinematics(double x, double z, double t) const {
  waves::Kinematics k = wave_.at(x, z, t);
  const double r = ramp(t);
  k.eta_m *= r;
  k.u_m_per_s *= r;
  k.w_m_per_s *= r;
  k.ax_m_per_s2 *= r;
  k.az_m_per_s2 *= r;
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
