// Step 7: incident/reflected separation and the wave number from the array.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "transducers/array_fit.hpp"
#include "waves/dispersion.hpp"

using namespace wavetank::transducers;
using wavetank::waves::kPi;
using cplx = std::complex<double>;

namespace {
// Measured amplitudes for incident aI and reflected aR (surface, at x = centre) and truth k.
ArraySetup make_setup(const std::vector<double>& x, const std::vector<double>& z, double h,
                      double k, cplx ai, cplx ar, double sigma, std::mt19937_64* rng) {
  ArraySetup s;
  s.water_depth_m = h;
  double centre = 0.0;
  for (double v : x) centre += v / double(x.size());
  std::normal_distribution<double> g(0.0, sigma / std::sqrt(2.0));
  for (std::size_t j = 0; j < x.size(); ++j) {
    const double r = wavetank::waves::pressure_response(k, h, z[j]);
    cplx a = r * (ai * std::polar(1.0, k * (x[j] - centre)) +
                  ar * std::polar(1.0, -k * (x[j] - centre)));
    if (rng) a += cplx(g(*rng), g(*rng));
    s.channels.push_back({x[j], z[j], a, sigma * sigma});
  }
  return s;
}
}  // namespace

TEST(ArrayFit, SeparationIsExactOnNoiseFreeData) {
  const double h = 0.515, k = 3.2;
  auto s = make_setup({12.0, 12.13, 12.41, 12.5}, {0.1, 0.175, 0.2, 0.3}, h, k,
                      std::polar(0.02, 0.3), std::polar(0.004, -1.2), 1e-6, nullptr);
  SeparationFit fit = separate(s, k);
  EXPECT_NEAR(std::abs(fit.incident), 0.02, 1e-12);  // exact data: rounding only
  EXPECT_NEAR(std::abs(fit.reflected), 0.004, 1e-12);
  EXPECT_NEAR(std::arg(fit.reflected), -1.2, 1e-9);
  EXPECT_NEAR(fit.chi2, 0.0, 1e-12);
}

TEST(ArrayFit, GodaSuzukiTwoSensors) {
  auto s = make_setup({12.0, 12.3}, {0.175, 0.175}, 0.515, 3.0, 0.03, std::polar(0.006, 2.0), 1e-6,
                      nullptr);
  SeparationFit fit = separate(s, 3.0);
  EXPECT_NEAR(std::abs(fit.reflected) / std::abs(fit.incident), 0.2, 1e-10);
}

TEST(ArrayFit, WaveNumberOffDispersionIsFound) {
  // Truth k 2 % above the start value; span ~3 wavelengths, uneven spacing and depths.
  const double h = 0.515, k0 = 4.0, k = 1.02 * k0;
  std::vector<double> x{12.0, 12.37, 12.61, 13.2, 13.55, 14.1, 14.3, 16.6};
  std::vector<double> z{0.05, 0.1, 0.15, 0.175, 0.2, 0.1, 0.25, 0.12};
  auto s = make_setup(x, z, h, k, std::polar(0.02, 0.1), std::polar(0.003, 0.5), 1e-7, nullptr);
  ArrayFit fit = fit_wave_number(s, k0, 0.3);
  EXPECT_NEAR(fit.best.k_rad_per_m, k, 1e-7 * k);  // noise 5e-6 of A: k to ~1e-8 relative
  EXPECT_NEAR(std::abs(fit.best.incident), 0.02, 1e-8);
}

TEST(ArrayFit, WaveNumberUncertaintyIsCalibrated) {
  // The stated 1-sigma of k and |incident| must match the scatter over noise realisations.
  const double h = 0.515, k = 3.2;
  std::vector<double> x{12.0, 12.2, 12.4, 12.6, 12.8, 13.0, 13.2, 13.4};
  std::vector<double> z(8, 0.175);
  std::mt19937_64 rng(42);
  const int trials = 300;
  double sum_k = 0, sum_k2 = 0, sum_sd = 0, sum_a = 0, sum_a2 = 0, sum_asd = 0;
  for (int i = 0; i < trials; ++i) {
    auto s = make_setup(x, z, h, k, 0.02, std::polar(0.002, 1.0), 2e-4, &rng);
    ArrayFit f = fit_wave_number(s, k, 0.3);
    sum_k += f.best.k_rad_per_m, sum_k2 += f.best.k_rad_per_m * f.best.k_rad_per_m;
    sum_sd += f.k_sd_rad_per_m;
    const double a = std::abs(f.best.incident);
    sum_a += a, sum_a2 += a * a, sum_asd += f.amplitude_sd_m;
  }
  const double mean_k = sum_k / trials, sd_k = std::sqrt(sum_k2 / trials - mean_k * mean_k);
  const double mean_a = sum_a / trials, sd_a = std::sqrt(sum_a2 / trials - mean_a * mean_a);
  EXPECT_NEAR(mean_k, k, 4 * sd_k / std::sqrt(trials));  // unbiased within 4 standard errors
  // The sample SD of 300 trials scatters by 1/sqrt(600) = 4 %; the stated sigma is also
  // inflated by max(1, reduced chi2), so allow 20 %.
  EXPECT_NEAR(sum_sd / trials / sd_k, 1.0, 0.2);
  EXPECT_NEAR(sum_asd / trials / sd_a, 1.0, 0.2);
}
