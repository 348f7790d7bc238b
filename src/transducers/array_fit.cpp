#include "transducers/array_fit.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::transducers {
namespace {

using cplx = std::complex<double>;
using waves::kPi;

// Grid points per array resolution 2 pi / span in the coarse scan: 16 resolve the single
// chi2 basin (width about one resolution) so Brent starts inside it.
constexpr double kScanPointsPerResolution = 16.0;
// Grid step never coarser than 0.5 % of k (short arrays have wide basins).
constexpr double kMaxScanStepRelative = 0.005;
// Finite-difference step for the curvature of chi2, relative to k.
constexpr double kCurvatureStep = 1e-4;
// A variance floor, relative to the largest |amplitude|^2: noise-free synthetic data would
// otherwise give infinite weights.
constexpr double kVarianceFloor = 1e-20;

double x_ref(const ArraySetup& s) {
  double sum = 0.0;
  for (const auto& c : s.channels) sum += c.x_m;
  return sum / double(s.channels.size());
}

std::vector<double> weights(const ArraySetup& s) {
  double top = 0.0;
  for (const auto& c : s.channels) top = std::max(top, std::norm(c.amplitude));
  std::vector<double> w;
  for (const auto& c : s.channels)
    w.push_back(1.0 / std::max(c.variance, kVarianceFloor * top + 1e-300));
  return w;
}

}  // namespace

double channel_response(const ArraySetup& setup, std::size_t channel, double k) {
  if (!setup.pressure) return 1.0;
  return waves::pressure_response(k, setup.water_depth_m, setup.channels[channel].depth_m);
}

SeparationFit separate(const ArraySetup& setup, double k) {
  const std::size_t n = setup.channels.size();
  if (n < 2) throw NumericalError("reflection separation needs at least 2 channels", "");
  SeparationFit out;
  out.k_rad_per_m = k;
  out.x_ref_m = x_ref(setup);
  const auto w = weights(setup);
  Eigen::Matrix2cd normal = Eigen::Matrix2cd::Zero();
  Eigen::Vector2cd rhs = Eigen::Vector2cd::Zero();
  std::vector<Eigen::Vector2cd> rows(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double r = channel_response(setup, j, k);
    const double phase = k * (setup.channels[j].x_m - out.x_ref_m);
    rows[j] << r * std::polar(1.0, phase), r * std::polar(1.0, -phase);
    normal += w[j] * rows[j].conjugate() * rows[j].transpose();
    rhs += w[j] * rows[j].conjugate() * setup.channels[j].amplitude;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2cd> eig(normal);
  const double lo = eig.eigenvalues()[0], hi = eig.eigenvalues()[1];
  out.condition = lo > 0.0 ? hi / lo : INFINITY;
  if (!(lo > 0.0) || out.condition > 1e14) {
    out.incident = out.reflected = cplx(NAN, NAN);
    out.chi2 = INFINITY;
    return out;
  }
  Eigen::Matrix2cd inv = normal.inverse();
  Eigen::Vector2cd theta = inv * rhs;
  out.incident = theta[0];
  out.reflected = theta[1];
  for (std::size_t j = 0; j < n; ++j) {
    // Each real and imaginary part carries half of the complex variance: chi2 counts both.
    out.chi2 +=
        2.0 * w[j] * std::norm(setup.channels[j].amplitude - (rows[j].transpose() * theta)(0));
  }
  // inv(i,i) is the total complex variance of theta_i; the modulus carries half of it.
  out.incident_sd_m = std::sqrt(0.5 * std::abs(inv(0, 0).real()));
  out.reflected_sd_m = std::sqrt(0.5 * std::abs(inv(1, 1).real()));
  return out;
}

ArrayFit fit_wave_number(const ArraySetup& setup, double k0, double search) {
  const std::size_t n = setup.channels.size();
  if (n < 3)
    throw NumericalError("fitting k needs at least 3 channels", "channels " + std::to_string(n));
  double x_min = INFINITY, x_max = -INFINITY;
  for (const auto& c : setup.channels)
    x_min = std::min(x_min, c.x_m), x_max = std::max(x_max, c.x_m);
  const double span = x_max - x_min;
  if (!(span > 0.0))
    throw NumericalError("fitting k needs channels at different positions", "span 0 m");
  ArrayFit out;
  const double step =
      std::min(kMaxScanStepRelative * k0, 2.0 * kPi / span / kScanPointsPerResolution);
  const double lo = k0 * (1.0 - search), hi = k0 * (1.0 + search);
  const int points = int(std::ceil((hi - lo) / step));
  double best_k = k0, best = INFINITY;
  for (int i = 0; i <= points; ++i) {
    const double k = lo + (hi - lo) * i / points;
    const double c2 = separate(setup, k).chi2;
    out.scan_k.push_back(k);
    out.scan_chi2.push_back(c2);
    if (c2 < best) best = c2, best_k = k;
  }
  if (!std::isfinite(best))
    throw NumericalError("array fit failed at every trial k", "k0 = " + std::to_string(k0));
  const double grid = (hi - lo) / points;
  auto chi2 = [&](double k) { return separate(setup, k).chi2; };
  double a = std::max(lo, best_k - grid), b = std::min(hi, best_k + grid);
  double k_best = best_k;
  const double fa = chi2(a), fb = chi2(b);
  if (best_k > a && best_k < b && best < fa && best < fb) {
    struct Ctx {
      decltype(chi2)* f;
    } ctx{&chi2};
    gsl_function g;
    g.function = [](double k, void* p) { return (*static_cast<Ctx*>(p)->f)(k); };
    g.params = &ctx;
    gsl_error_handler_t* old = gsl_set_error_handler_off();
    gsl_min_fminimizer* s = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
    gsl_min_fminimizer_set_with_values(s, &g, best_k, best, a, fa, b, fb);
    for (int it = 0; it < 100; ++it) {
      if (gsl_min_fminimizer_iterate(s) != GSL_SUCCESS) break;
      k_best = gsl_min_fminimizer_x_minimum(s);
      if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(s), gsl_min_fminimizer_x_upper(s), 0.0,
                                1e-13) == GSL_SUCCESS) {
        break;
      }
    }
    gsl_min_fminimizer_free(s);
    gsl_set_error_handler(old);
  }
  out.best = separate(setup, k_best);
  out.dof = int(2 * n) - 5;
  out.reduced_chi2 = out.dof > 0 ? out.best.chi2 / out.dof : 0.0;
  const double h = kCurvatureStep * k_best;
  const double curvature = (chi2(k_best + h) - 2.0 * out.best.chi2 + chi2(k_best - h)) / (h * h);
  const double scale = std::max(1.0, out.reduced_chi2);
  out.k_sd_rad_per_m = curvature > 0.0 ? std::sqrt(2.0 * scale / curvature) : INFINITY;
  const double da_dk = (std::abs(separate(setup, k_best + h).incident) -
                        std::abs(separate(setup, k_best - h).incident)) /
                       (2 * h);
  out.amplitude_sd_m =
      std::hypot(out.best.incident_sd_m * std::sqrt(scale), da_dk * out.k_sd_rad_per_m);
  return out;
}

}  // namespace wavetank::transducers
