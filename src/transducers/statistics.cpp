#include "transducers/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <span>

#include "core/error.hpp"
#include "transducers/spectral.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::transducers {
namespace {

using cplx = std::complex<double>;

// x with each one-sided FFT bin times `factor(f)` (DC dropped: records are zero mean), and
// those bins.
struct Filtered {
  std::vector<double> signal;
  std::vector<cplx> bins;
};

Filtered filter(std::span<const double> x, double dt_s,
                const std::function<double(double)>& factor) {
  RealFft fft(x.size());
  Filtered out;
  out.bins = fft.forward(x.data());
  out.bins[0] = 0.0;
  for (std::size_t m = 1; m < out.bins.size(); ++m)
    out.bins[m] *= factor(bin_frequency_hz(m, x.size(), dt_s));
  if (x.size() % 2 == 0) out.bins.back().imag(0.0);  // Nyquist is real (the inverse's view)
  out.signal = fft.inverse(out.bins);
  return out;
}

}  // namespace

Reconstruction pressure_to_elevation(std::span<const double> head_m, double dt_s,
                                     double water_depth_m, double sensor_depth_m,
                                     const CutoffPolicy& policy) {
  Reconstruction out;
  bool below_floor = false;  // R(f) decreases with f: once below the floor, stays below
  Filtered filtered = filter(head_m, dt_s, [&](double f) {
    if (below_floor || (policy.max_frequency_hz > 0.0 && f > policy.max_frequency_hz)) return 0.0;
    const double k = waves::wave_number(2.0 * waves::kPi * f, water_depth_m);
    const double r = waves::pressure_response(k, water_depth_m, sensor_depth_m);
    if (r < policy.response_floor) {
      below_floor = true;
      return 0.0;
    }
    out.cutoff_hz = std::max(out.cutoff_hz, f);
    return 1.0 / r;
  });
  out.elevation_m = std::move(filtered.signal);
  out.spectrum = std::move(filtered.bins);
  return out;
}

std::vector<double> elevation_to_pressure(std::span<const double> elevation_m, double dt_s,
                                          double water_depth_m, double sensor_depth_m) {
  return filter(elevation_m, dt_s,
                [&](double f) {
                  const double k = waves::wave_number(2.0 * waves::kPi * f, water_depth_m);
                  return waves::pressure_response(k, water_depth_m, sensor_depth_m);
                })
      .signal;
}

WaveStatistics wave_statistics(std::span<const double> eta, double dt_s, double max_frequency_hz) {
  RealFft fft(eta.size());
  return wave_statistics(eta, fft.forward(eta.data()), dt_s, max_frequency_hz);
}

WaveStatistics wave_statistics(std::span<const double> eta, const std::vector<cplx>& bins,
                               double dt_s, double max_frequency_hz) {
  if (bins.size() != eta.size() / 2 + 1) {
    throw NumericalError("wave statistics: " + std::to_string(bins.size()) + " FFT bins for " +
                             std::to_string(eta.size()) + " samples",
                         "expected n/2 + 1");
  }
  WaveStatistics s;
  std::vector<double> crossings;
  std::vector<double> heights;
  double hi = -INFINITY, lo = INFINITY;
  for (std::size_t i = 1; i < eta.size(); ++i) {
    hi = std::max(hi, eta[i]);
    lo = std::min(lo, eta[i]);
    if (eta[i - 1] < 0.0 && eta[i] >= 0.0) {
      const double t = (double(i - 1) + eta[i - 1] / (eta[i - 1] - eta[i])) * dt_s;
      if (!crossings.empty()) heights.push_back(hi - lo);
      crossings.push_back(t);
      hi = eta[i];
      lo = eta[i];
    }
  }
  s.waves = int(heights.size());
  if (s.waves > 0) {
    s.h_mean_m = std::accumulate(heights.begin(), heights.end(), 0.0) / s.waves;
    double sq = 0.0;
    for (double h : heights) sq += h * h;
    s.h_rms_m = std::sqrt(sq / s.waves);
    std::sort(heights.begin(), heights.end(), std::greater<>());
    const std::size_t third = std::max<std::size_t>(1, heights.size() / 3);
    s.h_one_third_m =
        std::accumulate(heights.begin(), heights.begin() + long(third), 0.0) / double(third);
    s.h_max_m = heights.front();
    s.t_z_s = (crossings.back() - crossings.front()) / s.waves;
  }
  const double n = double(eta.size());
  const double df = 1.0 / (n * dt_s);
  double m0 = 0.0, m1 = 0.0, m2 = 0.0, peak = 0.0, f_peak = 0.0;
  for (std::size_t m = 1; m < bins.size(); ++m) {
    const double f = double(m) * df;
    if (max_frequency_hz > 0.0 && f > max_frequency_hz) break;
    const bool nyquist = eta.size() % 2 == 0 && m == bins.size() - 1;
    const double density = (nyquist ? 1.0 : 2.0) * std::norm(bins[m]) * dt_s / n;  // units^2/Hz
    m0 += density * df;
    m1 += density * f * df;
    m2 += density * f * f * df;
    if (density > peak) peak = density, f_peak = f;
  }
  s.hm0_m = 4.0 * std::sqrt(m0);
  s.tp_s = f_peak > 0.0 ? 1.0 / f_peak : 0.0;
  s.tm01_s = m1 > 0.0 ? m0 / m1 : 0.0;
  s.tm02_s = m2 > 0.0 ? std::sqrt(m0 / m2) : 0.0;
  return s;
}

}  // namespace wavetank::transducers
