#include "theory/equilibrium.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace wavetank::theory {
namespace {

constexpr int kMaxIterations = 200;
// Below this u, q(u) and q'(u) come from their Taylor series (error < u^5 ~ 1e-20).
constexpr double kSeriesLimit = 1e-4;

// q(u) = (1 - e^{-2u}) / (2u), decreasing from 1 at u = 0 to 0.
double q(double u) {
  if (u < kSeriesLimit) return 1.0 - u + (2.0 / 3.0) * u * u - (1.0 / 3.0) * u * u * u;
  return -std::expm1(-2.0 * u) / (2.0 * u);
}

// q'(u) = ((1 + 2u) e^{-2u} - 1) / (2 u^2).
double dq(double u) {
  if (u < kSeriesLimit) return -1.0 + (4.0 / 3.0) * u - u * u;
  const double e = std::exp(-2.0 * u);
  return (e * (1.0 + 2.0 * u) - 1.0) / (2.0 * u * u);
}

}  // namespace

double passive_coefficient(double phi) {
  const double s = std::sin(phi);
  return (1.0 + s) / (1.0 - s);
}

double vertical_stress_coefficient(const PileProperties& p, double g) {
  return 0.5 * (1.0 - p.porosity) * p.ice_density_kg_m3 * g *
         (1.0 - p.ice_density_kg_m3 / p.water_density_kg_m3);
}

double resistance_coefficient(const PileProperties& p, double g) {
  return passive_coefficient(p.friction_angle_rad) * vertical_stress_coefficient(p, g);
}

double resistance_coefficient_dimensionless(const PileProperties& p) {
  return 0.5 * passive_coefficient(p.friction_angle_rad) * (1.0 - p.porosity) *
         (1.0 - p.ice_density_kg_m3 / p.water_density_kg_m3);
}

double beta(double kc_over_kr, double concentration, double steepness, double kd) {
  const double sd = steepness * kd;
  return kc_over_kr * concentration * sd * sd;
}

double exact_thickness(double b) {
  if (!(b > 0.0) || !std::isfinite(b)) {
    throw InputError("", "beta", "expected a positive finite value, got " + std::to_string(b));
  }
  // g(u) = u - b q(u) is strictly increasing; g(0) = -b < 0. Since q <= 1 and
  // u^2 <= b/2, the root lies in (0, min(b, sqrt(b/2))].
  double lo = 0.0;
  double hi = std::min(b, std::sqrt(0.5 * b));
  double u = std::clamp(b / (1.0 + b), lo, hi);  // the truncation is a close start
  if (b > 4.0) u = std::sqrt(0.5 * b);           // large beta: e^{-2u} negligible
  for (int i = 0; i < kMaxIterations; ++i) {
    const double gu = u - b * q(u);
    if (gu == 0.0) return u;
    if (gu > 0.0)
      hi = u;
    else
      lo = u;
    const double dg = 1.0 - b * dq(u);
    double next = u - gu / dg;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::fabs(next - u) <= 4.0 * std::numeric_limits<double>::epsilon() * next) return next;
    if (hi - lo <= 4.0 * std::numeric_limits<double>::epsilon() * hi) return 0.5 * (lo + hi);
    u = next;
  }
  throw NumericalError("exact equilibrium root did not converge", "beta=" + std::to_string(b));
}

double truncated_thickness(double b) { return b / (1.0 + b); }

double small_amplitude_thickness(double b) { return b; }

std::optional<double> as_published_thickness(double b) {
  if (!(b < 1.0)) return std::nullopt;
  return b / (1.0 - b);
}

double driving_force_n_per_m(double kc, double c, double a, double k, double d_floe, double h,
                             double rho_i, double g) {
  const double x = kc * c * g * a * a * k * k * k * rho_i * d_floe * d_floe;
  return x * (-std::expm1(-2.0 * k * h)) / (2.0 * k);
}

double resisting_force_n_per_m(double kr, double h) { return kr * h * h; }

std::optional<double> boundary_speed_m_per_s(double v, double d, double c0, double h) {
  const double denom = h - c0 * d;
  if (!(denom > 0.0)) return std::nullopt;
  return v * d * c0 / denom;
}

std::optional<double> boundary_position_m(double v, double d, double c0, double h, double t) {
  auto speed = boundary_speed_m_per_s(v, d, c0, h);
  if (!speed) return std::nullopt;
  return *speed * t;
}

}  // namespace wavetank::theory
