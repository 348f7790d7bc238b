#include "theory/regression.hpp"

#include <gsl/gsl_cdf.h>

#include <cmath>
#include <string>

#include "core/error.hpp"

namespace wavetank::theory {

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, double fixed_slope) {
  if (x.size() != y.size()) throw InputError("", "regression", "x and y differ in length");
  const std::size_t n = x.size();
  if (n < 3) {
    throw InputError("", "regression", "needs at least 3 rows, got " + std::to_string(n));
  }
  // Two-pass sums about the means for accuracy.
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (!(sxx > 0.0)) {
    throw InputError("", "regression", "all x = log10(S D') values are equal: slope undefined");
  }
  LineFit fit;
  fit.n = n;
  fit.slope = sxy / sxx;
  fit.intercept = my - fit.slope * mx;
  double sse = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = y[i] - (fit.intercept + fit.slope * x[i]);
    sse += r * r;
  }
  const double dof = static_cast<double>(n - 2);
  const double s2 = sse / dof;
  fit.residual_sd = std::sqrt(s2);
  fit.slope_se = std::sqrt(s2 / sxx);
  fit.intercept_se = std::sqrt(s2 * (1.0 / n + mx * mx / sxx));
  const double t = gsl_cdf_tdist_Pinv(0.975, dof);
  fit.slope_ci95 = {fit.slope - t * fit.slope_se, fit.slope + t * fit.slope_se};
  fit.intercept_ci95 = {fit.intercept - t * fit.intercept_se, fit.intercept + t * fit.intercept_se};
  const double ssr = syy - sse;
  fit.r2 = syy > 0.0 ? ssr / syy : 1.0;
  fit.f_statistic = sse > 0.0 ? ssr / s2 : INFINITY;
  // F(0.99; 1, v) = t(0.995; v)^2 exactly. gsl_cdf_fdist_Pinv itself fails to converge for
  // many v >= 597 (and GSL's default handler aborts); the t quantile converges for every v.
  const double t995 = gsl_cdf_tdist_Pinv(0.995, dof);
  fit.f_critical_99 = t995 * t995;

  fit.fixed_slope = fixed_slope;
  double mc = 0.0;
  for (std::size_t i = 0; i < n; ++i) mc += y[i] - fixed_slope * x[i];
  mc /= n;
  double sc = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = y[i] - fixed_slope * x[i] - mc;
    sc += r * r;
  }
  const double sd = std::sqrt(sc / (n - 1));
  const double half = gsl_cdf_tdist_Pinv(0.975, n - 1.0) * sd / std::sqrt(static_cast<double>(n));
  fit.fixed_intercept = mc;
  fit.fixed_intercept_ci95 = {mc - half, mc + half};
  fit.kc_over_kr = std::pow(10.0, mc);
  fit.kc_over_kr_ci95 = {std::pow(10.0, mc - half), std::pow(10.0, mc + half)};
  return fit;
}

void regression_variables(const std::vector<RaftingObservation>& rows, std::vector<double>& x,
                          std::vector<double>& y) {
  x.clear();
  y.clear();
  for (const auto& r : rows) {
    const double k = r.wave_number_rad_per_m;
    x.push_back(std::log10(r.amplitude_m * k * k * r.floe_diameter_m));
    y.push_back(std::log10(k * r.thickness_m));
  }
}

}  // namespace wavetank::theory
