#include "transducers/spectral.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <mutex>
#include <new>
#include <optional>
#include <string>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "transducers/threads.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::transducers {
namespace {

using waves::kPi;
using cplx = std::complex<double>;

// Coarse Welch segments: at most 2^14 samples (164 s at 100 Hz): enough resolution for a
// starting guess that the refinement then takes far below one bin.
constexpr std::size_t kMaxWelchSegment = 16384;
// Demodulation passes: each one removes most of the block approximation error.
constexpr int kMaxRefinePasses = 6;
// The coarse (Welch) peak is within 1 % of f0: its bin is below 0.6 % for tank waves.
constexpr double kCoarseRelativeError = 0.01;
// Grid step of the first refinement search, in window bins: the periodogram peak is about
// one bin wide, so a quarter bin cannot step over it.
constexpr double kGridStepBins = 0.25;
// Search half-width of the refinement, in bins of the analysis window.
constexpr double kRefineHalfWidthBins = 1.5;

// The refinement's power near its peak is P0 (1 - (pi delta T)^2 / 3) for a window of T s,
// and P carries a relative rounding of about 1e-14 (sums of a few thousand block terms): two
// offsets closer than sqrt(3e-14) / pi ~ 6e-8 window bins cannot be told apart (passes after
// the first do move f by +-6e-8 bins, at random). A pass moving f by less than
// kResolvedBins is done: the next one would move it by rounding only (the first pass takes
// the coarse error of a few bins to below 1e-7 bins).
constexpr double kResolvedBins = 1e-6;
// Brent's bracket narrower than this, in window bins, holds no better point (50 times below
// the resolution above): iterating further only shrinks it about the same x.
constexpr double kBracketBins = 1e-9;

// Welch segments a thread takes at least (each is an FFT of up to 2^14 samples).
constexpr std::size_t kMinSegmentsPerThread = 4;

// Grid points of maximise a thread takes at least (each is a pass over the channels' block
// sums: below, a thread's start costs more than it saves).
constexpr std::size_t kMinGridPerThread = 8;

// Maximises f on [lo, hi] with GSL Brent from a grid start, to a bracket of `tolerance`
// (absolute) or 1e-14 of x (relative); returns the arg max. The grid's points are evaluated
// on several threads (f must allow that), the first best one in grid order taken.
double maximise(const std::function<double(double)>& f, double lo, double hi, int grid,
                double tolerance) {
  std::vector<double> values(std::size_t(grid) + 1);
  const auto grid_x = [&](std::size_t i) { return lo + (hi - lo) * int(i) / grid; };
  parallel_ranges(values.size(), kMinGridPerThread, [&](std::size_t from, std::size_t to) {
    for (std::size_t i = from; i < to; ++i) values[i] = f(grid_x(i));
  });
  double best_x = lo, best_f = -INFINITY;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (values[i] > best_f) best_f = values[i], best_x = grid_x(i);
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
    if (gsl_min_test_interval(a, b, tolerance, 1e-14) == GSL_SUCCESS) break;
  }
  gsl_min_fminimizer_free(s);
  gsl_set_error_handler(old);
  return x;
}

// A grid offset turning the phase by less than this is added to first order: the dropped
// second-order term, below 5e-17, is under the rounding of the values themselves.
constexpr double kFirstOrderPhase = 1e-8;

// Partial sums per lane of lane_dot: one chain of additions would wait on the adder's latency
// at every sample; four independent ones keep it busy (and vectorise).
constexpr std::size_t kDotLanes = 4;

// Blocks (about a period each) of the frequency refinement's demodulation a thread takes at
// least.
constexpr std::size_t kMinBlocksPerThread = 256;

// Chunks (kPhasorReseed samples) of the harmonic fit a thread takes at least: below, a
// thread's start costs more than it saves.
constexpr std::size_t kMinChunksPerThread = 16;

// sum_j u[j] v[j] in kDotLanes interleaved partial sums.
double lane_dot(const double* u, const double* v, std::size_t n) {
  double acc[kDotLanes] = {};
  std::size_t j = 0;
  for (; j + kDotLanes <= n; j += kDotLanes) {
    for (std::size_t l = 0; l < kDotLanes; ++l) acc[l] += u[j + l] * v[j + l];
  }
  for (; j < n; ++j) acc[0] += u[j] * v[j];
  return (acc[0] + acc[1]) + (acc[2] + acc[3]);
}

}  // namespace

void unit_phasors(double omega, const double* time_s, std::size_t n, double dt_s, double* cosine,
                  double* sine) {
  const double rc = std::cos(omega * dt_s), rs = std::sin(omega * dt_s);
  for (std::size_t i0 = 0; i0 < n; i0 += kPhasorReseed) {
    const std::size_t i1 = std::min(n, i0 + kPhasorReseed);
    const double t0 = time_s[i0];
    double c = std::cos(omega * t0), s = std::sin(omega * t0);  // on the grid t0 + (i - i0) dt
    for (std::size_t i = i0; i < i1; ++i) {
      const double phase = omega * (time_s[i] - (t0 + double(i - i0) * dt_s));
      if (std::abs(phase) < kFirstOrderPhase) {
        cosine[i] = c - s * phase;
        sine[i] = s + c * phase;
      } else {
        cosine[i] = std::cos(omega * time_s[i]);
        sine[i] = std::sin(omega * time_s[i]);
      }
      const double cn = c * rc - s * rs;
      s = s * rc + c * rs;
      c = cn;
    }
  }
}

namespace {

constexpr std::size_t kHugePageBytes = std::size_t(2) << 20;
// Transform buffers from this size on are allocated in whole huge pages.
constexpr std::size_t kHugeBufferBytes = std::size_t(1) << 20;

// A transform buffer of `bytes`: SIMD-aligned (fftw_malloc), and from kHugeBufferBytes on in
// whole huge pages on a huge-page boundary, mapped at once (a long record's buffers are MB,
// and a fault per 4 KB page costs more than the transform on virtual machines).
void* alloc_fft_buffer(std::size_t bytes) {
  if (bytes < kHugeBufferBytes) return fftw_malloc(bytes);
  const std::size_t size = (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
  void* p = std::aligned_alloc(kHugePageBytes, size);
  if (p == nullptr) throw std::bad_alloc();
  prefault_pages(p, size);
  return p;
}

// FFTW's planner (plans made and destroyed) is not thread-safe; executing plans is.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

void free_fft_buffer(void* p, std::size_t bytes) {
  if (bytes < kHugeBufferBytes) {
    fftw_free(p);
  } else {
    std::free(p);
  }
}

}  // namespace

RealFft::RealFft(std::size_t n) : n_(n) {
  if (n < 2) throw NumericalError("FFT of fewer than 2 samples", "n = " + std::to_string(n));
  real_ = static_cast<double*>(alloc_fft_buffer(n * sizeof(double)));
  spec_ = static_cast<fftw_complex*>(alloc_fft_buffer((n / 2 + 1) * sizeof(fftw_complex)));
  const std::lock_guard<std::mutex> lock(planner_mutex());
  forward_plan_ = fftw_plan_dft_r2c_1d(int(n), real_, spec_, FFTW_ESTIMATE);
}

RealFft::~RealFft() {
  {
    const std::lock_guard<std::mutex> lock(planner_mutex());
    fftw_destroy_plan(forward_plan_);
    if (inverse_plan_) fftw_destroy_plan(inverse_plan_);
  }
  free_fft_buffer(real_, n_ * sizeof(double));
  free_fft_buffer(spec_, (n_ / 2 + 1) * sizeof(fftw_complex));
}

std::span<const cplx> RealFft::forward_view(const double* x) {
  std::copy(x, x + n_, real_);
  fftw_execute(forward_plan_);
  // fftw_complex is double[2], laid out as std::complex<double> (FFTW's documented use).
  return {reinterpret_cast<const cplx*>(spec_), n_ / 2 + 1};
}

std::vector<cplx> RealFft::forward(const double* x) {
  const auto bins = forward_view(x);
  std::vector<cplx> out;
  reserve_mapped(out, bins.size());
  out.assign(bins.begin(), bins.end());
  return out;
}

std::vector<double> RealFft::inverse(const std::vector<cplx>& bins) {
  if (bins.size() != n_ / 2 + 1) throw NumericalError("inverse FFT: wrong bin count", "");
  for (std::size_t m = 0; m < bins.size(); ++m)
    spec_[m][0] = bins[m].real(), spec_[m][1] = bins[m].imag();
  spec_[0][1] = 0.0;                        // DC is real
  if (n_ % 2 == 0) spec_[n_ / 2][1] = 0.0;  // so is Nyquist for even n
  // Planned on first use: most transforms of a size are forward only (planning costs as much
  // as several transforms of a long record).
  if (!inverse_plan_) {
    const std::lock_guard<std::mutex> lock(planner_mutex());
    inverse_plan_ = fftw_plan_dft_c2r_1d(int(n_), spec_, real_, FFTW_ESTIMATE);
  }
  fftw_execute(inverse_plan_);  // c2r destroys its input: bins were copied
  std::vector<double> out;
  reserve_mapped(out, n_);
  for (std::size_t i = 0; i < n_; ++i) out.push_back(real_[i] / double(n_));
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

std::vector<double> welch_psd(std::span<const double> x, double dt_s, std::size_t segment) {
  segment = std::min(segment, x.size());
  std::vector<double> window(segment);
  double w2 = 0.0;
  for (std::size_t i = 0; i < segment; ++i) {
    window[i] = 0.5 - 0.5 * std::cos(2.0 * kPi * double(i) / double(segment));
    w2 += window[i] * window[i];
  }
  const std::size_t bins = segment / 2 + 1;
  const std::size_t hop = std::max<std::size_t>(1, segment / 2);
  const std::size_t count = (x.size() - segment) / hop + 1;
  // Each segment's periodogram (segments spread over threads, each range with its own plan),
  // then summed in segment order: the sums of one pass.
  std::vector<double> power;  // [s * bins + m]
  reserve_mapped(power, count * bins);
  power.resize(count * bins);
  parallel_ranges(count, kMinSegmentsPerThread, [&](std::size_t from, std::size_t to) {
    RealFft fft(segment);
    std::vector<double> buffer(segment);
    for (std::size_t s = from; s < to; ++s) {
      const double* xs = x.data() + s * hop;
      for (std::size_t i = 0; i < segment; ++i) buffer[i] = xs[i] * window[i];
      const auto b = fft.forward_view(buffer.data());
      for (std::size_t m = 0; m < bins; ++m) power[s * bins + m] = std::norm(b[m]);
    }
  });
  std::vector<double> psd(bins, 0.0);
  for (std::size_t s = 0; s < count; ++s) {
    for (std::size_t m = 0; m < bins; ++m) psd[m] += power[s * bins + m];
  }
  // One-sided density: 2 |X|^2 dt / sum(w^2), DC and Nyquist not doubled.
  for (std::size_t m = 0; m < psd.size(); ++m) {
    const bool edge = m == 0 || (segment % 2 == 0 && m == segment / 2);
    psd[m] *= (edge ? 1.0 : 2.0) * dt_s / (w2 * double(count));
  }
  return psd;
}

double coarse_peak_frequency_hz(std::span<const double> x, double dt_s) {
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

namespace {

// Blocks of the steady-window test: whole periods, and at least this many samples so that
// each block's two-term fit averages some noise (at 1.85 Hz sampling of a 0.86 Hz wave a
// block is 8 periods, at 50 Hz one period).
constexpr std::size_t kMinBlockSamples = 16;
// A block differs from the reference only beyond kChangeSigma times its noise sd as well as
// the tolerance: white noise alone exceeds 4 sd of a complex amplitude with probability
// exp(-16) per block and channel, so noisy records do not end their window early.
constexpr double kChangeSigma = 4.0;
// A channel weaker than 10 % of the array's RMS amplitude (near a node) is judged against
// 10 % of the RMS: its relative change is meaningless as its amplitude goes to zero.
constexpr double kNodeFloor = 0.1;
// A change must last this many blocks to end the window: a reflection arriving or the
// ramp-down persists, a glitch does not.
constexpr std::size_t kPersistBlocks = 3;
// Blocks weaker than half the strongest (RMS over channels, held for kPersistBlocks blocks)
// cannot start a window: the still water before the paddle starts is steady too, but carries
// no wave.
constexpr double kStrongFraction = 0.5;
// Partial sums per block fit (see block_amplitudes).
constexpr std::size_t kLanes = 4;
// A block's 2x2 normal matrix with det below this times trace^2 is singular (in exact
// arithmetic only at Nyquist; 1e-9 is far above rounding, far below any usable fit).
constexpr double kSingularBlock = 1e-9;

// Per block and channel: the complex amplitude at the trial frequency (least squares of
// x = Re(a e^{-i omega t}) over the block), and per channel the noise sd of one block's a.
struct BlockAmplitudes {
  std::size_t blocks = 0, nch = 0, block = 0;
  std::vector<cplx> z;        // [b * nch + c]
  std::vector<double> sd;     // [c]: sqrt(E|delta a|^2) from the median residual
  std::vector<double> power;  // [b]: sum over channels of |a|^2
  const cplx* at(std::size_t b) const { return &z[b * nch]; }
};

// Nothing (std::nullopt) when a block's fit is singular: a frequency at Nyquist, where
// sin(omega t) vanishes at every sample.
std::optional<BlockAmplitudes> block_amplitudes(const ChannelViews& channels, double dt_s,
                                                double frequency_hz, std::size_t block) {
  BlockAmplitudes out;
  out.nch = channels.size();
  out.block = block;
  out.blocks = channels.front().size() / block;
  const std::size_t nch = out.nch;
  out.z.assign(out.blocks * nch, cplx(0.0, 0.0));
  out.power.assign(out.blocks, 0.0);
  std::vector<double> variance(out.blocks * nch);  // [c * blocks + b]
  const double omega = 2.0 * kPi * frequency_hz;
  const double rc = std::cos(omega * dt_s), rs = std::sin(omega * dt_s);
  std::atomic<bool> singular{false};  // a block's fit is singular (any range may see it)
  parallel_ranges(out.blocks, kMinBlocksPerThread, [&](std::size_t from, std::size_t to) {
    std::vector<double> cosine(block), sine(block);
    std::vector<double> sxc(nch), sxs(nch), sxx(nch);
    for (std::size_t b = from; b < to && !singular; ++b) {
      const std::size_t i0 = b * block;
      // cos and sin of omega t: exact at the block start, then rotated sample by sample.
      double c = std::cos(omega * double(i0) * dt_s), s = std::sin(omega * double(i0) * dt_s);
      double scc = 0.0, sss = 0.0, scs = 0.0;
      for (std::size_t j = 0; j < block; ++j) {
        cosine[j] = c, sine[j] = s;
        scc += c * c, sss += s * s, scs += c * s;
        const double cn = c * rc - s * rs;
        s = s * rc + c * rs;
        c = cn;
      }
      for (std::size_t ch = 0; ch < nch; ++ch) {
        // Four interleaved partial sums of each: one chain of additions would wait on the
        // adder's latency at every sample.
        const double* x = channels[ch].data() + i0;
        double xc[kLanes] = {}, xs[kLanes] = {}, xx[kLanes] = {};
        std::size_t j = 0;
        for (; j + kLanes <= block; j += kLanes) {
          for (std::size_t l = 0; l < kLanes; ++l) {
            xc[l] += x[j + l] * cosine[j + l];
            xs[l] += x[j + l] * sine[j + l];
            xx[l] += x[j + l] * x[j + l];
          }
        }
        for (; j < block; ++j)
          xc[0] += x[j] * cosine[j], xs[0] += x[j] * sine[j], xx[0] += x[j] * x[j];
        sxc[ch] = (xc[0] + xc[1]) + (xc[2] + xc[3]);
        sxs[ch] = (xs[0] + xs[1]) + (xs[2] + xs[3]);
        sxx[ch] = (xx[0] + xx[1]) + (xx[2] + xx[3]);
      }
      const double det = scc * sss - scs * scs;
      if (!(det > kSingularBlock * (scc + sss) * (scc + sss))) {
        singular = true;
        break;
      }
      const double trace = (scc + sss) / det;  // E|delta a|^2 per unit noise variance
      for (std::size_t ch = 0; ch < nch; ++ch) {
        // x = p cos + q sin = Re((p + i q) e^{-i omega t}).
        const double p = (sss * sxc[ch] - scs * sxs[ch]) / det;
        const double q = (scc * sxs[ch] - scs * sxc[ch]) / det;
        out.z[b * nch + ch] = {p, q};
        out.power[b] += p * p + q * q;
        const double residual = std::max(0.0, sxx[ch] - p * sxc[ch] - q * sxs[ch]);
        variance[ch * out.blocks + b] =
            residual / double(std::max<std::size_t>(1, block - 2)) * trace;
      }
    }
  });
  if (singular) return std::nullopt;
  out.sd.resize(nch);
  for (std::size_t ch = 0; ch < nch; ++ch) {
    auto first = variance.begin() + long(ch * out.blocks), last = first + long(out.blocks);
    std::nth_element(first, first + long(out.blocks / 2), last);
    out.sd[ch] = std::sqrt(*(first + long(out.blocks / 2)));
  }
  return out;
}

// The steady pattern of complex amplitudes across channels that blocks are compared with.
struct Reference {
  std::vector<cplx> r;        // [c]
  std::vector<double> scale;  // [c]: |r| floored at kNodeFloor of the RMS, for relative changes
  std::vector<double> noise;  // [c]: kChangeSigma noise sd of one block's amplitude
  double tolerance = 0.0;
  std::vector<double> limit2;  // [c]: limit(c) squared
  // The largest |aligned a - s r| still counted as steady, for a reference scaled by s.
  double limit(std::size_t c, double s = 1.0) const {
    return std::max(tolerance * s * scale[c], noise[c]);
  }
};

// (a conj(b)) and (a b) written out: std::complex's operator* checks for infinities through
// a library call, which dominated the search loops.
cplx times(cplx a, cplx b) {
  return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}

// The common phase of block z against r (the coarse frequency's error turns every channel
// alike): e^{-i theta} with theta = arg(r^H z).
cplx common_phase(const cplx* z, const std::vector<cplx>& r) {
  double re = 0.0, im = 0.0;
  for (std::size_t c = 0; c < r.size(); ++c) {
    re += r[c].real() * z[c].real() + r[c].imag() * z[c].imag();
    im += r[c].real() * z[c].imag() - r[c].imag() * z[c].real();
  }
  const double m = std::sqrt(re * re + im * im);
  return m > 0.0 ? cplx(re / m, -im / m) : cplx(1.0, 0.0);
}

Reference make_reference(const BlockAmplitudes& a, std::size_t b0, std::size_t b1,
                         double tolerance) {
  Reference ref;
  ref.r.assign(a.at(b0), a.at(b0) + a.nch);
  // Aligned to the first block, then to that median: the component-wise median of the aligned
  // blocks (a glitch or the ramp's tail in a few blocks does not move it).
  const std::size_t count = b1 - b0;
  std::vector<double> re(count * a.nch), im(count * a.nch);  // [c * count + b - b0]
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t b = b0; b < b1; ++b) {
      const cplx turn = common_phase(a.at(b), ref.r);
      for (std::size_t c = 0; c < a.nch; ++c) {
        const cplx v = times(a.at(b)[c], turn);
        re[c * count + b - b0] = v.real(), im[c * count + b - b0] = v.imag();
      }
    }
    for (std::size_t c = 0; c < a.nch; ++c) {
      const auto from = long(c * count), mid = from + long(count / 2), to = from + long(count);
      std::nth_element(re.begin() + from, re.begin() + mid, re.begin() + to);
      std::nth_element(im.begin() + from, im.begin() + mid, im.begin() + to);
      ref.r[c] = {re[std::size_t(mid)], im[std::size_t(mid)]};
    }
  }
  double ms = 0.0;
  for (const cplx& v : ref.r) ms += std::norm(v) / double(a.nch);
  const double floor = kNodeFloor * std::sqrt(ms);
  for (std::size_t c = 0; c < a.nch; ++c) {
    ref.scale.push_back(std::max(std::abs(ref.r[c]), floor));
    ref.noise.push_back(kChangeSigma * a.sd[c]);
  }
  ref.tolerance = tolerance;
  for (std::size_t c = 0; c < a.nch; ++c) ref.limit2.push_back(ref.limit(c) * ref.limit(c));
  return ref;
}

bool steady(const BlockAmplitudes& a, std::size_t b, const Reference& ref) {
  const cplx turn = common_phase(a.at(b), ref.r);
  for (std::size_t c = 0; c < a.nch; ++c) {
    if (std::norm(times(a.at(b)[c], turn) - ref.r[c]) > ref.limit2[c]) return false;
  }
  return true;
}

// The first block at or after `from` that starts kPersistBlocks unsteady blocks (fewer at the
// record's end), or a.blocks if there is none.
std::size_t first_change(const BlockAmplitudes& a, std::size_t from, const Reference& ref) {
  std::size_t run = 0;
  for (std::size_t b = from; b < a.blocks; ++b) {
    run = steady(a, b, ref) ? 0 : run + 1;
    if (run == kPersistBlocks) return b + 1 - run;
  }
  return run > 0 ? a.blocks - run : a.blocks;
}

// Why the window ends at block e: the blocks after the change compared with the reference,
// first for a common change of scale (every channel alike), then for what is left.
void classify_end(const BlockAmplitudes& a, std::size_t e, const Reference& ref, SteadyWindow& w) {
  if (e >= a.blocks) {
    w.end_reason = WindowEnd::record_end;
    return;
  }
  w.change = e * a.block;
  const std::size_t b = std::min(a.blocks, e + kPersistBlocks) - 1;  // well past the change
  const cplx turn = common_phase(a.at(b), ref.r);
  cplx num(0.0, 0.0);
  double den = 0.0;
  for (std::size_t c = 0; c < a.nch; ++c) {
    num += std::conj(ref.r[c]) * a.at(b)[c] * turn;
    den += std::norm(ref.r[c]);
  }
  const double rho = den > 0.0 ? num.real() / den : 0.0;
  w.end_reason = WindowEnd::amplitude_change;
  w.end_change = rho - 1.0;
  if (!(rho > 0.0)) return;
  double worst = 1.0;
  for (std::size_t c = 0; c < a.nch; ++c) {
    const double miss = std::abs(a.at(b)[c] * turn - rho * ref.r[c]);
    const double limit = ref.limit(c, rho);
    if (miss > worst * limit) {
      worst = miss / limit;
      w.end_reason = WindowEnd::pattern_change;
      w.end_channel = c;
      w.end_change = miss / (rho * ref.scale[c]);
    }
  }
}

}  // namespace

const char* window_end_name(WindowEnd reason) {
  switch (reason) {
    case WindowEnd::record_end:
      return "record_end";
    case WindowEnd::amplitude_change:
      return "amplitude_change";
    case WindowEnd::pattern_change:
      return "pattern_change";
    case WindowEnd::not_found:
      break;
  }
  return "not_found";
}

namespace {

// A steady stretch of blocks [begin, end) and the reference it was found against.
struct Stretch {
  std::size_t begin = 0, end = 0;
  Reference ref;
};

// The first steady stretch starting at or after block `from`: the first `need` blocks that
// are strong and steady about their own median start it, the first change ends it; then once
// more against the median of the whole stretch (its first blocks may lie on the ramp's tail, a
// few per cent below the steady level).
std::optional<Stretch> first_stretch(const BlockAmplitudes& a, std::size_t from, std::size_t need,
                                     double strong, double tolerance) {
  for (std::size_t s = from; s + need <= a.blocks; ++s) {
    std::size_t weak = s;
    while (weak < s + need && a.power[weak] >= strong) ++weak;
    if (weak < s + need) {
      s = weak;  // no start before the weak block
      continue;
    }
    Stretch st{s, 0, make_reference(a, s, s + need, tolerance)};
    bool ok = true;
    for (std::size_t b = s; b < s + need && ok; ++b) ok = steady(a, b, st.ref);
    if (!ok) continue;
    st.end = first_change(a, s, st.ref);
    Reference refined = make_reference(a, s, st.end, tolerance);
    std::size_t s1 = s;
    while (s1 < st.end && !steady(a, s1, refined)) ++s1;
    const std::size_t e1 = first_change(a, s1, refined);
    if (e1 >= s1 + need) st.begin = s1, st.end = e1, st.ref = std::move(refined);
    return st;
  }
  return std::nullopt;
}

}  // namespace

SteadyWindow find_steady_window(const ChannelViews& channels, double dt_s, double frequency_hz,
                                double tolerance, std::size_t min_periods) {
  const std::size_t n = channels.front().size();
  const double period_samples = 1.0 / (frequency_hz * dt_s);
  const double block_periods = std::ceil(double(kMinBlockSamples) / period_samples);
  const std::size_t block =
      std::max<std::size_t>(2, std::size_t(std::lround(block_periods * period_samples)));
  const std::size_t need =
      std::max<std::size_t>(1, std::size_t(std::ceil(double(min_periods) / block_periods))) + 2;
  SteadyWindow whole{0, n, false};
  whole.end_reason = WindowEnd::not_found;
  if (n / block < need) return whole;
  const auto fitted = block_amplitudes(channels, dt_s, frequency_hz, block);
  if (!fitted) return whole;
  const BlockAmplitudes& a = *fitted;
  // The strongest level held for kPersistBlocks blocks (a glitch does not set it).
  double held = 0.0;
  for (std::size_t b = 0; b + kPersistBlocks <= a.blocks; ++b) {
    held = std::max(held, *std::min_element(a.power.begin() + long(b),
                                            a.power.begin() + long(b + kPersistBlocks)));
  }
  const double strong = kStrongFraction * kStrongFraction * held;
  const auto first = first_stretch(a, 0, need, strong, tolerance);
  if (!first) return whole;
  // Drop one block at each end: the amplitude there is only just inside the tolerance.
  SteadyWindow w{(first->begin + 1) * block, (first->end - 1) * block, true};
  classify_end(a, first->end, first->ref, w);
  if (w.end_reason != WindowEnd::record_end) {
    if (const auto next = first_stretch(a, first->end, need, strong, tolerance)) {
      w.next_begin = (next->begin + 1) * block;
      w.next_end = (next->end - 1) * block;
    }
  }
  return w;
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
    std::vector<double> lag(blocks, 0.0);  // block centre minus the first block's
    std::vector<double> zr(nch * blocks, 0.0), zi(nch * blocks, 0.0);  // block sums [c][b]
    const double omega = 2.0 * kPi * f;
    const double centre0 = 0.5 * (time_s[begin] + time_s[begin + std::min(n, block) - 1]);
    parallel_ranges(blocks, kMinBlocksPerThread, [&](std::size_t from, std::size_t to) {
      std::vector<double> cosine(block), sine(block);
      for (std::size_t b = from; b < to; ++b) {
        const std::size_t i0 = b * block, i1 = std::min(n, i0 + block);
        lag[b] = 0.5 * (time_s[begin + i0] + time_s[begin + i1 - 1]) - centre0;
        // x e^{-i omega t} summed over the block.
        unit_phasors(omega, time_s.data() + begin + i0, i1 - i0, dt, cosine.data(), sine.data());
        for (std::size_t c = 0; c < nch; ++c) {
          const double* x = channels[c].data() + begin + i0;
          zr[c * blocks + b] = lane_dot(x, cosine.data(), i1 - i0);
          zi[c * blocks + b] = -lane_dot(x, sine.data(), i1 - i0);
        }
      }
    });
    auto power = [&](double delta) {
      // e^{-i 2 pi delta lag} = tr - i ts, shared by all channels (own buffers: the grid's
      // points are evaluated on several threads).
      std::vector<double> tr(blocks), ts(blocks);
      unit_phasors(2.0 * kPi * delta, lag.data(), blocks, double(block) * dt, tr.data(), ts.data());
      double p = 0.0;
      for (std::size_t c = 0; c < nch; ++c) {
        const double* ar = &zr[c * blocks];
        const double* ai = &zi[c * blocks];
        const double re = lane_dot(ar, tr.data(), blocks) + lane_dot(ai, ts.data(), blocks);
        const double im = lane_dot(ai, tr.data(), blocks) - lane_dot(ar, ts.data(), blocks);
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
    const double delta = maximise(power, -half, half, grid, kBracketBins * bin);
    f += delta;
    if (std::abs(delta) < kResolvedBins * bin) break;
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
  const double dt = (time_s[end - 1] - time_s[begin]) / double(std::max<std::size_t>(1, n - 1));
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(columns, columns);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(columns, Eigen::Index(nch));
  std::vector<double> xx(nch, 0.0), xs(nch, 0.0);
  // The design matrix a chunk at a time, column by column ([a * kPhasorReseed + j]: 1, the
  // scaled time, cos and sin of m omega t), and its products as lane sums over the chunk. The
  // chunks are spread over threads, each chunk's sums kept ([chunk * sums + ...]: the normal
  // matrix's upper triangle, then rhs [channel][column], then x.x and 1.x per channel) and
  // added up in chunk order below, so the sums are those of one pass.
  const std::size_t cols = std::size_t(columns);
  const std::size_t chunks = (n + kPhasorReseed - 1) / kPhasorReseed;
  const std::size_t triangle = cols * (cols + 1) / 2;
  const std::size_t sums = triangle + nch * cols + 2 * nch;
  std::vector<double> partial(chunks * sums);
  parallel_ranges(chunks, kMinChunksPerThread, [&](std::size_t from, std::size_t to) {
    std::vector<double> design(cols * kPhasorReseed);
    for (std::size_t k = from; k < to; ++k) {
      const std::size_t i0 = k * kPhasorReseed;
      const std::size_t len = std::min(kPhasorReseed, n - i0);
      double* out = partial.data() + k * sums;
      const double* t = time_s.data() + begin + i0;
      double* const one = design.data();
      double* const tau = one + kPhasorReseed;
      for (std::size_t j = 0; j < len; ++j) one[j] = 1.0, tau[j] = (t[j] - t_mid) / half;
      double* const c1 = tau + kPhasorReseed;
      double* const s1 = c1 + kPhasorReseed;
      unit_phasors(omega, t, len, dt, c1, s1);
      for (int m = 1; m < harmonics; ++m) {  // angle addition: cos((m+1) w t), sin((m+1) w t)
        const double* c = c1 + std::size_t(2 * (m - 1)) * kPhasorReseed;
        const double* s = c + kPhasorReseed;
        double* cn = c1 + std::size_t(2 * m) * kPhasorReseed;
        double* sn = cn + kPhasorReseed;
        for (std::size_t j = 0; j < len; ++j) {
          cn[j] = c[j] * c1[j] - s[j] * s1[j];
          sn[j] = s[j] * c1[j] + c[j] * s1[j];
        }
      }
      for (std::size_t a = 0; a < cols; ++a) {
        const double* u = design.data() + a * kPhasorReseed;
        for (std::size_t b = a; b < cols; ++b)
          *out++ = lane_dot(u, design.data() + b * kPhasorReseed, len);
      }
      for (std::size_t ch = 0; ch < nch; ++ch) {
        const double* x = channels[ch].data() + begin + i0;
        for (std::size_t a = 0; a < cols; ++a)
          *out++ = lane_dot(design.data() + a * kPhasorReseed, x, len);
      }
      for (std::size_t ch = 0; ch < nch; ++ch) {
        const double* x = channels[ch].data() + begin + i0;
        *out++ = lane_dot(x, x, len);
        *out++ = lane_dot(one, x, len);
      }
    }
  });
  for (std::size_t k = 0; k < chunks; ++k) {
    const double* in = partial.data() + k * sums;
    for (std::size_t a = 0; a < cols; ++a) {
      for (std::size_t b = a; b < cols; ++b) normal(Eigen::Index(a), Eigen::Index(b)) += *in++;
    }
    for (std::size_t ch = 0; ch < nch; ++ch) {
      for (std::size_t a = 0; a < cols; ++a) rhs(Eigen::Index(a), Eigen::Index(ch)) += *in++;
    }
    for (std::size_t ch = 0; ch < nch; ++ch) xx[ch] += *in++, xs[ch] += *in++;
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
