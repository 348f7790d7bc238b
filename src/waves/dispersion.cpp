#include "waves/dispersion.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace wavetank::waves {
namespace {

// Beyond kh = 20, tanh(kh) = 1 - 2e^{-40} is 1 in double: deep water to machine precision.
constexpr double kDeepLimitKh = 20.0;
constexpr int kMaxNewtonIterations = 60;

void require_positive(double value, const char* name) {
  if (!(value > 0.0) || std::isnan(value)) {
    throw InputError("", name, "expected a positive value, got " + std::to_string(value));
  }
}

}  // namespace

double solve_x_tanh_x(double y) {
  if (!(y >= 0.0)) throw InputError("", "omega^2 h / g", "expected a non-negative value");
  if (y == 0.0) return 0.0;
  if (y > kDeepLimitKh) return y;  // tanh(y) == 1 in double (covers +inf too)
  // Bracket: x tanh x < min(x, x^2) gives x > max(y, sqrt y); tanh x >= x / (1 + x) gives
  // x <= (y + sqrt(y^2 + 4y)) / 2. Newton from Eckart's guess, bisecting whenever a step would
  // leave the bracket, so convergence is guaranteed for every y.
  double lo = std::max(y, std::sqrt(y));
  double hi = 0.5 * (y + std::sqrt(y * y + 4.0 * y));
  double x = std::clamp(y / std::sqrt(std::tanh(y)), lo, hi);
  for (int i = 0; i < kMaxNewtonIterations; ++i) {
    const double t = std::tanh(x);
    const double c = std::cosh(x);
    const double f = x * t - y;
    if (f == 0.0) return x;
    if (f > 0.0)
      hi = x;
    else
      lo = x;
    const double df = t + x / (c * c);
    double next = x - f / df;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::fabs(next - x) <= 2.0 * std::numeric_limits<double>::epsilon() * x) return next;
    x = next;
  }
  return x;
}

double wave_number(double omega, double depth_m, double g) {
  require_positive(omega, "angular frequency");
  require_positive(depth_m, "water depth");
  require_positive(g, "gravity");
  if (std::isinf(depth_m)) return wave_number_deep(omega, g);
  const double y = omega * omega * depth_m / g;
  return solve_x_tanh_x(y) / depth_m;
}

double wave_number_deep(double omega, double g) { return omega * omega / g; }

double wave_number_shallow(double omega, double depth_m, double g) {
  return omega / std::sqrt(g * depth_m);
}

double angular_frequency(double k, double depth_m, double g) {
  require_positive(k, "wave number");
  if (std::isinf(depth_m)) return std::sqrt(g * k);
  return std::sqrt(g * k * std::tanh(k * depth_m));
}

double phase_speed(double k, double depth_m, double g) {
  return angular_frequency(k, depth_m, g) / k;
}

double group_speed(double k, double depth_m, double g) {
  const double c = phase_speed(k, depth_m, g);
  if (std::isinf(depth_m)) return 0.5 * c;
  const double kh = k * depth_m;
  // n = 1/2 (1 + 2kh / sinh 2kh); 2kh/sinh(2kh) underflows harmlessly for large kh.
  const double ratio = kh < 1e-8 ? 1.0 : (kh > 350.0 ? 0.0 : 2.0 * kh / std::sinh(2.0 * kh));
  return 0.5 * c * (1.0 + ratio);
}

double cosh_ratio(double a, double b) {
  // cosh a / cosh b = e^{a-b} (1 + e^{-2a}) / (1 + e^{-2b})
  if (std::isinf(b)) return 0.0;
  return std::exp(a - b) * (1.0 + std::exp(-2.0 * a)) / (1.0 + std::exp(-2.0 * b));
}

double sinh_ratio(double a, double b) {
  // sinh a / sinh b = e^{a-b} (1 - e^{-2a}) / (1 - e^{-2b}), expm1 avoids cancellation
  if (a == 0.0) return 0.0;
  return std::exp(a - b) * (-std::expm1(-2.0 * a)) / (-std::expm1(-2.0 * b));
}

double cosh_over_sinh(double a, double b) {
  return std::exp(a - b) * (1.0 + std::exp(-2.0 * a)) / (-std::expm1(-2.0 * b));
}

double pressure_response(double k, double depth_m, double sensor_depth_m) {
  // e^{-kz} (1 + e^{-2k(h-z)}) / (1 + e^{-2kh}): no difference of large numbers for big kh.
  const double decay = std::exp(-k * sensor_depth_m);
  if (std::isinf(depth_m)) return decay;
  return decay * (1.0 + std::exp(-2.0 * k * (depth_m - sensor_depth_m))) /
         (1.0 + std::exp(-2.0 * k * depth_m));
}

}  // namespace wavetank::waves
