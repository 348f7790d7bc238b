#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "theory/regression.hpp"

namespace t = wavetank::theory;

TEST(Regression, HandComputedSmallTable) {
  // x = 0..3, y = 1, 3, 4, 8. By hand: mean x 1.5, mean y 4, Sxx 5, Sxy 11, Syy 26;
  // slope 2.2, intercept 0.7, SSE 1.8, s^2 0.9, se(slope) sqrt(0.18), se(intercept) sqrt(0.63),
  // r2 = 24.2/26, F = 24.2/0.9. t(0.975, 2) = 4.302652729911275, F(0.99; 1, 2) = 98.50251256.
  // Slope fixed at 2: y - 2x = 1, 1, 0, 2: mean 1, sd sqrt(2/3), t(0.975, 3) = 3.182446305284263.
  auto fit = t::fit_line({0, 1, 2, 3}, {1, 3, 4, 8});
  EXPECT_EQ(fit.n, 4u);
  EXPECT_NEAR(fit.slope, 2.2, 1e-14);
  EXPECT_NEAR(fit.intercept, 0.7, 1e-14);
  const double t2 = 4.302652729911275;
  EXPECT_NEAR(fit.slope_ci95[0], 2.2 - t2 * std::sqrt(0.18), 1e-9);
  EXPECT_NEAR(fit.slope_ci95[1], 2.2 + t2 * std::sqrt(0.18), 1e-9);
  EXPECT_NEAR(fit.intercept_ci95[0], 0.7 - t2 * std::sqrt(0.63), 1e-9);
  EXPECT_NEAR(fit.r2, 24.2 / 26.0, 1e-14);
  EXPECT_NEAR(fit.f_statistic, 24.2 / 0.9, 1e-12);
  EXPECT_NEAR(fit.f_critical_99, 98.50251256, 1e-6);
  EXPECT_NEAR(fit.fixed_intercept, 1.0, 1e-15);
  const double half = 3.182446305284263 * std::sqrt(2.0 / 3.0) / 2.0;
  EXPECT_NEAR(fit.fixed_intercept_ci95[0], 1.0 - half, 1e-9);
  EXPECT_NEAR(fit.kc_over_kr, 10.0, 1e-13);
  EXPECT_NEAR(fit.kc_over_kr_ci95[1], std::pow(10.0, 1.0 + half), 1e-7);
}

TEST(Regression, PaperCriticalValueIsForFiveDegreesOfFreedom) {
  // PHYSICS.md quotes F(1, 6, 0.99) = 16.26 for the 8 tank runs; F(0.99; 1, 6) is 13.745 and
  // 16.26 is F(0.99; 1, 5). We use n - 2 = 6 dof: record the difference here.
  std::vector<double> x(8), y(8);
  for (int i = 0; i < 8; ++i) {
    x[i] = 0.1 * i;
    y[i] = 2.0 * x[i] + 0.01 * ((i * 7) % 3);
  }
  auto fit = t::fit_line(x, y);
  EXPECT_NEAR(fit.f_critical_99, 13.745, 1e-3);
}

TEST(Regression, RecoversExactPowerLaw) {
  // h' = 0.0076 (S D')^2 exactly: slope 2, intercept log10(0.0076), K_c/K_r' = 0.0076.
  std::vector<t::RaftingObservation> rows;
  for (double a : {0.01, 0.02, 0.03, 0.04}) {
    for (double k : {2.5, 3.5}) {
      const double d = 0.05, sd = a * k * k * d;
      rows.push_back({a, k, d, 0.0076 * sd * sd / k});
    }
  }
  std::vector<double> x, y;
  t::regression_variables(rows, x, y);
  auto fit = t::fit_line(x, y);
  EXPECT_NEAR(fit.slope, 2.0, 1e-12);
  EXPECT_NEAR(fit.intercept, std::log10(0.0076), 1e-12);
  EXPECT_NEAR(fit.kc_over_kr, 0.0076, 1e-14);
  EXPECT_NEAR(fit.r2, 1.0, 1e-12);
}

TEST(Regression, RejectsDegenerateInput) {
  EXPECT_THROW(t::fit_line({1, 2}, {1, 2}), wavetank::InputError);
  EXPECT_THROW(t::fit_line({1, 1, 1}, {1, 2, 3}), wavetank::InputError);
}
