#pragma once
// The paper's regression (PHYSICS.md section 3): log10(h') on log10(S D') by ordinary least
// squares, 95 % confidence intervals from Student's t with n - 2 degrees of freedom, the F
// statistic against F(1, n - 2) at 99 %, and the fit with the slope fixed at 2, whose intercept
// gives K_c / K_r' (10^intercept) with its 95 % CI (Student t, n - 1).

#include <array>
#include <cstddef>
#include <vector>

namespace wavetank::theory {

struct LineFit {
  std::size_t n = 0;
  double slope = 0.0;
  std::array<double, 2> slope_ci95{};
  double slope_se = 0.0;
  double intercept = 0.0;
  std::array<double, 2> intercept_ci95{};
  double intercept_se = 0.0;
  double r2 = 0.0;
  double f_statistic = 0.0;
  double f_critical_99 = 0.0;
  double residual_sd = 0.0;
  // Slope fixed at `fixed_slope`: intercept c = mean(y - 2x), K_c/K_r' = 10^c.
  double fixed_slope = 2.0;
  double fixed_intercept = 0.0;
  std::array<double, 2> fixed_intercept_ci95{};
  double kc_over_kr = 0.0;
  std::array<double, 2> kc_over_kr_ci95{};
};

/// Fits y = intercept + slope x. Needs n >= 3 and x not all equal (InputError otherwise).
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y,
                 double fixed_slope = 2.0);

/// One row of the paper's table in physical units.
struct RaftingObservation {
  double amplitude_m;
  double wave_number_rad_per_m;
  double floe_diameter_m;
  double thickness_m;
};

/// x = log10(S D') = log10(A k * k D), y = log10(h') = log10(k h) for each observation.
void regression_variables(const std::vector<RaftingObservation>& rows, std::vector<double>& x,
                          std::vector<double>& y);

}  // namespace wavetank::theory
