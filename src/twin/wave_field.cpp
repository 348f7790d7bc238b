#include "twin/wave_field.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace wavetank::twin {
namespace {
// kh beyond which tanh kh = 1 and e^{-2kh} = 0 in double precision (asymptotic deep forms).
constexpr double kDeepKh = 20.0;
// stokes2 is out of range when the second harmonic makes a secondary crest in the trough
// (A2 > A / 4: eta'' changes sign at theta = pi) ...
constexpr double kSecondaryCrestRatio = 0.25;
// ... or in shallow water beyond Ursell 8 pi^2 / 3 (Hedges 1995; cnoidal theory applies).
constexpr double kMaxUrsell = 8.0 * waves::kPi * waves::kPi / 3.0;
// Attenuation: the slowly varying amplitude model is warned beyond alpha = k / 10.
constexpr double kSlowDecayRatio = 0.1;
}  // namespace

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
      depth_m_(depth_m) {
  const auto& p = wave_.parameters();
  const double k = p.wave_number_rad_per_m, a = p.amplitude_m;
  if (spec.theory == WaveTheory::kStokes2) {
    second_order_ = true;
    // e = e^{-2kh}: cosh kh (2 + cosh 2kh) / sinh^3 kh = 2 (1 + e)(1 + 4e + e^2) / (1 - e)^3 and
    // (3/4) cosh 2k(z+h) / sinh^4 kh = 6 (e^{2k(z-h)} + e^{-2k(z+3h)}) / (1 - e)^4.
    const bool deep = std::isinf(depth_m) || k * depth_m > kDeepKh;
    const double e = deep ? 0.0 : std::exp(-2.0 * k * depth_m);
    const double one_minus = deep ? 1.0 : -std::expm1(-2.0 * k * depth_m);
    amplitude2_ =
        0.5 * k * a * a * (1.0 + e) * (1.0 + 4.0 * e + e * e) / (one_minus * one_minus * one_minus);
    // Deep water: the second-order potential vanishes (its profile is e^{-2kh} e^{2kz}).
    velocity2_ = std::isinf(depth_m) ? 0.0
                                     : 6.0 * a * a * p.omega_rad_per_s * k /
                                           (one_minus * one_minus * one_minus * one_minus);
  }
  if (std::isfinite(depth_m)) bed_denominator_ = -std::expm1(-2.0 * k * depth_m);
  {
    const double kh = k * depth_m;
    const double th = std::isinf(depth_m) || kh > kDeepKh ? 1.0 : std::tanh(kh);
    rise_u_per_m_ = k * th;
    rise_w_per_m_ = k / th;
  }
  if (spec.attenuation_per_m > 0.0) {
    attenuated_ = true;
    decay_per_m_ = spec.attenuation_per_m;
    decay_from_x_m_ = spec.attenuation_from_x_m;
  }
}

double WaveField::attenuation_factor(double x) const {
  if (!attenuated_) return 1.0;
  const double inside = wave_.parameters().direction * (x - decay_from_x_m_);
  return inside > 0.0 ? std::exp(-decay_per_m_ * inside) : 1.0;
}

std::vector<std::string> WaveField::validity_warnings() const {
  std::vector<std::string> out;
  const auto& p = wave_.parameters();
  const double k = p.wave_number_rad_per_m, a = p.amplitude_m;
  if (second_order_ && a > 0.0) {
    std::ostringstream w;
    if (amplitude2_ > kSecondaryCrestRatio * a) {
      w << "stokes2: second-harmonic amplitude " << amplitude2_ / a
        << " x A exceeds 1/4: the trough grows a secondary crest (second order is out of range)";
      out.push_back(w.str());
      w.str("");
    }
    if (std::isfinite(depth_m_)) {
      const double wavelength = 2.0 * waves::kPi / k;
      const double ursell = 2.0 * a * wavelength * wavelength / (depth_m_ * depth_m_ * depth_m_);
      if (ursell > kMaxUrsell) {
        w << "stokes2: Ursell number H L^2 / h^3 = " << ursell
          << " exceeds 8 pi^2 / 3 = 26: a shallow-water (cnoidal) wave, not a Stokes wave";
        out.push_back(w.str());
      }
    }
  }
  if (attenuated_ && decay_per_m_ > kSlowDecayRatio * k) {
    std::ostringstream w;
    w << "wave.attenuation: rate " << decay_per_m_ << " 1/m is " << decay_per_m_ / k
      << " of the wave number: the slowly varying amplitude model needs rate << k";
    out.push_back(w.str());
  }
  return out;
}

double WaveField::period_s() const { return 2.0 * waves::kPi / wave_.parameters().omega_rad_per_s; }

double WaveField::ramp(double t) const {
  if (ramp_s_ <= 0.0 || t >= ramp_s_) return 1.0;
  if (t <= 0.0) return 0.0;
  return 0.5 * (1.0 - std::cos(waves::kPi * t / ramp_s_));
}

WaveInstant WaveField::instant(double t) const {
  WaveInstant now;
  now.t_s = t;
  now.ramp = ramp(t);
  // The acceleration is the time derivative of the ramped velocity (r a + r' u): with r a
  // alone a floe would leave the ramp with a spurious mean velocity of order A omega r'.
  if (ramp_s_ > 0.0 && t > 0.0 && t < ramp_s_) {
    now.ramp_rate_per_s = 0.5 * waves::kPi / ramp_s_ * std::sin(waves::kPi * t / ramp_s_);
  }
  const auto& p = wave_.parameters();
  const double time_phase = p.phase_rad - p.omega_rad_per_s * t;
  now.cos_time = std::cos(time_phase);
  now.sin_time = std::sin(time_phase);
  now.has_phase = true;
  return now;
}

double WaveField::elevation(double x, double t) const {
  if (!second_order_ && !attenuated_) return ramp(t) * wave_.elevation(x, t);
  const double f = attenuation_factor(x);
  double eta = f * wave_.elevation(x, t);
  if (second_order_) {
    const auto& p = wave_.parameters();
    const double theta =
        p.direction * p.wave_number_rad_per_m * x - p.omega_rad_per_s * t + p.phase_rad;
    eta += f * f * amplitude2_ * std::cos(2.0 * theta);
  }
  return ramp(t) * eta;
}

namespace {
// Above this |k dx| the Taylor series of the local surface loses accuracy: use std::cos.
constexpr double kSeriesLimit = 0.5;
// The kinematics near a local surface's reference take the series up to this |k dx| and the
// deep-water profile e^{kz} up to this |kz|: their truncation, u^10 / 10!, is 3e-17 there
// (below half an ulp), so the values are the library's to rounding.
constexpr double kKinematicsSeriesLimit = 0.1;
// The phase table's node spacing in k x (rad): a point is at most half of it from its node,
// where the series' truncation is (0.025)^10 / 10! ~ 3e-23.
constexpr double kPhaseNodeRad = 0.05;
// Above this many nodes (a domain of 160 000 wavelengths) local() keeps the library call.
constexpr double kMaxPhaseNodes = 1 << 20;
}  // namespace

void WaveField::tabulate_phase(double x_from, double x_to) {
  phase_x_m_.clear();
  phase_cos_.clear();
  phase_sin_.clear();
  phase_from_m_ = 0.0;
  phase_to_m_ = -1.0;  // empty
  const auto& p = wave_.parameters();
  const double k = p.wave_number_rad_per_m;
  if (!(k > 0.0) || !(x_to > x_from) || !std::isfinite(x_to - x_from)) return;
  const double step = kPhaseNodeRad / k;
  const double nodes = std::floor((x_to - x_from) / step) + 2.0;
  if (!(nodes <= kMaxPhaseNodes)) return;
  phase_from_m_ = x_from;
  phase_inv_step_per_m_ = 1.0 / step;
  const auto n = static_cast<std::size_t>(nodes);
  phase_x_m_.resize(n);
  phase_cos_.resize(n);
  phase_sin_.resize(n);
  // The nodes' phases in long double: k x exact to its 64-bit rounding, so each entry is the
  // correctly rounded cos / sin of the double inputs' product (the library path's k x rounds
  // to an ulp of k x, 7e-15 at 400 m of a field wave).
  const long double kd = static_cast<long double>(p.direction) * k;
  for (std::size_t j = 0; j < n; ++j) {
    const double x = x_from + static_cast<double>(j) * step;
    phase_x_m_[j] = x;
    phase_cos_[j] = static_cast<double>(std::cos(kd * x));
    phase_sin_[j] = static_cast<double>(std::sin(kd * x));
  }
  phase_to_m_ = x_to;
}

LocalSurface WaveField::local(double x_ref, double t, double reach) const {
  return local(x_ref, instant(t), reach);
}

LocalSurface WaveField::local(double x_ref, const WaveInstant& now, double reach) const {
  const auto& p = wave_.parameters();
  const double t = now.t_s;
  LocalSurface s;
  s.amplitude_m = now.ramp * p.amplitude_m;
  s.k_rad_per_m = p.direction * p.wave_number_rad_per_m;
  s.x_ref_m = x_ref;
  if (now.has_phase && x_ref >= phase_from_m_ && x_ref <= phase_to_m_) {
    // cos / sin of k x_ref from the nearest node's by the series, then + (phase - omega t).
    const auto j = static_cast<std::size_t>((x_ref - phase_from_m_) * phase_inv_step_per_m_ + 0.5);
    double cu, su;
    small_angle_cos_sin(s.k_rad_per_m * (x_ref - phase_x_m_[j]), cu, su);
    const double ck = phase_cos_[j] * cu - phase_sin_[j] * su;
    const double sk = phase_sin_[j] * cu + phase_cos_[j] * su;
    s.cos_ref = ck * now.cos_time - sk * now.sin_time;
    s.sin_ref = sk * now.cos_time + ck * now.sin_time;
  } else {
    const double theta = s.k_rad_per_m * x_ref - p.omega_rad_per_s * t + p.phase_rad;
    s.cos_ref = std::cos(theta);
    s.sin_ref = std::sin(theta);
  }
  s.series = std::fabs(p.wave_number_rad_per_m * reach) <= kSeriesLimit;
  s.direction = p.direction;
  if (second_order_) {
    s.second_order = true;
    s.amplitude2_m = now.ramp * amplitude2_;
  }
  if (attenuated_) {
    s.attenuated = true;
    s.decay_per_m = decay_per_m_;
    s.decay_from_x_m = decay_from_x_m_;
  }
  return s;
}

double LocalSurface::elevation(double x) const {
  const double u = k_rad_per_m * (x - x_ref_m);
  double c, s;
  if (series) {
    small_angle_cos_sin(u, c, s);
  } else {
    c = std::cos(u);
    s = std::sin(u);
  }
  if (!second_order && !attenuated) return amplitude_m * (cos_ref * c - sin_ref * s);
  const double cos_theta = cos_ref * c - sin_ref * s;
  const double inside = direction * (x - decay_from_x_m);
  const double f = attenuated && inside > 0.0 ? std::exp(-decay_per_m * inside) : 1.0;
  double eta = f * amplitude_m * cos_theta;
  if (second_order) eta += f * f * amplitude2_m * (2.0 * cos_theta * cos_theta - 1.0);
  return eta;
}

double LocalSurface::slope_bound() const {
  const double k = std::fabs(k_rad_per_m);
  // d/dx of f A cos th + f^2 A2 cos 2th with f = exp(-alpha x'), f <= 1: at most
  // A (k + alpha) + 2 A2 (k + alpha).
  return (std::fabs(amplitude_m) + 2.0 * std::fabs(amplitude2_m)) * (k + decay_per_m);
}

waves::Kinematics WaveField::kinematics(double x, double z, double t) const {
  return kinematics(x, z, instant(t));
}

waves::Kinematics WaveField::kinematics(double x, double z, const WaveInstant& now) const {
  return finish(wave_.at(x, z, now.t_s), x, z, now);
}

waves::Kinematics WaveField::kinematics_near(const LocalSurface& surface, double x, double z,
                                             const WaveInstant& now) const {
  const double u = surface.k_rad_per_m * (x - surface.x_ref_m);
  double c, s;
  if (std::fabs(u) <= kKinematicsSeriesLimit) {
    double cu, su;
    small_angle_cos_sin(u, cu, su);
    c = surface.cos_ref * cu - surface.sin_ref * su;
    s = surface.sin_ref * cu + surface.cos_ref * su;
  } else {  // LinearWave's phase
    const auto& p = wave_.parameters();
    const double theta =
        p.direction * p.wave_number_rad_per_m * x - p.omega_rad_per_s * now.t_s + p.phase_rad;
    c = std::cos(theta);
    s = std::sin(theta);
  }
  return finish(linear_at(c, s, z, true), x, z, now);
}

waves::Kinematics WaveField::linear_at(double c, double s, double z, bool series_exp) const {
  // LinearWave::at, operation for operation, from the phase's cos and sin (the profiles
  // cosh k(z+h) / sinh kh and sinh k(z+h) / sinh kh in their overflow-safe form).
  const auto& p = wave_.parameters();
  const double k = p.wave_number_rad_per_m, w = p.omega_rad_per_s;
  const double zc = std::fmin(z, 0.0);
  const double h = p.depth_m;
  const double zb = std::isinf(h) ? zc : std::fmax(zc, -h);
  const double kz = k * zb;
  const double decay = series_exp && kz >= -kKinematicsSeriesLimit ? small_exp(kz) : std::exp(kz);
  double horizontal = decay, vertical = decay;
  if (!std::isinf(h)) {
    const double bed = std::exp(-2.0 * k * (zb + h));
    horizontal = decay * (1.0 + bed) / bed_denominator_;
    vertical = decay * (-std::expm1(-2.0 * k * (zb + h))) / bed_denominator_;
  }
  const double a = p.amplitude_m;
  waves::Kinematics out;
  out.eta_m = a * c;
  out.u_m_per_s = p.direction * a * w * horizontal * c;
  out.w_m_per_s = a * w * vertical * s;
  out.ax_m_per_s2 = p.direction * a * w * w * horizontal * s;
  out.az_m_per_s2 = -a * w * w * vertical * c;
  return out;
}

waves::Kinematics WaveField::finish(waves::Kinematics k, double x, double z,
                                    const WaveInstant& now) const {
  if (z > 0.0) {
    // Above calm water: first-order Taylor extrapolation of the profiles (d/dz ln u = k tanh kh,
    // d/dz ln w = k coth kh). LinearWave's constant extrapolation would lose a quarter of the
    // Stokes drift of a surface-following floe in deep water (docs/twin.md).
    const double fu = 1.0 + rise_u_per_m_ * z, fw = 1.0 + rise_w_per_m_ * z;
    k.u_m_per_s *= fu;
    k.ax_m_per_s2 *= fu;
    k.w_m_per_s *= fw;
    k.az_m_per_s2 *= fw;
  }
  if (second_order_ || attenuated_) {
    const double f = attenuation_factor(x);
    k.eta_m *= f;
    k.u_m_per_s *= f;
    k.w_m_per_s *= f;
    k.ax_m_per_s2 *= f;
    k.az_m_per_s2 *= f;
    if (second_order_) {
      const waves::Kinematics k2 = second_order(x, z, now.t_s);
      const double f2 = f * f;
      k.eta_m += f2 * k2.eta_m;
      k.u_m_per_s += f2 * k2.u_m_per_s;
      k.w_m_per_s += f2 * k2.w_m_per_s;
      k.ax_m_per_s2 += f2 * k2.ax_m_per_s2;
      k.az_m_per_s2 += f2 * k2.az_m_per_s2;
    }
  }
  const double r = now.ramp, rate = now.ramp_rate_per_s;
  k.ax_m_per_s2 = r * k.ax_m_per_s2 + rate * k.u_m_per_s;
  k.az_m_per_s2 = r * k.az_m_per_s2 + rate * k.w_m_per_s;
  k.eta_m *= r;
  k.u_m_per_s *= r;
  k.w_m_per_s *= r;
  if (add_stokes_) {
    const double f = attenuated_ ? attenuation_factor(x) : 1.0;
    k.u_m_per_s += r * r * f * f * stokes_;
  }
  return k;
}

waves::Kinematics WaveField::second_order(double x, double z, double t) const {
  const auto& p = wave_.parameters();
  const double kk = p.wave_number_rad_per_m, omega = p.omega_rad_per_s;
  const double two_theta = 2.0 * (p.direction * kk * x - omega * t + p.phase_rad);
  const double c2 = std::cos(two_theta), s2 = std::sin(two_theta);
  waves::Kinematics k;
  k.eta_m = amplitude2_ * c2;
  if (velocity2_ == 0.0) return k;
  // Profiles e^{2k(z-h)} +- e^{-2k(z+3h)} at z clamped to [-h, 0] (no overflow: both
  // exponents are <= 0), Taylor-extrapolated above calm water as the linear part is.
  const double h = depth_m_;
  const double zc = std::clamp(z, -h, 0.0);
  const double upper = std::exp(2.0 * kk * (zc - h)), lower = std::exp(-2.0 * kk * (zc + 3.0 * h));
  double horizontal = upper + lower, vertical = upper - lower;
  if (z > 0.0) {
    const double th = std::tanh(2.0 * kk * h);
    horizontal *= 1.0 + 2.0 * kk * th * z;
    vertical *= 1.0 + 2.0 * kk / th * z;
  }
  k.u_m_per_s = p.direction * velocity2_ * horizontal * c2;
  k.w_m_per_s = velocity2_ * vertical * s2;
  k.ax_m_per_s2 = p.direction * velocity2_ * horizontal * 2.0 * omega * s2;
  k.az_m_per_s2 = -velocity2_ * vertical * 2.0 * omega * c2;
  return k;
}

double WaveField::surface_displacement_x_m(double x, double t) const {
  const auto& p = wave_.parameters();
  const double theta = p.wave_number_rad_per_m * x - p.omega_rad_per_s * t + p.phase_rad;
  // xi = -A cosh(kh)/sinh(kh) sin(theta) at the surface (coth -> 1 in deep water).
  const double kh = p.wave_number_rad_per_m * depth_m_;
  const double coth = std::isinf(depth_m_) || kh > 20.0 ? 1.0 : 1.0 / std::tanh(kh);
  return -ramp(t) * attenuation_factor(x) * p.amplitude_m * coth * std::sin(theta);
}

}  // namespace wavetank::twin
