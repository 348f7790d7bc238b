// Steps 2-4: FFT grid, steady window, frequency refinement, harmonic fit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "transducers/spectral.hpp"
#include "waves/dispersion.hpp"

using namespace wavetank::transducers;
using wavetank::waves::kPi;

namespace {
std::vector<double> times(std::size_t n, double dt) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = double(i) * dt;
  return t;
}
}  // namespace

TEST(Spectral, FftGridAndRoundTrip) {
  const std::size_t n = 1000;
  const double dt = 0.02;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = std::cos(2 * kPi * 7.0 * double(i) / double(n)) + 0.25;
  RealFft fft(n);
  auto bins = fft.forward(x.data());
  EXPECT_NEAR(bins[7].real(), 0.5 * n, 1e-9 * n);  // a cosine on bin 7: n/2 there, nothing else
  EXPECT_NEAR(bins[0].real(), 0.25 * n, 1e-9 * n);
  EXPECT_NEAR(std::abs(bins[8]), 0.0, 1e-9 * n);
  EXPECT_DOUBLE_EQ(bin_frequency_hz(7, n, dt), 7.0 / (n * dt));
  auto back = fft.inverse(bins);
  for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(back[i], x[i], 1e-13);
}

// The view is forward's bins without the copy; a long record's transform (buffers in huge
// pages) round-trips as a short one does.
TEST(Spectral, ForwardViewIsForwardAndLongTransformsRoundTrip) {
  for (const std::size_t n : {std::size_t(1001), std::size_t(354375)}) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = std::sin(0.37 * double(i)) + 1e-3 * double(i % 13);
    RealFft fft(n);
    const auto bins = fft.forward(x.data());
    const auto view = fft.forward_view(x.data());
    ASSERT_EQ(view.size(), n / 2 + 1);
    for (std::size_t m = 0; m < view.size(); ++m) ASSERT_EQ(view[m], bins[m]) << m;
    const auto back = fft.inverse(bins);
    for (std::size_t i = 0; i < n; i += 97) ASSERT_NEAR(back[i], x[i], 1e-12) << i;
  }
}

TEST(Spectral, WelchPsdIntegratesToVariance) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 0.5);
  std::vector<double> x(1 << 16);
  for (double& v : x) v = g(rng);
  const double dt = 0.01;
  auto psd = welch_psd(x, dt, 1024);
  double var = 0.0;
  for (double p : psd) var += p / (1024 * dt);
  // Parseval for white noise: sum PSD df = sigma^2 = 0.25; 127 averaged segments -> ~1 % scatter.
  EXPECT_NEAR(var, 0.25, 0.01);
}

TEST(Spectral, FrequencyRefinedFarBelowOneBin) {
  const double dt = 0.02, f = 0.8613;
  const std::size_t n = 6000;  // 120 s: one bin is 1/120 Hz
  auto t = times(n, dt);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 0.002);
  std::vector<std::vector<double>> ch(3, std::vector<double>(n));
  for (int c = 0; c < 3; ++c) {
    for (std::size_t i = 0; i < n; ++i) ch[c][i] = 0.02 * std::cos(2 * kPi * f * t[i] - c) + g(rng);
  }
  ChannelViews views(ch.begin(), ch.end());
  const double coarse = coarse_peak_frequency_hz(ch[0], dt);
  EXPECT_NEAR(coarse, f, 0.5 / (8192 * dt));  // parabolic peak within half a Welch bin
  const double fine = refine_frequency_hz(views, t, 0, n, coarse);
  // Cramer-Rao: sigma_f = sqrt(12/(eta N^3))/(2 pi dt) with eta = 3 x 50 -> 2.6e-6 Hz; 5 sigma.
  EXPECT_NEAR(fine, f, 1.3e-5);
}

TEST(Spectral, HarmonicFitRecoversAmplitudesAndPhases) {
  const double dt = 0.02, f = 0.9;
  const std::size_t n = 5000;
  auto t = times(n, dt);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double w = 2 * kPi * f * t[i];
    x[i] = 0.003 + 1e-4 * t[i] + 0.02 * std::cos(w - 0.4) + 0.004 * std::cos(2 * w + 1.0) +
           0.001 * std::sin(3 * w);
  }
  HarmonicFit fit = fit_harmonics({x}, t, 0, n, f, 3)[0];
  // Noise-free data in the model: the LS fit is exact to rounding.
  EXPECT_NEAR(std::abs(fit.amplitude[0]), 0.02, 1e-12);
  EXPECT_NEAR(std::arg(fit.amplitude[0]), 0.4, 1e-9);  // x = |a| cos(w t - arg a)
  EXPECT_NEAR(std::abs(fit.amplitude[1]), 0.004, 1e-12);
  EXPECT_NEAR(std::arg(fit.amplitude[1]), -1.0, 1e-9);
  EXPECT_NEAR(std::abs(fit.amplitude[2]), 0.001, 1e-12);
  EXPECT_NEAR(fit.residual_variance, 0.0, 1e-20);
}

TEST(Spectral, HarmonicFitVarianceMatchesNoise) {
  const double dt = 0.02, f = 0.9, sigma = 0.01;
  const std::size_t n = 4000;
  auto t = times(n, dt);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, sigma);
  double predicted = 0.0, scatter = 0.0;
  const int trials = 400;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = 0.05 * std::cos(2 * kPi * f * t[i]) + g(rng);
    HarmonicFit fit = fit_harmonics({x}, t, 0, n, f, 2)[0];
    predicted += fit.variance[0] / trials;
    scatter += std::norm(fit.amplitude[0] - std::complex<double>(0.05, 0.0)) / trials;
  }
  // var(Re)+var(Im) = 2 sigma^2 / (N/2)... the fit's own estimate must match the scatter of
  // 400 trials (relative sampling error sqrt(1/400) = 5 %; 15 % is 3 sigma).
  EXPECT_NEAR(scatter / predicted, 1.0, 0.15);
  EXPECT_NEAR(predicted, 4 * sigma * sigma / n, 0.05 * predicted);  // analytic 2 x 2 sigma^2/N
}

TEST(Spectral, SteadyWindowExcludesRamps) {
  const double dt = 0.02, f = 0.86, ramp = 10.0, duration = 120.0;
  const std::size_t n = std::size_t(duration / dt) + 1;
  std::vector<std::vector<double>> ch(2, std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const double t = double(i) * dt;
    const double up = std::clamp(t / ramp, 0.0, 1.0),
                 down = std::clamp((duration - t) / ramp, 0.0, 1.0);
    const double g = 0.25 * (1 - std::cos(kPi * up)) * (1 - std::cos(kPi * down));
    ch[0][i] = g * std::cos(2 * kPi * f * t);
    ch[1][i] = 0.5 * g * std::sin(2 * kPi * f * t);
  }
  SteadyWindow w = find_steady_window(ChannelViews(ch.begin(), ch.end()), dt, f, 0.1, 8);
  ASSERT_TRUE(w.found);
  // The envelope exceeds 90 % of full only after about 0.8 of the ramp: the window must start
  // after 0.7 ramp and end before the ramp down, and cover most of the steady part.
  EXPECT_GT(double(w.begin) * dt, 0.7 * ramp);
  EXPECT_LT(double(w.end) * dt, duration - 0.7 * ramp);
  EXPECT_GT(double(w.end - w.begin) * dt, duration - 2 * ramp - 6.0);
  SteadyWindow trimmed = trim_to_periods(w, dt, f);
  const double periods = double(trimmed.end - trimmed.begin) * dt * f;
  EXPECT_NEAR(periods, std::round(periods), 0.5 * dt * f);  // whole periods to one sample
}

namespace {
// A partial standing wave on `x_m` (k 3.2 rad/m, f 0.86 Hz, 50 Hz, 300 s, 10 s half-cosine
// ramps): incident amplitude 1, a reflection `late_kr` from `arrival_s` on (`early_kr`
// before), white noise for the given SNR (dB) of the incident wave, seed fixed.
struct Tank {
  double dt = 0.02, f = 0.86, k = 3.2, ramp = 10.0, duration = 300.0;
  std::vector<double> x_m = {12, 12.2, 12.4, 12.6, 12.8, 13, 13.2, 13.4};
  double early_kr = 0.0, late_kr = 0.0, arrival_s = 1e9, snr_db = 20.0;
  std::vector<std::vector<double>> records() const {
    const std::size_t n = std::size_t(duration / dt) + 1;
    const double sigma = std::sqrt(0.5 * std::pow(10.0, -snr_db / 10.0));
    std::mt19937_64 rng(11);
    std::normal_distribution<double> noise(0.0, sigma);
    std::vector<std::vector<double>> ch(x_m.size(), std::vector<double>(n));
    for (std::size_t i = 0; i < n; ++i) {
      const double t = double(i) * dt;
      const double up = std::clamp(t / ramp, 0.0, 1.0),
                   down = std::clamp((duration - t) / ramp, 0.0, 1.0);
      const double g = 0.25 * (1 - std::cos(kPi * up)) * (1 - std::cos(kPi * down));
      const double kr = t >= arrival_s ? late_kr : early_kr;
      for (std::size_t c = 0; c < x_m.size(); ++c) {
        const double w = 2 * kPi * f * t;
        ch[c][i] =
            g * (std::cos(k * x_m[c] - w) + kr * std::cos(-k * x_m[c] - w + 0.7)) + noise(rng);
      }
    }
    return ch;
  }
  SteadyWindow window() const {
    const auto ch = records();
    return find_steady_window(ChannelViews(ch.begin(), ch.end()), dt, f, 0.1, 8);
  }
  double begin_s(const SteadyWindow& w) const { return double(w.begin) * dt; }
  double end_s(const SteadyWindow& w) const { return double(w.end) * dt; }
};
}  // namespace

// A reflection of 0.5 arriving at 150 s at SNR 20 dB: each channel's complex amplitude moves by
// about 50 % (the channel-averaged envelope only a few per cent): the window ends at the
// arrival, less the block it is seen in and the one dropped (at most 3 periods before it), and
// the change is classified as a pattern change; the start is at the end of the ramp-up.
TEST(Spectral, SteadyWindowEndsWhereAReflectionArrives) {
  Tank tank;
  tank.late_kr = 0.5, tank.arrival_s = 150.0;
  const SteadyWindow w = tank.window();
  ASSERT_TRUE(w.found);
  const double period = 1.0 / tank.f;
  EXPECT_LE(tank.end_s(w), 150.0);
  EXPECT_GE(tank.end_s(w), 150.0 - 3 * period);
  EXPECT_NEAR(double(w.change) * tank.dt, 150.0, period);
  EXPECT_GT(tank.begin_s(w), 0.7 * tank.ramp);
  EXPECT_LT(tank.begin_s(w), tank.ramp + period);
  EXPECT_EQ(w.end_reason, WindowEnd::pattern_change);
  EXPECT_GT(w.end_change, 0.3);  // the worst channel moves by ~0.5 / (1 - 0) of its amplitude
  // The reflected part, 150-290 s, is the next steady stretch.
  EXPECT_NEAR(double(w.next_begin) * tank.dt, 150.0, 3 * period);
  EXPECT_NEAR(double(w.next_end) * tank.dt, tank.duration - tank.ramp, 3 * period);
  // A late reflection of 0.2 (twice the tolerance) is seen as well.
  tank.late_kr = 0.2;
  const SteadyWindow weak = tank.window();
  EXPECT_LE(tank.end_s(weak), 150.0);
  EXPECT_GE(tank.end_s(weak), 150.0 - 3 * period);
  EXPECT_EQ(weak.end_reason, WindowEnd::pattern_change);
}

// The normal case: a reflection of 0.5 present from the start (nodes at half the incident
// amplitude), SNR 20 dB, and also 10 dB (noise sd 0.22 of the amplitude): the window keeps the
// whole steady part, 10-290 s, less the last 20 % of each ramp and a period at each end, and
// ends at the ramp-down, which every channel shows alike.
TEST(Spectral, SteadyWindowKeepsAStandingWaveWhole) {
  for (const double snr : {20.0, 10.0}) {
    Tank tank;
    tank.early_kr = 0.5, tank.snr_db = snr;
    const SteadyWindow w = tank.window();
    ASSERT_TRUE(w.found) << snr;
    const double period = 1.0 / tank.f;
    EXPECT_GT(tank.begin_s(w), 0.7 * tank.ramp) << snr;
    EXPECT_LT(tank.begin_s(w), tank.ramp + period) << snr;
    EXPECT_GT(tank.end_s(w), tank.duration - tank.ramp - period) << snr;
    EXPECT_LT(tank.end_s(w), tank.duration - 0.7 * tank.ramp) << snr;
    EXPECT_EQ(w.end_reason, WindowEnd::amplitude_change) << snr;
    EXPECT_LT(w.end_change, -0.1) << snr;  // the ramp-down: smaller, by more than the tolerance
    EXPECT_EQ(w.next_end, 0u) << snr;      // and nothing steady after it
  }
}

// One sensor has no pattern, only its envelope: a step from 1 to 1.3 at 150 s ends the window
// as an amplitude change of +30 %; a glitch (one period of double amplitude at 80 s) does not.
TEST(Spectral, SteadyWindowOfOneChannelEndsAtAnEnvelopeStep) {
  Tank tank;
  tank.x_m = {12.0};
  auto ch = tank.records();
  const double period = 1.0 / tank.f;
  for (std::size_t i = 0; i < ch[0].size(); ++i) {
    const double t = double(i) * tank.dt;
    if (t >= 150.0) ch[0][i] *= 1.3;
    if (t >= 80.0 && t < 80.0 + period) ch[0][i] *= 2.0;
  }
  const SteadyWindow w =
      find_steady_window(ChannelViews(ch.begin(), ch.end()), tank.dt, tank.f, 0.1, 8);
  ASSERT_TRUE(w.found);
  EXPECT_LT(tank.begin_s(w), tank.ramp + period);
  EXPECT_LE(tank.end_s(w), 150.0);
  EXPECT_GE(tank.end_s(w), 150.0 - 3 * period);
  EXPECT_EQ(w.end_reason, WindowEnd::amplitude_change);
  EXPECT_NEAR(w.end_change, 0.3, 0.03);  // 3 % is 2-3 sd of one block at 20 dB
}

// A wave at Nyquist (cos(pi i)): sin(omega t) is zero at every sample, the block fits are
// singular; the window is not found (the whole record, found = false), nothing is thrown.
TEST(Spectral, SteadyWindowAtNyquistFallsBackToTheWholeRecord) {
  std::vector<double> x(2000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = i % 2 ? -1.0 : 1.0;
  const SteadyWindow w = find_steady_window({x}, 0.02, 25.0, 0.1, 8);
  EXPECT_FALSE(w.found);
  EXPECT_EQ(w.end_reason, WindowEnd::not_found);
  EXPECT_EQ(w.begin, 0u);
  EXPECT_EQ(w.end, x.size());
}

TEST(Spectral, FftFriendlyLength) {
  EXPECT_EQ(fft_friendly_length(1024), 1024u);
  EXPECT_EQ(fft_friendly_length(360001), 360000u);  // 2^6 3^2 5^4
  EXPECT_EQ(fft_friendly_length(997), 980u);        // 997 is prime; 980 = 2^2 5 7^2
}

namespace {

// unit_phasors against sincos in long double. Bound: the seed's argument omega t is rounded
// once (|omega t| 2^-53), the grid time t0 + k dt once more (as much again), and each of at
// most kPhasorReseed rotations adds a few ulp (4 per step allowed).
void expect_phasors_match_sincos(const std::vector<double>& t, double dt, double omega) {
  std::vector<double> cosine(t.size()), sine(t.size());
  unit_phasors(omega, t.data(), t.size(), dt, cosine.data(), sine.data());
  const double eps = std::ldexp(1.0, -53);
  for (std::size_t i = 0; i < t.size(); ++i) {
    const long double arg = static_cast<long double>(omega) * t[i];
    const double bound = (2.0 * std::abs(omega * t[i]) + 4.0 * double(kPhasorReseed)) * eps;
    const double err =
        std::hypot(double(cosine[i] - std::cos(arg)), double(sine[i] - std::sin(arg)));
    ASSERT_LE(err, bound) << "omega " << omega << " rad/s, sample " << i << " at " << t[i] << " s";
  }
}

}  // namespace

// An hour at 100 Hz (360000 samples; time stamps as a logger writes them, decimal, rounded to
// the nearest double) at the lowest and highest tank frequencies and a harmonic near Nyquist:
// the error stays within the bound above (about 1e-12 at the hour's end, 5e-13 early on).
TEST(Spectral, UnitPhasorsMatchSincosOnAnHourRecord) {
  std::vector<double> t(360000);
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = double(i) / 100.0;
  for (double f_hz : {0.05, 0.86, 3.3, 49.7})
    expect_phasors_match_sincos(t, 0.01, 2.0 * kPi * f_hz);
}

// Off-grid times (a logger's jitter of up to 1 % of a step on every third sample, the seeds'
// included) get their exact sincos.
TEST(Spectral, UnitPhasorsFollowJitteredTimes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  std::vector<double> t(5000);
  for (std::size_t i = 0; i < t.size(); ++i)
    t[i] = 0.02 * (double(i) + (i % 3 == 0 ? jitter(rng) : 0.0));
  expect_phasors_match_sincos(t, 0.02, 2.0 * kPi * 1.3);
}
