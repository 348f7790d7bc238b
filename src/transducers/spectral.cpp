#include "transducers/spectral.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "core/error.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::transducers {
namespace {

using waves::kPi;
using cplx = std::complex<double>;

// Coarse Welch segments: at most 2^14 samples (164 s at 100 Hz): enough resolution for a
// starting guess that the refinement then takes far below one bin.
constexpr std::size_t kMaxWelchSegment = 16384;
// The refinement stops when the frequency moves by less than this, relative.
constexpr double kFrequencyTolerance = 1e-12;
// Demodulation passes: each one removes most of the block approximation error.
constexpr int kMaxRefinePasses = 6;
// The coarse (Welch) peak is within 1 % of f0: its bin is below 0.6 % for tank waves.
constexpr double kCoarseRelativeError = 0.01;
// Grid step of the first refinement search, in window bins: the periodogram peak is about
// one bin wide, so a quarter bin cannot step over it.
constexpr double kGridStepBins = 0.25;
// Search half-width of the refinement, in bins of the analysis window.
constexpr double kRefineHalfWidthBins = 1.5;

// Maximises f on [lo, hi] with GSL Brent from a grid start; returns the arg max.
double maximise(const std::function<double(double)>& f, double lo, double hi, int grid) {
  double best_x = lo, best_f = -INFINITY;
  for (int i = 0; i <= grid; ++i) {
    const double x = lo + (hi - lo) * i / grid;
    const double v = f(x);
    if (v > best_f) best_f = v, best_x = x;
  }
  const double step = (hi - lo) / grid;
  double a = std::max(lo, best_x - step), b = std::min(hi, best_x + step);
  if (!(best_x > a && best_x < b)) return best_x;  // maximum at the edge of the search
  const double fa = -f(a), fb = -f(b), fm = -best_f;
  if (!(fm < fa && fm < fb)) return best_x;
  struct Ctx {
    const std::function<double(double)>* f;
  } ctx{&f};
  gsl_function g;
  g.function = [](double x, void* p) { return -(*static_cast<Ctx*>(p)->f)(x); };
  g.params = &ctx;
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  gsl_min_fminimizer* s = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
  gsl_min_fminimizer_set_with_values(s, &g, best_x, fm, a, fa, b, fb);
  double x = best_x;
  for (int it = 0; it < 100; ++it) {
    if (gsl_min_fminimizer_iterate(s) != GSL_SUCCESS) break;
    x = gsl_min_fminimizer_x_minimum(s);
    a = gsl_min_fminimizer_x_lower(s);
    b = gsl_min_fminimizer_x_upper(s);
    if (gsl_min_test_interval(a, b, 0.0, 1e-14) == GSL_SUCCESS) break;
  }
  gsl_min_fminimizer_free(s);
  gsl_set_error_handler(old);
  return x;
}

}  // namespace

RealFft::RealFft(std::size_t n) : n_(n) {
  if (n < 2) throw NumericalError("FFT of fewer than 2 samples", "n = " + std::to_string(n));
  real_ = fftw_alloc_real(n);
  spec_ = fftw_alloc_complex(n / 2 + 1);
  forward_plan_ = fftw_plan_dft_r2c_1d(int(n), real_, spec_, FFTW_ESTIMATE);
  inverse_plan_ = fftw_plan_dft_c2r_1d(int(n), spec_, real_, FFTW_ESTIMATE);
}

RealFft::~RealFft() {
  fftw_destroy_plan(forward_plan_);
  fftw_destroy_plan(inverse_plan_);
  fftw_free(real_);
  fftw_free(spec_);
}

std::vector<cplx> RealFft::forward(const double* x) {
  std::copy(x, x + n_, real_);
  fftw_execute(forward_plan_);
  std::vector<cplx> out(n_ / 2 + 1);
  for (std::size_t m = 0; m < out.size(); ++m) out[m] = {spec_[m][0], spec_[m][1]};
  return out;
}

std::vector<double> RealFft::inverse(const std::vector<cplx>& bins) {
  if (bins.size() != n_ / 2 + 1) throw NumericalError("inverse FFT: wrong bin count", "");
  for (std::size_t m = 0; m < bins.size(); ++m)
    spec_[m][0] = bins[m].real(), spec_[m][1] = bins[m].imag();
  spec_[0][1] = 0.0;                        // DC is real
  if (n_ % 2 == 0) spec_[n_ / 2][1] = 0.0;  // so is Nyquist for even n
  fftw_execute(inverse_plan_);              // c2r destroys its input: bins were copied
  std::vector<double> out(real_, real_ + n_);
  for (double& v : out) v /= double(n_);
  return out;
}

std::size_t fft_friendly_length(std::size_t n) {
  for (std::size_t m = n; m > 1; --m) {
    std::size_t r = m;
    for (std::size_t p : {2, 3, 5, 7}) {
      while (r % p == 0) r /= p;
    }
    if (r == 1) return m;
  }
  return n;
}

double bin_frequency_hz(std::size_t m, std::size_t n, double dt_s) {
  return double(m) / (double(n) * dt_s);
}

std::vector<double> welch_psd(const std::vector<double>& x, double dt_s, std::size_t segment) {
  segment = std::min(segment, x.size());
  RealFft fft(segment);
  std::vector<double> window(segment), buffer(segment);
  double w2 = 0.0;
  for (std::size_t i = 0; i < segment; ++i) {
    window[i] = 0.5 - 0.5 * std::cos(2.0 * kPi * double(i) / double(segment));
    w2 += window[i] * window[i];
  }
  std::vector<double> psd(segment / 2 + 1, 0.0);
  const std::size_t hop = std::max<std::size_t>(1, segment / 2);
  std::size_t count = 0;
  for (std::size_t start = 0; start + segment <= x.size(); start += hop) {
    for (std::size_t i = 0; i < segment; ++i) buffer[i] = x[start + i] * window[i];
    auto bins = fft.forward(buffer.data());
    for (std::size_t m = 0; m < bins.size(); ++m) psd[m] += std::norm(bins[m]);
    ++count;
  }
  // One-sided density: 2 |X|^2 dt / sum(w^2), DC and Nyquist not doubled.
  for (std::size_t m = 0; m < psd.size(); ++m) {
    const bool edge = m == 0 || (segment % 2 == 0 && m == segment / 2);
    psd[m] *= (edge ? 1.0 : 2.0) * dt_s / (w2 * double(count));
  }
  return psd;
}

double coarse_peak_frequency_hz(const std::vector<double>& x, double dt_s) {
  std::size_t segment = 1;
  while (segment * 2 <= std::min(x.size(), kMaxWelchSegment)) segment *= 2;
  auto psd = welch_psd(x, dt_s, segment);
  std::size_t peak = 1;
  for (std::size_t m = 2; m < psd.size(); ++m) {
    if (psd[m] > psd[peak]) peak = m;
  }
  if (!(psd[peak] > 0.0)) {
    throw NumericalError("flat signal: no spectral peak",
                         "peak power " + std::to_string(psd[peak]));
  }
  double offset = 0.0;
  if (peak + 1 < psd.size() && psd[peak - 1] > 0.0 && psd[peak + 1] > 0.0) {
    const double a = std::log(psd[peak - 1]), b = std::log(psd[peak]), c = std::log(psd[peak + 1]);
    const double den = a - 2.0 * b + c;
    if (den < 0.0) offset = std::clamp(0.5 * (a - c) / den, -0.5, 0.5);
  }
  return (double(peak) + offset) / (double(segment) * dt_s);
}

SteadyWindow find_steady_window(const ChannelViews& channels, double dt_s, double frequency_hz,
                                double tolerance, std::size_t min_periods) {
  const std::size_t n = channels.front().size();
  const std::size_t block =
      std::max<std::size_t>(2, std::size_t(std::lround(1.0 / (frequency_hz * dt_s))));
  const std::size_t blocks = n / block;
  SteadyWindow whole{0, n, false};
  if (blocks < min_periods + 2) return whole;
  std::vector<double> envelope(blocks, 0.0);
  for (const auto x : channels) {
    std::vector<double> rms(blocks, 0.0);
    double top = 0.0;
    for (std::size_t b = 0; b < blocks; ++b) {
      double s = 0.0;
      for (std::size_t i = b * block; i < (b + 1) * block; ++i) s += x[i] * x[i];
      rms[b] = std::sqrt(s / double(block));
      top = std::max(top, rms[b]);
    }
    if (top > 0.0) {
      for (std::size_t b = 0; b < blocks; ++b)
        envelope[b] += rms[b] / top / double(channels.size());
    }
  }
  const double top = *std::max_element(envelope.begin(), envelope.end());
  std::vector<double> strong;
  for (double e : envelope) {
    if (e > 0.5 * top) strong.push_back(e);
  }
  std::nth_element(strong.begin(), strong.begin() + strong.size() / 2, strong.end());
  const double level = strong[strong.size() / 2];
  std::size_t best_begin = 0, best_len = 0;
  for (std::size_t b = 0; b < blocks;) {
    if (std::abs(envelope[b] - level) > tolerance * level) {
      ++b;
      continue;
    }
    std::size_t e = b;
    while (e < blocks && std::abs(envelope[e] - level) <= tolerance * level) ++e;
    if (e - b > best_len) best_len = e - b, best_begin = b;
    b = e;
  }
  if (best_len < min_periods + 2) return whole;
  // Drop one period at each end: the envelope there is only just inside the tolerance.
  return {(best_begin + 1) * block, (best_begin + best_len - 1) * block, true};
}

SteadyWindow trim_to_periods(SteadyWindow w, double dt_s, double frequency_hz) {
  const double duration = double(w.end - w.begin) * dt_s;
  const double periods = std::floor(duration * frequency_hz + 1e-9);
  if (periods < 1.0) return w;
  const std::size_t len = std::size_t(std::lround(periods / frequency_hz / dt_s));
  w.end = std::min(w.end, w.begin + std::max<std::size_t>(len, 2));
  return w;
}

double refine_frequency_hz(const ChannelViews& channels, const std::vector<double>& time_s,
                           std::size_t begin, std::size_t end, double initial_hz) {
  const std::size_t n = end - begin;
  const std::size_t nch = channels.size();
  const double dt = (time_s[end - 1] - time_s[begin]) / double(n - 1);
  const double window_s = double(n) * dt;
  double f = initial_hz;
  for (int pass = 0; pass < kMaxRefinePasses; ++pass) {
    // Blocks of about one period: within a block a residual offset delta turns the phase by
    // 2 pi delta / f, so block sums stand for the samples while delta << f.
    const std::size_t block = std::max<std::size_t>(1, std::size_t(std::lround(1.0 / (f * dt))));
    const std::size_t blocks = (n + block - 1) / block;
    std::vector<double> centre(blocks, 0.0);
    std::vector<double> zr(nch * blocks, 0.0), zi(nch * blocks, 0.0);  // block sums [c][b]
    const double sr = std::cos(2.0 * kPi * f * dt), si = -std::sin(2.0 * kPi * f * dt);
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t i0 = b * block, i1 = std::min(n, i0 + block);
      centre[b] = 0.5 * (time_s[begin + i0] + time_s[begin + i1 - 1]);
      // e^{-i omega t}: exact at the block start, then rotated sample by sample (one sincos
      // a block, rounding reset before it can grow).
      double pr = std::cos(2.0 * kPi * f * time_s[begin + i0]);
      double pi = -std::sin(2.0 * kPi * f * time_s[begin + i0]);
      for (std::size_t i = i0; i < i1; ++i) {
        for (std::size_t c = 0; c < nch; ++c) {
          const double x = channels[c][begin + i];
          zr[c * blocks + b] += x * pr;
          zi[c * blocks + b] += x * pi;
        }
        const double nr = pr * sr - pi * si;
        pi = pr * si + pi * sr;
        pr = nr;
      }
    }
    std::vector<double> tr(blocks), ti(blocks);
    auto power = [&](double delta) {
      for (std::size_t b = 0; b < blocks; ++b) {  // shared by all channels
        const double ph = 2.0 * kPi * delta * (centre[b] - centre[0]);
        tr[b] = std::cos(ph);
        ti[b] = -std::sin(ph);
      }
      double p = 0.0;
      for (std::size_t c = 0; c < nch; ++c) {
        const double* ar = &zr[c * blocks];
        const double* ai = &zi[c * blocks];
        double re = 0.0, im = 0.0;
        for (std::size_t b = 0; b < blocks; ++b) {
          re += ar[b] * tr[b] - ai[b] * ti[b];
          im += ar[b] * ti[b] + ai[b] * tr[b];
        }
        p += re * re + im * im;
      }
      return p;
    };
    // First pass: the coarse estimate may be several window bins off, so search +-1 % of f
    // on a grid of a quarter bin; then +-1.5 bins around the current value.
    const double bin = 1.0 / window_s;
    const double half = pass == 0 ? std::max(kRefineHalfWidthBins * bin, kCoarseRelativeError * f)
                                  : kRefineHalfWidthBins * bin;
    const int grid = std::max(30, int(std::ceil(2.0 * half / (kGridStepBins * bin))));
    const double delta = maximise(power, -half, half, grid);
    f += delta;
    if (std::abs(delta) < kFrequencyTolerance * f) break;
  }
  require_finite(f, "refined frequency");
  return f;
}

std::vector<HarmonicFit> fit_harmonics(const ChannelViews& channels,
                                       const std::vector<double>& time_s, std::size_t begin,
                                       std::size_t end, double frequency_hz, int harmonics) {
  const std::size_t n = end - begin;
  const int columns = 2 + 2 * harmonics;
  const std::size_t nch = channels.size();
  const double t_mid = 0.5 * (time_s[begin] + time_s[end - 1]);
  const double half = std::max(1e-30, 0.5 * (time_s[end - 1] - time_s[begin]));
  const double omega = 2.0 * kPi * frequency_hz;
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(columns, columns);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(columns, Eigen::Index(nch));
  std::vector<double> xx(nch, 0.0), xs(nch, 0.0);
  std::vector<double> row(std::size_t(columns), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = time_s[begin + i];
    row[0] = 1.0;
    row[1] = (t - t_mid) / half;
    const double c1 = std::cos(omega * t), s1 = std::sin(omega * t);
    double c = c1, s = s1;
    for (int m = 0; m < harmonics; ++m) {
      row[std::size_t(2 + 2 * m)] = c;
      row[std::size_t(3 + 2 * m)] = s;
      const double cn = c * c1 - s * s1;  // angle addition: cos((m+1) w t), sin((m+1) w t)
      s = s * c1 + c * s1;
      c = cn;
    }
    for (int a = 0; a < columns; ++a) {
      for (int b = a; b < columns; ++b) normal(a, b) += row[std::size_t(a)] * row[std::size_t(b)];
    }
    for (std::size_t ch = 0; ch < nch; ++ch) {
      const double v = channels[ch][begin + i];
      for (int a = 0; a < columns; ++a) rhs(a, Eigen::Index(ch)) += row[std::size_t(a)] * v;
      xx[ch] += v * v;
      xs[ch] += v;
    }
  }
  for (int a = 0; a < columns; ++a) {
    for (int b = 0; b < a; ++b) normal(a, b) = normal(b, a);
  }
  Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
  if (ldlt.info() != Eigen::Success || ldlt.rcond() < 1e-12) {
    throw NumericalError(
        "harmonic fit is singular (window too short or harmonics above Nyquist)",
        "f0 = " + std::to_string(frequency_hz) + " Hz, samples " + std::to_string(n));
  }
  const Eigen::MatrixXd inv = ldlt.solve(Eigen::MatrixXd::Identity(columns, columns));
  std::vector<HarmonicFit> out(nch);
  const double dof = std::max(1.0, double(n) - columns);
  for (std::size_t ch = 0; ch < nch; ++ch) {
    const Eigen::VectorXd r = rhs.col(Eigen::Index(ch));
    const Eigen::VectorXd beta = inv * r;
    HarmonicFit& fit = out[ch];
    fit.residual_variance = std::max(0.0, xx[ch] - beta.dot(r)) / dof;
    fit.signal_variance = (xx[ch] - xs[ch] * xs[ch] / double(n)) / double(n);
    for (int m = 0; m < harmonics; ++m) {
      fit.amplitude.emplace_back(beta[2 + 2 * m], beta[3 + 2 * m]);
      fit.variance.push_back(fit.residual_variance *
                             (inv(2 + 2 * m, 2 + 2 * m) + inv(3 + 2 * m, 3 + 2 * m)));
    }
  }
  return out;
}

}  // namespace wavetank::transducers
