#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "theory/equilibrium.hpp"

namespace t = wavetank::theory;

namespace {

// Independent reference: bisection in long double on u^2 - (beta/2)(1 - e^{-2u}) divided by u,
// i.e. u - beta (1 - e^{-2u})/(2u), with expm1l; 400 halvings of [0, max(beta, 1)].
long double reference_root(long double b) {
  long double lo = 0.0L, hi = std::max(b, 1.0L);
  for (int i = 0; i < 400; ++i) {
    long double u = 0.5L * (lo + hi);
    long double g = u - b * (-std::expm1(-2.0L * u)) / (2.0L * u);
    (g < 0 ? lo : hi) = u;
  }
  return 0.5L * (lo + hi);
}

}  // namespace

TEST(Equilibrium, ExactRootMatchesLongDoubleBisection) {
  for (double log_b = -12.0; log_b <= 6.0; log_b += 0.125) {
    const double b = std::pow(10.0, log_b);
    const double u = t::exact_thickness(b);
    const double ref = static_cast<double>(reference_root(b));
    EXPECT_NEAR(u, ref, 8 * std::numeric_limits<double>::epsilon() * ref) << "beta=" << b;
    // And it satisfies the balance itself to round-off.
    EXPECT_NEAR(u * u, 0.5 * b * (-std::expm1(-2.0 * u)), 1e-14 * u * u) << "beta=" << b;
  }
}

TEST(Equilibrium, ExtremeBetaWithoutOverflowOrCancellation) {
  EXPECT_NEAR(t::exact_thickness(1e-300), 1e-300, 1e-315);
  EXPECT_NEAR(t::exact_thickness(1e300), std::sqrt(0.5e300), 1e-12 * std::sqrt(0.5e300));
  EXPECT_THROW(t::exact_thickness(0.0), wavetank::InputError);
  EXPECT_THROW(t::exact_thickness(-1.0), wavetank::InputError);
  EXPECT_THROW(t::exact_thickness(std::nan("")), wavetank::InputError);
}

TEST(Equilibrium, TruncationAndSmallAmplitudeAgreeForSmallBeta) {
  // Expansion of the exact root: u = beta - beta^2 + (5/3) beta^3 + O(beta^4)
  // (from u = beta q(u), q = 1 - u + 2u^2/3). The truncation beta/(1+beta) = beta - beta^2 +
  // beta^3 agrees to second order, the small-amplitude law to first.
  const double b = 1e-3;
  const double exact = t::exact_thickness(b);
  EXPECT_NEAR(exact, b - b * b + 5.0 / 3.0 * b * b * b, 1e-11);
  EXPECT_NEAR(t::truncated_thickness(b), exact, 1e-9);
  EXPECT_NEAR(t::small_amplitude_thickness(b), exact, 1.1e-6);
}

TEST(Equilibrium, AsPublishedFormHasAPoleAtBetaOne) {
  double previous = 0.0;
  for (double b : {0.5, 0.9, 0.99, 0.999, 0.999999}) {
    auto u = t::as_published_thickness(b);
    ASSERT_TRUE(u);
    EXPECT_GT(*u, previous);
    previous = *u;
  }
  EXPECT_GT(previous, 1e5);                      // diverges as beta -> 1
  EXPECT_LT(t::exact_thickness(0.999999), 1.0);  // while the exact root stays finite
  EXPECT_FALSE(t::as_published_thickness(1.0));
  EXPECT_FALSE(t::as_published_thickness(2.0));
}

TEST(Equilibrium, ForceBalanceHoldsAtTheExactRoot) {
  // Dimensional check of eq (9)-(11): F(h) = F_r(h) at h = u / k.
  t::PileProperties pile;
  const double g = 9.81, kc = 0.02, c = 1.0, a = 0.02, k = 3.2, d = 0.05;
  const double kr_prime = t::resistance_coefficient_dimensionless(pile);
  const double kr = t::resistance_coefficient(pile, g);
  EXPECT_NEAR(kr, kr_prime * pile.ice_density_kg_m3 * g, 1e-12 * kr);
  const double b = t::beta(kc / kr_prime, c, a * k, k * d);
  const double h = t::exact_thickness(b) / k;
  const double f = t::driving_force_n_per_m(kc, c, a, k, d, h, pile.ice_density_kg_m3, g);
  EXPECT_NEAR(f, t::resisting_force_n_per_m(kr, h), 1e-12 * f);
}

TEST(Equilibrium, PassiveCoefficientAndBoundarySpeed) {
  EXPECT_NEAR(t::passive_coefficient(0.0), 1.0, 1e-15);
  EXPECT_NEAR(t::passive_coefficient(M_PI / 6), 3.0, 1e-14);  // sin 30 = 1/2: 1.5/0.5
  // eq 19 with V = 0.01 m/s, d = 6 mm, C0 = 0.8, h = 30 mm: 0.01*0.006*0.8/(0.03-0.0048)
  auto v = t::boundary_speed_m_per_s(0.01, 0.006, 0.8, 0.03);
  ASSERT_TRUE(v);
  EXPECT_NEAR(*v, 0.01 * 0.006 * 0.8 / 0.0252, 1e-16);
  EXPECT_NEAR(*t::boundary_position_m(0.01, 0.006, 0.8, 0.03, 100.0), 100.0 * *v, 1e-14);
  EXPECT_FALSE(t::boundary_speed_m_per_s(0.01, 0.006, 1.0, 0.006));
}
