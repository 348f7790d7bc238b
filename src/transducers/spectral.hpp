#pragma once
// Steps 2-4 of `wavetank waves`: spectra (FFTW), the steady window, the frequency refined
// far below one bin, and per-channel complex amplitudes at f0 and its harmonics.
// Complex amplitude convention: x(t) = Re(a e^{-i omega t}) = |a| cos(omega t - arg a).

#include <fftw3.h>

#include <complex>
#include <cstddef>
#include <span>
#include <vector>

namespace wavetank::transducers {

/// Read-only views of channel records (no copies of long records).
using ChannelViews = std::vector<std::span<const double>>;

/// A real-to-complex FFT of one size: the FFTW plans are made once (FFTW_ESTIMATE: no timing
/// runs; the forward plan in the constructor, the inverse on the first inverse()) and reused
/// for every transform of that size. Not thread-safe (FFTW's planner is not).
class RealFft {
 public:
  explicit RealFft(std::size_t n);
  ~RealFft();
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;

  std::size_t size() const { return n_; }
  /// Bins 0..n/2 of sum_j x_j e^{-2 pi i j m / n} (unnormalised, FFTW's convention).
  std::vector<std::complex<double>> forward(const double* x);
  /// The same bins without a copy: a view of the transform's own buffer, valid until its next
  /// transform (loops over many segments then allocate nothing a segment).
  std::span<const std::complex<double>> forward_view(const double* x);
  /// The real signal of a one-sided spectrum of n/2 + 1 bins, divided by n (so
  /// inverse(forward(x)) == x). Imaginary parts of DC and Nyquist are ignored (Hermitian).
  std::vector<double> inverse(const std::vector<std::complex<double>>& bins);

 private:
  std::size_t n_;
  double* real_;
  fftw_complex* spec_;
  fftw_plan forward_plan_;
  fftw_plan inverse_plan_ = nullptr;
};

/// The largest n' <= n whose prime factors are all 2, 3, 5 or 7 (FFTW is fastest there;
/// a large prime n would need Rader's algorithm, several times slower).
std::size_t fft_friendly_length(std::size_t n);

/// Frequency (Hz) of bin m for n samples at spacing dt: m / (n dt).
double bin_frequency_hz(std::size_t m, std::size_t n, double dt_s);

/// Welch power spectral density (one-sided, units^2/Hz) with Hann segments of `segment`
/// samples and 50 % overlap. Returns n/2+1 values on the grid bin_frequency_hz(m, segment).
std::vector<double> welch_psd(std::span<const double> x, double dt_s, std::size_t segment);

/// Coarse peak frequency of x: Welch peak (excluding DC) refined by a parabola through the
/// log-power of the peak bin and its neighbours.
double coarse_peak_frequency_hz(std::span<const double> x, double dt_s);

/// Samples between exact sincos seeds in unit_phasors: the rotation's rounding grows by a few
/// ulp a step, so the phase error stays below 1e-12 rad between seeds.
inline constexpr std::size_t kPhasorReseed = 1024;

/// cos(omega t_i) and sin(omega t_i) for the n near-uniform times t_i = time_s[i] (spacing
/// about dt_s): one exact sincos every kPhasorReseed samples, in between the previous value
/// turned by e^{i omega dt_s}, and a sample's offset from the uniform grid added to first
/// order where it is below 1e-8 rad (its square is below rounding), else an exact sincos.
/// Error about (|omega t| + 4 kPhasorReseed) 2^-53, against sincos's 0.5 |omega t| 2^-53.
void unit_phasors(double omega, const double* time_s, std::size_t n, double dt_s, double* cosine,
                  double* sine);

/// Why an automatic steady window ends where it does.
enum class WindowEnd {
  record_end,        // steady up to the record's last block
  amplitude_change,  // every channel changed alike: the paddle's ramp-down, a new stroke
  pattern_change,    // the channels changed relative to each other: a reflection arriving
  not_found,         // no steady part long enough: the whole record (found = false)
};

/// The JSON name of a WindowEnd ("record_end", "amplitude_change", ...).
const char* window_end_name(WindowEnd reason);

struct SteadyWindow {
  std::size_t begin = 0;  // first sample
  std::size_t end = 0;    // one past the last sample
  bool found = true;      // false: no steady part long enough, a fallback was used
  WindowEnd end_reason = WindowEnd::record_end;
  // After a change: the first sample of the block where it was seen.
  std::size_t change = 0;
  // pattern_change: the channel (index into the views) that moved most.
  std::size_t end_channel = 0;
  // amplitude_change: the relative change of the common scale; pattern_change: that channel's
  // relative change beyond it.
  double end_change = 0.0;
  // After a change: the next steady stretch [next_begin, next_end) (a different wave field
  // held for min_periods or more), not analysed; both 0 if there is none.
  std::size_t next_begin = 0, next_end = 0;
};

/// The first steady stretch of the record. Each block of whole periods (one period, or more
/// for at least 16 samples) gets a complex amplitude per channel (two-term least squares at
/// frequency_hz). A block is steady when, after removing its common phase (the coarse
/// frequency's error turns all channels alike), every channel's amplitude lies within
/// `tolerance` (relative; channels below 10 % of the array RMS count as 10 %) and 4 noise sd
/// of a reference pattern. The window starts at the first min_periods (+2) strong blocks
/// (above half the strongest level) that are steady about their own median and ends where 3
/// blocks in a row are not; the reference is then refined to the median of the whole stretch
/// and the ends found again. So the paddle's ramp-up, the ramp-down and a later change of the
/// standing pattern across the channels (a reflection arriving) all end it, even when,
/// averaged over the channels, the envelope hardly changes. One block is dropped at each end.
/// After a change, the next steady stretch (found the same way) is reported too.
SteadyWindow find_steady_window(const ChannelViews& channels, double dt_s, double frequency_hz,
                                double tolerance, std::size_t min_periods);

/// Shortens [begin, end) from its end to a whole number of periods of frequency_hz.
SteadyWindow trim_to_periods(SteadyWindow w, double dt_s, double frequency_hz);

/// The frequency maximising the summed periodogram of all channels over samples
/// [begin, end), found from `initial_hz` (within about one bin) by iterated block
/// demodulation and a GSL Brent maximiser; converged to a relative 1e-12.
double refine_frequency_hz(const ChannelViews& channels, const std::vector<double>& time_s,
                           std::size_t begin, std::size_t end, double initial_hz);

struct HarmonicFit {
  std::vector<std::complex<double>> amplitude;  // [m-1]: complex amplitude at m f0
  std::vector<double> variance;                 // [m-1]: var(Re a) + var(Im a)
  double residual_variance = 0.0;               // per sample, after the fit
  double signal_variance = 0.0;                 // per sample, before the fit
};

/// Least-squares fit over samples [begin, end) of x = c0 + c1 tau + sum_m Re(a_m e^{-i m omega t}),
/// m = 1..harmonics, with its covariance, for every channel in one pass over the samples (the
/// basis is generated on the fly: no samples x columns matrix is stored).
std::vector<HarmonicFit> fit_harmonics(const ChannelViews& channels,
                                       const std::vector<double>& time_s, std::size_t begin,
                                       std::size_t end, double frequency_hz, int harmonics);

}  // namespace wavetank::transducers
