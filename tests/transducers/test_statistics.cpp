// Steps 6 and 8: pressure -> surface transfer and wave statistics.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "core/error.hpp"
#include "transducers/statistics.hpp"
#include "waves/dispersion.hpp"

using namespace wavetank::transducers;
using wavetank::waves::kPi;

TEST(Statistics, PressureToElevationMatchesAnalyticResponse) {
  // A periodic record of three components on exact FFT bins: pressure = R(k(f)) eta per component.
  const double dt = 0.02, h = 0.515, z = 0.175;
  const std::size_t n = 6000;              // 120 s
  const double f[3] = {0.85, 1.275, 1.7};  // 102, 153, 204 cycles in 120 s; R >= 0.13
  const double a[3] = {0.02, 0.003, 0.001};
  std::vector<double> eta(n, 0.0), p(n, 0.0);
  for (int c = 0; c < 3; ++c) {
    const double k = wavetank::waves::wave_number(2 * kPi * f[c], h);
    const double r = wavetank::waves::pressure_response(k, h, z);
    for (std::size_t i = 0; i < n; ++i) {
      const double ph = 2 * kPi * f[c] * double(i) * dt + c;
      eta[i] += a[c] * std::cos(ph);
      p[i] += r * a[c] * std::cos(ph);
    }
  }
  CutoffPolicy policy;
  policy.response_floor = 0.05;
  policy.max_frequency_hz = 3.0;
  Reconstruction rec = pressure_to_elevation(p, dt, h, z, policy);
  double err = 0.0, ref = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    err = std::max(err, std::abs(rec.elevation_m[i] - eta[i])),
    ref = std::max(ref, std::abs(eta[i]));
  EXPECT_LT(err / ref, 1e-10);  // on-bin components: exact to rounding
  // Forward then inverse round trip < 0.1 % (issue 3), here through both library directions.
  auto forward = elevation_to_pressure(eta, dt, h, z);
  for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(forward[i], p[i], 1e-3 * ref);
  auto back = pressure_to_elevation(forward, dt, h, z, policy).elevation_m;
  for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(back[i], eta[i], 1e-3 * ref);
}

TEST(Statistics, CutoffDropsBinsBelowTheResponseFloor) {
  const double dt = 0.02, h = 0.515, z = 0.3;
  const std::size_t n = 3000;
  std::vector<double> p(n);
  for (std::size_t i = 0; i < n; ++i)
    p[i] = std::cos(2 * kPi * 5.0 * double(i) * dt);  // R(5 Hz) ~ e^-30
  CutoffPolicy policy;
  Reconstruction rec = pressure_to_elevation(p, dt, h, z, policy);
  for (double v : rec.elevation_m) EXPECT_NEAR(v, 0.0, 1e-12);  // not amplified by 1e13
  // Cutoff reported: R(f) = 0.1 at z = 0.3 m is near f = 1.5 Hz (k = 7.7).
  EXPECT_GT(rec.cutoff_hz, 1.0);
  EXPECT_LT(rec.cutoff_hz, 2.0);
}

TEST(Statistics, SinusoidHasKnownHeightsAndPeriods) {
  const double dt = 0.01, f = 0.8, a = 0.025;
  const std::size_t n = 10000;  // 100 s = 80 periods
  std::vector<double> eta(n);
  for (std::size_t i = 0; i < n; ++i) eta[i] = a * std::sin(2 * kPi * f * double(i) * dt + 0.3);
  WaveStatistics s = wave_statistics(eta, dt, 0.0);
  EXPECT_EQ(s.waves, 79);  // 80 up-crossings -> 79 complete waves
  // Sampled crest and trough each miss the true ones by at most A (1 - cos(pi f dt)).
  const double miss = 2 * a * (1 - std::cos(kPi * f * dt));
  EXPECT_NEAR(s.h_mean_m, 2 * a, miss);
  EXPECT_NEAR(s.h_max_m, 2 * a, miss);
  EXPECT_NEAR(s.h_one_third_m, 2 * a, miss);
  EXPECT_NEAR(s.t_z_s, 1 / f, 1e-6);                   // interpolated crossings of a smooth sine
  EXPECT_NEAR(s.hm0_m, 4 * a / std::sqrt(2.0), 1e-9);  // m0 = A^2/2 exactly on-bin
  EXPECT_NEAR(s.tp_s, 1 / f, 1e-9);
  EXPECT_NEAR(s.tm01_s, 1 / f, 1e-9);
  EXPECT_NEAR(s.tm02_s, 1 / f, 1e-9);
}

// The reconstruction's spectrum stands for a transform of its elevation: the statistics from
// it are those of a fresh FFT of the elevation, to rounding (odd and even lengths, a cutoff
// inside the band); a spectrum of the wrong length is refused.
TEST(Statistics, FromTheReconstructionSpectrumEqualTheTransformedOnes) {
  const double dt = 0.02, h = 0.515, z = 0.175;
  for (const std::size_t n : {std::size_t(5999), std::size_t(6000)}) {
    std::vector<double> p(n);
    unsigned state = 7;
    for (std::size_t i = 0; i < n; ++i) {
      state = state * 1664525u + 1013904223u;
      const double t = double(i) * dt;
      p[i] = 0.01 * std::cos(2 * kPi * 0.86 * t) + 0.002 * std::cos(2 * kPi * 1.72 * t + 1) +
             1e-4 * (double(state) / 4294967296.0 - 0.5);
    }
    CutoffPolicy policy;
    policy.max_frequency_hz = 3.0;
    const Reconstruction rec = pressure_to_elevation(p, dt, h, z, policy);
    ASSERT_EQ(rec.spectrum.size(), n / 2 + 1);
    const WaveStatistics a = wave_statistics(rec.elevation_m, rec.spectrum, dt, rec.cutoff_hz);
    const WaveStatistics b = wave_statistics(rec.elevation_m, dt, rec.cutoff_hz);
    EXPECT_EQ(a.waves, b.waves);
    EXPECT_EQ(a.h_max_m, b.h_max_m);  // time-domain statistics: the same samples
    EXPECT_EQ(a.h_one_third_m, b.h_one_third_m);
    EXPECT_NEAR(a.hm0_m, b.hm0_m, 1e-12 * b.hm0_m);  // FFT rounding, relative ~1e-15
    EXPECT_NEAR(a.tp_s, b.tp_s, 1e-12 * b.tp_s);
    EXPECT_NEAR(a.tm01_s, b.tm01_s, 1e-12 * b.tm01_s);
    EXPECT_NEAR(a.tm02_s, b.tm02_s, 1e-12 * b.tm02_s);
    EXPECT_GT(a.hm0_m, 0.0);
  }
  std::vector<double> eta(100, 0.0);
  EXPECT_THROW(wave_statistics(eta, std::vector<std::complex<double>>(50), 0.01, 0.0),
               wavetank::NumericalError);
}
