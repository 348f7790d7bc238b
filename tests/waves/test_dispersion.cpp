#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "waves/dispersion.hpp"

namespace w = wavetank::waves;

namespace {

// Independent reference: bisection of x tanh x = y in long double (64-bit mantissa), 200 halvings.
long double reference_x(long double y) {
  long double lo = 0.0L, hi = std::max(1.0L, y) + 1.0L;
  for (int i = 0; i < 200; ++i) {
    long double mid = 0.5L * (lo + hi);
    (mid * std::tanh(mid) < y ? lo : hi) = mid;
  }
  return 0.5L * (lo + hi);
}

}  // namespace

TEST(Dispersion, MatchesLongDoubleBisectionAcrossKh) {
  // kh from 1e-4 to 1e3: y = x tanh x spans 1e-8 .. 1e3.
  for (double log_x = -4.0; log_x <= 3.0; log_x += 0.05) {
    const double x_true = std::pow(10.0, log_x);
    const long double y = x_true * std::tanh(static_cast<long double>(x_true));
    const double x = w::solve_x_tanh_x(static_cast<double>(y));
    const long double ref = reference_x(static_cast<double>(y));
    // Tolerance: 4 ulp of the result; Newton with the bracket converges to the rounded root.
    EXPECT_NEAR(x, static_cast<double>(ref), 4 * std::numeric_limits<double>::epsilon() * x)
        << "kh=" << x_true;
  }
}

TEST(Dispersion, ShallowSeriesAndDeepLimit) {
  // Shallow: x tanh x = x^2 - x^4/3 + 2x^6/15, so x = sqrt(y) (1 + y/6 + ...) for tiny y.
  const double y = 1e-10;
  const double x_series = std::sqrt(y) * (1.0 + y / 6.0 - 11.0 * y * y / 360.0);
  EXPECT_NEAR(w::solve_x_tanh_x(y), x_series, 1e-15 * x_series);
  const double omega = 0.05;
  const double h = 1.0;
  const double k = w::wave_number(omega, h);
  EXPECT_NEAR(k, w::wave_number_shallow(omega, h), 1e-3 * k);  // kh ~ 0.016: 0.0045 % apart
  // Deep: kh = 1e3, the finite-depth k equals omega^2/g to the last bit.
  const double omega_deep = std::sqrt(w::kGravity_m_per_s2 * 1000.0);
  EXPECT_DOUBLE_EQ(w::wave_number(omega_deep, 1.0), w::wave_number_deep(omega_deep));
  EXPECT_DOUBLE_EQ(w::wave_number(omega_deep, w::kDeepWater), 1000.0);
}

TEST(Dispersion, TankTableValuesFromPhysicsDoc) {
  // PHYSICS.md section 4: finite-depth k for the Table-1 runs (quoted to 4 figures).
  struct Case {
    double f_hz, depth_m, k;
  };
  const Case cases[] = {{0.78, 0.515, 2.753}, {0.82, 0.515, 2.972}, {0.86, 0.560, 3.155},
                        {0.86, 0.515, 3.204}, {0.90, 0.515, 3.451}, {1.02, 0.515, 4.289},
                        {1.13, 0.515, 5.188}};
  for (const auto& c : cases) {
    EXPECT_NEAR(w::wave_number(2 * w::kPi * c.f_hz, c.depth_m), c.k, 6e-4) << c.f_hz;
  }
  EXPECT_NEAR(w::wave_number_deep(2 * w::kPi * 0.78), 2.448, 6e-4);
}

TEST(Dispersion, RoundTripWithAngularFrequency) {
  for (double kh : {1e-4, 0.1, 1.0, 2.7, 30.0, 1e3}) {
    const double h = 0.5, k = kh / h;
    const double omega = w::angular_frequency(k, h);
    EXPECT_NEAR(w::wave_number(omega, h), k, 4e-15 * k) << kh;
  }
}

TEST(Dispersion, RejectsNonPositiveInput) {
  EXPECT_THROW(w::wave_number(0.0, 1.0), wavetank::InputError);
  EXPECT_THROW(w::wave_number(1.0, -1.0), wavetank::InputError);
  EXPECT_THROW(w::wave_number(std::nan(""), 1.0), wavetank::InputError);
}

TEST(PressureResponse, LimitsAndNoOverflow) {
  EXPECT_DOUBLE_EQ(w::pressure_response(3.0, 0.5, 0.0), 1.0);  // sensor at the surface
  // Direct formula where it does not overflow.
  const double k = 3.2, h = 0.515, z = 0.175;
  EXPECT_NEAR(w::pressure_response(k, h, z), std::cosh(k * (h - z)) / std::cosh(k * h), 1e-15);
  // kh = 1e4: cosh overflows, the ratio is e^{-kz}.
  EXPECT_NEAR(w::pressure_response(1e4, 1.0, 1e-3), std::exp(-10.0), 1e-18);
  EXPECT_DOUBLE_EQ(w::pressure_response(1.0, w::kDeepWater, 0.5), std::exp(-0.5));
  // Shallow: response -> 1 at any depth.
  EXPECT_NEAR(w::pressure_response(1e-4, 1.0, 0.9), 1.0, 1e-8);
}

TEST(GroupSpeed, LimitsAreHalfAndFullPhaseSpeed) {
  EXPECT_NEAR(w::group_speed(1.0, 1e3) / w::phase_speed(1.0, 1e3), 0.5, 1e-12);
  EXPECT_NEAR(w::group_speed(1e-5, 1.0) / w::phase_speed(1e-5, 1.0), 1.0, 1e-9);
}
