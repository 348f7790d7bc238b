#include "transducers/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <span>
#include <sstream>
#include <utility>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/gnuplot.hpp"
#include "transducers/array_fit.hpp"
#include "transducers/records.hpp"
#include "transducers/spectral.hpp"
#include "transducers/statistics.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::transducers {
namespace {

using cplx = std::complex<double>;
using nlohmann::json;
using waves::kGravity_m_per_s2;
using waves::kPi;

// A record whose every channel moves by less than 0.1 micrometre RMS carries no wave: far
// below any pressure sensor's resolution (PX439: about 0.2 mm of water).
constexpr double kFlatRmsM = 1e-7;
// A channel with less than 1 % of the strongest channel's RMS is dead and left out of fits.
constexpr double kDeadChannelFraction = 0.01;
// Depth of the tank is read off a gauge to about 1 mm: enters the dispersion k's uncertainty.
constexpr double kWaterDepthSdM = 0.001;
// Miche breaking limit H / lambda = 0.142 tanh(kh).
constexpr double kMicheCoefficient = 0.142;
// Ursell number H lambda^2 / h^3 beyond which Stokes/linear theory fails (Hedges 1995).
constexpr double kUrsellLinearLimit = 26.0;
// k_array and k_dispersion disagreeing by more than 3 % is worth a warning (issue 3).
constexpr double kKDisagreement = 0.03;
// k_array and the dispersion k within 3 combined sigma are one k, measured twice.
constexpr double kConsistentSigma = 3.0;
// Channels with SNR below 20 dB are flagged: the accuracy targets assume at least that.
constexpr double kLowSnrDb = 20.0;
// A channel whose surface amplitude misfits the array model by more than 5 sigma and 5 %.
constexpr double kChannelMisfitSigma = 5.0;
constexpr double kChannelMisfitRelative = 0.05;
// Second harmonic above 10 % of the fundamental: linear theory is stretched.
constexpr double kHarmonicRatio = 0.1;
// Separation is ill-conditioned near spacing = n lambda / 2: |sin(k dx)| below this.
constexpr double kMinSinKdx = 0.2;
// Condition number of the incident/reflected normal matrix above which the split is weak.
constexpr double kMaxCondition = 1e3;
// A channel response factor below this carries almost no wave.
constexpr double kMinUsefulResponse = 0.05;
// Spectral density in the top 10 % of the band above 1 % of the peak hints at aliasing.
constexpr double kAliasBandFraction = 0.1;
constexpr double kAliasPowerFraction = 0.01;
// Decimation of records for the plot: at most this many points per channel.
constexpr std::size_t kPlotPoints = 4000;

std::string fmt(double v, int precision = 4) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

double dk_dh(double k, double h) {
  const double kh = k * h;
  if (kh > 20.0) return 0.0;  // deep water: k does not depend on h
  const double sech2 = 1.0 / (std::cosh(kh) * std::cosh(kh));
  return -k * k * sech2 / (std::tanh(kh) + kh * sech2);
}

void draw_plot(const std::string& path, const Records& rec, std::size_t begin, std::size_t end,
               double f0, const std::vector<std::string>& names) {
  std::ostringstream records, spectrum;
  const std::size_t n = rec.samples();
  const std::size_t stride = std::max<std::size_t>(1, n / kPlotPoints);
  for (std::size_t i = 0; i < n; i += stride) {
    records << rec.time_s[i];
    for (const auto& x : rec.head_m) records << ' ' << x[i];
    records << '\n';
  }
  std::size_t segment = 1;
  while (segment * 2 <= std::min<std::size_t>(end - begin, 16384)) segment *= 2;
  const std::span<const double> window(rec.head_m[0].data() + begin, end - begin);
  auto psd = welch_psd(window, rec.dt_s, segment);
  for (std::size_t m = 1; m < psd.size(); ++m) {
    const double f = bin_frequency_hz(m, segment, rec.dt_s);
    if (f > 6.0 * f0) break;
    spectrum << f << ' ' << std::max(psd[m], 1e-30) << '\n';
  }
  std::ostringstream gp;
  gp << "set multiplot layout 2,1\n"
     << "set title 'transducer records (surface-equivalent head) and steady window'\n"
     << "set xlabel 'time (s)'\nset ylabel 'head (m)'\nset key outside right\n"
     << "set object 1 rect from " << rec.time_s[begin] << ", graph 0 to " << rec.time_s[end - 1]
     << ", graph 1 fc rgb '#dde8ff' fs solid 0.5 behind\n"
     << "plot ";
  for (std::size_t c = 0; c < rec.channels(); ++c) {
    gp << (c ? ", " : "") << "'records.dat' using 1:" << c + 2 << " with lines title '"
       << gnuplot_quote(names[c]) << "' noenhanced";
  }
  gp << "\nunset object 1\nset title 'Welch spectrum of " << gnuplot_quote(names[0])
     << " in the window, f0 = " << fmt(f0, 6) << " Hz' noenhanced\n"
     << "set xlabel 'frequency (Hz)'\nset ylabel 'PSD (m^2/Hz)'\nset logscale y\n"
     << "plot 'spectrum.dat' using 1:2 with lines title 'PSD'\nunset multiplot\n";
  render_png(gp.str(), {{"records.dat", records.str()}, {"spectrum.dat", spectrum.str()}}, path);
}

// Steps 6 and 8 at one channel: the surface elevation of the window's first
// fft_friendly_length samples (a fast FFT size, at most a few samples shorter: statistics
// need no whole number of periods) and its statistics.
struct SurfaceStatistics {
  WaveStatistics st;
  double cutoff_hz = 0.0;
};

SurfaceStatistics surface_statistics(const Records& rec, const TransducerSpec& spec, bool pressure,
                                     double h, std::size_t c, const SteadyWindow& window,
                                     const CutoffPolicy& policy) {
  const std::size_t len = fft_friendly_length(window.end - window.begin);
  const std::span<const double> segment(rec.head_m[c].data() + window.begin, len);
  SurfaceStatistics out;
  out.cutoff_hz = policy.max_frequency_hz;
  if (pressure) {
    // The statistics' spectrum is the reconstruction's: no second transform.
    const auto recon = pressure_to_elevation(segment, rec.dt_s, h, spec.depth_m[c], policy);
    out.cutoff_hz = recon.cutoff_hz;
    out.st = wave_statistics(recon.elevation_m, recon.spectrum, rec.dt_s, out.cutoff_hz);
  } else {
    out.st = wave_statistics(segment, rec.dt_s, out.cutoff_hz);
  }
  return out;
}

// Aliasing hint: power near Nyquist in channel c's window spectrum.
bool power_near_nyquist(const Records& rec, std::size_t c, const SteadyWindow& window) {
  const std::span<const double> win(rec.head_m[c].data() + window.begin, window.end - window.begin);
  std::size_t seg = 1;
  while (seg * 2 <= std::min<std::size_t>(win.size(), 4096)) seg *= 2;
  auto psd = welch_psd(win, rec.dt_s, seg);
  const double peak = *std::max_element(psd.begin() + 1, psd.end());
  const std::size_t top_from = std::size_t(double(psd.size()) * (1.0 - kAliasBandFraction));
  const double top = *std::max_element(psd.begin() + long(top_from), psd.end());
  return top > kAliasPowerFraction * peak;
}

// The channel (of `channels`, in order) whose response factor at k is largest, the first of
// equals: the statistics' channel.
std::size_t best_placed(const std::vector<std::size_t>& channels, const TransducerSpec& spec,
                        bool pressure, double h, double k) {
  const auto response = [&](std::size_t c) {
    return pressure ? waves::pressure_response(k, h, spec.depth_m[c]) : 1.0;
  };
  std::size_t best = channels.front();
  for (std::size_t c : channels) {
    if (response(c) > response(best)) best = c;
  }
  return best;
}

}  // namespace

json analyze_run(const RunSpec& run, const WavesOptions& options) {
  if (!run.transducers)
    throw InputError(run.path, "transducers", "the run has no transducers section");
  if (options.harmonics < 1) throw InputError("", "--harmonics", "expected at least 1");
  const TransducerSpec& spec = *run.transducers;
  const bool pressure = spec.kind == "pressure";
  const double h = run.water_depth_m;
  Records rec = load_records(run, options.max_gap_s);
  std::vector<std::string> warnings = rec.warnings;
  const std::size_t nch = rec.channels();
  const std::size_t n = rec.samples();

  // Step 1 (rest): flat and dead channels.
  std::vector<double> rms(nch, 0.0);
  for (std::size_t c = 0; c < nch; ++c) {
    double s = 0.0;
    for (double v : rec.head_m[c]) s += v * v;
    rms[c] = std::sqrt(s / double(n));
  }
  const std::size_t loudest = std::size_t(std::max_element(rms.begin(), rms.end()) - rms.begin());
  if (!(rms[loudest] > kFlatRmsM)) {
    throw NumericalError("flat signal: no wave in the transducer records",
                         rec.file + ": largest channel RMS " + fmt(rms[loudest]) +
                             " m after removing "
                             "mean and drift (needs > " +
                             fmt(kFlatRmsM) + " m)");
  }
  std::vector<bool> live(nch, true);
  for (std::size_t c = 0; c < nch; ++c) {
    if (rms[c] < kDeadChannelFraction * rms[loudest]) {
      live[c] = false;
      warnings.push_back("channel " + rec.names[c] + " is flat (RMS " + fmt(rms[c]) +
                         " m): left out of the fits");
    }
    if (rec.clipped[c] > 0) {
      warnings.push_back("channel " + rec.names[c] + " looks clipped: " +
                         std::to_string(rec.clipped[c]) + " samples at its extreme values");
    }
  }

  // Step 2: steady window (and a coarse frequency to size it).
  const double f_coarse = coarse_peak_frequency_hz(rec.head_m[loudest], rec.dt_s);
  SteadyWindow window;
  std::string window_source = "steady_envelope";
  json window_end = nullptr;  // why the automatic window ends (null for a given window)
  auto user_window = options.window_s ? options.window_s : spec.window_s;
  if (user_window) {
    window_source = options.window_s ? "option" : "run_file";
    const auto [t0, t1] = *user_window;
    if (!(t0 >= rec.time_s.front() - 0.5 * rec.dt_s && t1 <= rec.time_s.back() + 0.5 * rec.dt_s &&
          t1 > t0)) {
      throw InputError(options.window_s ? "" : run.path,
                       options.window_s ? "--window" : "transducers.window_s",
                       "window [" + fmt(t0) + ", " + fmt(t1) + "] s is not inside the record [" +
                           fmt(rec.time_s.front()) + ", " + fmt(rec.time_s.back()) + "] s");
    }
    window.begin = std::size_t(std::ceil((t0 - rec.time_s.front()) / rec.dt_s - 1e-9));
    window.end =
        std::min(n, std::size_t(std::floor((t1 - rec.time_s.front()) / rec.dt_s + 1e-9)) + 1);
  } else {
    ChannelViews live_channels;
    std::vector<std::size_t> live_index;
    for (std::size_t c = 0; c < nch; ++c) {
      if (live[c]) live_channels.emplace_back(rec.head_m[c]), live_index.push_back(c);
    }
    window = find_steady_window(live_channels, rec.dt_s, f_coarse, options.steady_tolerance,
                                std::size_t(options.min_steady_periods));
    window_end = window_end_name(window.end_reason);
    if (window.end_reason == WindowEnd::pattern_change) {
      warnings.push_back("steady window ends before " + fmt(rec.time_s[window.change]) +
                         " s: the wave pattern across the channels changed there (channel " +
                         rec.names[live_index[window.end_channel]] + " by " +
                         fmt(100 * window.end_change, 3) + " %; a reflection arriving?)");
    }
    if (window.next_end > window.next_begin) {
      const double t0 = rec.time_s[window.next_begin], t1 = rec.time_s[window.next_end - 1];
      warnings.push_back("the record is steady again from " + fmt(t0) + " to " + fmt(t1) +
                         " s with a different wave (" + window_end_name(window.end_reason) +
                         " at " + fmt(rec.time_s[window.change]) +
                         " s): only the first steady stretch is analysed, --window " + fmt(t0) +
                         ":" + fmt(t1) + " analyses that one");
    }
    if (!window.found) {
      window_source = "whole_record";
      warnings.push_back("no steady wave envelope for " +
                         std::to_string(options.min_steady_periods) +
                         " periods: the whole record was analysed");
    }
  }
  if (double(window.end - window.begin) * rec.dt_s * f_coarse < 2.0) {
    throw NumericalError("analysis window shorter than two wave periods",
                         "window " + std::to_string(window.end - window.begin) +
                             " samples, coarse f " + fmt(f_coarse) + " Hz");
  }

  // Step 3: frequency, refined on the window, which is then cut to whole periods.
  ChannelViews fit_channels, all_channels;
  for (std::size_t c = 0; c < nch; ++c) {
    all_channels.emplace_back(rec.head_m[c]);
    if (live[c]) fit_channels.emplace_back(rec.head_m[c]);
  }
  double f0 = refine_frequency_hz(fit_channels, rec.time_s, window.begin, window.end, f_coarse);
  window = trim_to_periods(window, rec.dt_s, f0);
  const double nyquist = 0.5 / rec.dt_s;
  if (!(f0 > 0.0 && f0 < nyquist)) {
    throw NumericalError("frequency refinement left the band", "f0 = " + fmt(f0) + " Hz");
  }

  // Step 4: complex amplitudes at f0, 2 f0, ...
  const int harmonics = std::max(1, std::min(options.harmonics, int(std::ceil(nyquist / f0)) - 1));
  if (harmonics < options.harmonics) {
    warnings.push_back("harmonics above Nyquist (" + fmt(nyquist) +
                       " Hz) not fitted: aliasing possible");
  }
  const std::vector<HarmonicFit> fits =
      fit_harmonics(all_channels, rec.time_s, window.begin, window.end, f0, harmonics);

  // Step 5: dispersion.
  const double omega = 2.0 * kPi * f0;
  const double k_disp = waves::wave_number(omega, h);
  const double k_deep = waves::wave_number_deep(omega);
  const double k_shallow = waves::wave_number_shallow(omega, h);
  const std::size_t nwin = window.end - window.begin;
  double eta_sum = 0.0;  // summed per-sample SNR for the Cramer-Rao frequency bound
  for (std::size_t c = 0; c < nch; ++c) {
    if (live[c] && fits[c].residual_variance > 0.0) {
      eta_sum += 0.5 * std::norm(fits[c].amplitude[0]) / fits[c].residual_variance;
    }
  }
  const double nn = double(nwin);
  const double f_sd =
      eta_sum > 0.0 ? std::sqrt(12.0 / (eta_sum * nn * (nn * nn - 1.0))) / (2.0 * kPi * rec.dt_s)
                    : 0.0;
  const double k_disp_sd = std::hypot(f_sd * 2.0 * kPi / waves::group_speed(k_disp, h),
                                      dk_dh(k_disp, h) * kWaterDepthSdM);

  // Step 7: array fit.
  ArraySetup setup;
  setup.water_depth_m = h;
  setup.pressure = pressure;
  std::vector<std::size_t> setup_channel;
  for (std::size_t c = 0; c < nch; ++c) {
    if (!live[c]) continue;
    setup.channels.push_back(
        {spec.x_m[c], spec.depth_m[c], fits[c].amplitude[0], fits[c].variance[0]});
    setup_channel.push_back(c);
  }
  const std::size_t nfit = setup.channels.size();
  double x_min = INFINITY, x_max = -INFINITY;
  for (const auto& ch : setup.channels)
    x_min = std::min(x_min, ch.x_m), x_max = std::max(x_max, ch.x_m);
  const bool distinct_positions = x_max > x_min;
  json k_array = nullptr, k_residual = nullptr;
  double k_best = k_disp, k_best_sd = k_disp_sd;
  std::string k_source = "dispersion";
  std::optional<SeparationFit> separation;
  double amplitude_sd = 0.0;
  if (nfit >= 3 && distinct_positions && options.fit_array_k) {
    ArrayFit af = fit_wave_number(setup, k_disp, options.k_search);
    k_array = af.best.k_rad_per_m;
    json scan_k = af.scan_k, scan_chi2 = af.scan_chi2;
    k_residual = {{"chi2", af.best.chi2},
                  {"dof", af.dof},
                  {"reduced_chi2", af.reduced_chi2},
                  {"k_array_sd_rad_per_m", af.k_sd_rad_per_m},
                  {"condition", af.best.condition},
                  {"scan_k_rad_per_m", scan_k},
                  {"scan_chi2", scan_chi2}};
    const double rel_sd = af.k_sd_rad_per_m / af.best.k_rad_per_m;
    if (std::abs(af.best.k_rad_per_m - k_disp) > kKDisagreement * k_disp) {
      warnings.push_back("k_array " + fmt(af.best.k_rad_per_m) + " differs from the dispersion k " +
                         fmt(k_disp) + " by more than 3 %");
    }
    const double k_edge = 0.999 * options.k_search * k_disp;
    if (rel_sd <= options.max_array_k_relative_sd &&
        std::abs(af.best.k_rad_per_m - k_disp) < k_edge) {
      const double z =
          std::abs(af.best.k_rad_per_m - k_disp) / std::hypot(af.k_sd_rad_per_m, k_disp_sd);
      if (z <= kConsistentSigma && k_disp_sd > 0.0) {
        // Two consistent measurements of one k: the inverse-variance mean.
        const double wa = 1.0 / (af.k_sd_rad_per_m * af.k_sd_rad_per_m);
        const double wd = 1.0 / (k_disp_sd * k_disp_sd);
        k_best = (wa * af.best.k_rad_per_m + wd * k_disp) / (wa + wd);
        k_best_sd = 1.0 / std::sqrt(wa + wd);
        k_source = "combined";
      } else {
        k_best = af.best.k_rad_per_m;
        k_best_sd = af.k_sd_rad_per_m;
        k_source = "array";
        separation = af.best;
        amplitude_sd = af.amplitude_sd_m;
        warnings.push_back("k_array differs from the dispersion k by " + fmt(z, 3) +
                           " sigma: the array k is used (current, depth error or nonlinearity?)");
      }
    } else {
      warnings.push_back("k_array is poorly determined (1-sigma " + fmt(100 * rel_sd, 3) +
                         " %): the dispersion k is used");
    }
  } else if (nfit >= 3 && distinct_positions) {
    warnings.push_back("array k fit switched off: k from dispersion");
  } else if (nfit >= 2 && distinct_positions) {
    warnings.push_back(
        "fewer than 3 channels: k from dispersion, reflection from 2 sensors (Goda & Suzuki)");
  } else {
    warnings.push_back(
        "single channel (or one position): k from dispersion, reflection not separable");
  }
  if (!separation && nfit >= 2 && distinct_positions) {
    separation = separate(setup, k_best);
    amplitude_sd = separation->incident_sd_m;
  }
  double amplitude = 0.0;
  json reflected = nullptr, kr = nullptr;
  if (separation) {
    if (!std::isfinite(std::abs(separation->incident))) {
      throw NumericalError(
          "incident/reflected separation is singular",
          "k = " + fmt(k_best) + " rad/m, condition " + fmt(separation->condition));
    }
    amplitude = std::abs(separation->incident);
    reflected = std::abs(separation->reflected);
    kr = std::abs(separation->reflected) / amplitude;
    if (separation->condition > kMaxCondition) {
      warnings.push_back("incident/reflected split ill-conditioned (condition " +
                         fmt(separation->condition, 3) +
                         "): spacing near a multiple of half a wavelength?");
    }
    if (!std::isfinite(amplitude_sd)) amplitude_sd = 0.0;
    if (k_source !=
        "array") {  // at fixed k: scale by the misfit, add k's uncertainty via |incident|(k)
      const int dof = int(2 * nfit) - 4;
      const double scale = dof > 0 ? std::max(1.0, separation->chi2 / dof) : 1.0;
      const double dk = 1e-4 * k_best;
      const double da = (std::abs(separate(setup, k_best + dk).incident) -
                         std::abs(separate(setup, k_best - dk).incident)) /
                        (2 * dk);
      amplitude_sd = std::hypot(amplitude_sd * std::sqrt(scale), da * k_best_sd);
    }
  } else {
    const std::size_t c = setup_channel.front();
    const double r = channel_response(setup, 0, k_best);
    amplitude = std::abs(fits[c].amplitude[0]) / r;
    amplitude_sd = std::sqrt(0.5 * fits[c].variance[0]) / r;
  }
  // Spacing checks (for sensors in x order).
  {
    std::vector<double> xs;
    for (const auto& ch : setup.channels) xs.push_back(ch.x_m);
    std::sort(xs.begin(), xs.end());
    bool aliased = false;
    for (std::size_t i = 1; i < xs.size(); ++i)
      aliased = aliased || k_best * (xs[i] - xs[i - 1]) > kPi;
    if (aliased) {
      warnings.push_back(
          "sensor spacing exceeds half a wavelength (k dx > pi): phase-difference methods "
          "would alias; the least-squares fit is unaffected");
    }
    if (nfit == 2 && distinct_positions &&
        std::abs(std::sin(k_best * (xs[1] - xs[0]))) < kMinSinKdx) {
      warnings.push_back(
          "2-sensor spacing near a multiple of half a wavelength: reflection split unreliable");
    }
  }

  // Per-channel output.
  json channels = json::array();
  std::vector<double> response(nch, 1.0);
  double misfit_max = 0.0;
  for (std::size_t c = 0; c < nch; ++c) {
    response[c] = pressure ? waves::pressure_response(k_best, h, spec.depth_m[c]) : 1.0;
    const cplx a = fits[c].amplitude[0];
    const double snr = fits[c].residual_variance > 0.0
                           ? 10.0 * std::log10(0.5 * std::norm(a) / fits[c].residual_variance)
                           : INFINITY;
    json ch = {{"name", rec.names[c]},
               {"x_m", spec.x_m[c]},
               {"depth_m", spec.depth_m[c]},
               {"amplitude_m", std::abs(a) / response[c]},
               {"measured_amplitude_m", std::abs(a)},
               {"phase_rad", std::arg(a)},
               {"response_factor", response[c]},
               {"snr_db", std::isfinite(snr) ? json(snr) : json(nullptr)},
               {"mean_m", rec.mean_m[c]},
               {"drift_m_per_s", rec.drift_m_per_s[c]},
               {"used", bool(live[c])}};
    if (live[c] && std::isfinite(snr) && snr < kLowSnrDb) {
      warnings.push_back("channel " + rec.names[c] + ": low SNR " + fmt(snr, 3) + " dB");
    }
    if (live[c] && response[c] < kMinUsefulResponse) {
      warnings.push_back("channel " + rec.names[c] + ": response factor " + fmt(response[c], 3) +
                         ", the pressure carries almost no wave");
    }
    if (separation && live[c]) {
      const double phase = k_best * (spec.x_m[c] - separation->x_ref_m);
      const cplx model = response[c] * (separation->incident * std::polar(1.0, phase) +
                                        separation->reflected * std::polar(1.0, -phase));
      const double miss = std::abs(a - model);
      const double sigma = std::sqrt(fits[c].variance[0]);
      ch["misfit_m"] = miss / response[c];
      misfit_max = std::max(misfit_max, miss / response[c] / amplitude);
      if (nfit >= 3 && miss > kChannelMisfitSigma * sigma &&
          miss > kChannelMisfitRelative * std::abs(model)) {
        warnings.push_back("channel " + rec.names[c] + " disagrees with the array fit by " +
                           fmt(100 * miss / std::abs(model), 3) + " %");
      }
    }
    if (pressure) ch["mean_depth_m"] = rec.mean_m[c];
    channels.push_back(ch);
  }

  // Harmonics (as measured at the sensors, not amplified).
  json harm = json::array();
  for (int m = 2; m <= harmonics; ++m) {
    json amps = json::array();
    double ratio_sum = 0.0;
    int used = 0;
    for (std::size_t c = 0; c < nch; ++c) {
      amps.push_back(std::abs(fits[c].amplitude[m - 1]));
      if (live[c]) {
        ratio_sum += std::abs(fits[c].amplitude[m - 1]) / std::abs(fits[c].amplitude[0]);
        ++used;
      }
    }
    const double ratio = ratio_sum / std::max(1, used);
    harm.push_back({{"order", m},
                    {"frequency_hz", m * f0},
                    {"measured_amplitude_m", amps},
                    {"ratio_to_fundamental", ratio}});
    if (m == 2 && ratio > kHarmonicRatio) {
      warnings.push_back("second harmonic at " + fmt(100 * ratio, 3) +
                         " % of the fundamental: nonlinear wave");
    }
  }

  // Steps 6 and 8: surface elevation at the best-placed channel and its statistics. (Not
  // overlapped with the harmonic fit: run concurrently, both ran slower than one after the
  // other, on the 2-core VM they were measured on.)
  const std::size_t stat_c = best_placed(setup_channel, spec, pressure, h, k_best);
  CutoffPolicy policy;
  policy.response_floor = options.response_floor;
  policy.max_frequency_hz = std::min(nyquist, options.cutoff_harmonics * f0);
  const SurfaceStatistics surface_at =
      surface_statistics(rec, spec, pressure, h, stat_c, window, policy);
  const WaveStatistics& st = surface_at.st;
  const double cutoff_hz = surface_at.cutoff_hz;
  if (pressure && cutoff_hz < 1.5 * f0) {
    warnings.push_back("pressure-to-surface cutoff " + fmt(cutoff_hz) +
                       " Hz keeps little beyond f0: the response floor limits the statistics");
  }
  json statistics = {{"channel", rec.names[stat_c]},
                     {"x_m", spec.x_m[stat_c]},
                     {"waves", st.waves},
                     {"h_mean_m", st.h_mean_m},
                     {"h_rms_m", st.h_rms_m},
                     {"h_one_third_m", st.h_one_third_m},
                     {"h_max_m", st.h_max_m},
                     {"t_z_s", st.t_z_s},
                     {"hm0_m", st.hm0_m},
                     {"tp_s", st.tp_s},
                     {"tm01_s", st.tm01_s},
                     {"tm02_s", st.tm02_s},
                     {"high_frequency_cutoff_hz", cutoff_hz},
                     {"response_floor", pressure ? json(options.response_floor) : json(nullptr)}};
  if (power_near_nyquist(rec, loudest, window)) {
    warnings.push_back("spectral power near Nyquist (" + fmt(nyquist) + " Hz): possible aliasing");
  }

  // Step 9: quality flags on the wave itself.
  const double wavelength = 2.0 * kPi / k_best;
  const double height = 2.0 * amplitude;
  const double miche = kMicheCoefficient * std::tanh(k_best * h);
  if (height / wavelength > miche) {
    warnings.push_back("wave steeper than the Miche breaking limit: H/lambda " +
                       fmt(height / wavelength, 3) + " > 0.142 tanh kh = " + fmt(miche, 3));
  }
  const double ursell = std::isfinite(h) ? height * wavelength * wavelength / (h * h * h) : 0.0;
  if (ursell > kUrsellLinearLimit) {
    warnings.push_back("Ursell number " + fmt(ursell, 3) +
                       " > 26: beyond linear (Stokes) validity");
  }

  json out;
  out["frequency_hz"] = f0;
  out["period_s"] = 1.0 / f0;
  out["wave_number_rad_per_m"] = k_best;
  out["wave_number_source"] = k_source;
  out["wave_number_dispersion_rad_per_m"] = k_disp;
  out["wave_number_deep_rad_per_m"] = k_deep;
  out["wave_number_shallow_rad_per_m"] = k_shallow;
  out["wave_number_array_rad_per_m"] = k_array;
  out["wavelength_m"] = wavelength;
  out["water_depth_m"] = h;
  out["kh"] = k_best * h;
  out["amplitude_m"] = amplitude;
  out["wave_height_m"] = height;
  out["reflected_amplitude_m"] = reflected;
  out["reflection_coefficient"] = kr;
  out["steepness_ak"] = amplitude * k_best;
  out["ursell_number"] = ursell;
  out["frequency_uncertainty_hz"] = f_sd;
  out["wave_number_uncertainty_rad_per_m"] = k_best_sd;
  out["amplitude_uncertainty_m"] = amplitude_sd;
  out["window_s"] = {rec.time_s[window.begin], rec.time_s[window.end - 1] + rec.dt_s};
  out["window_periods"] = double(nwin) * rec.dt_s * f0;
  out["window_source"] = window_source;
  out["window_end_reason"] = window_end;
  out["sample_interval_s"] = rec.dt_s;
  out["channels"] = channels;
  out["harmonics"] = harm;
  out["statistics"] = statistics;
  out["k_residual"] = k_residual;
  out["warnings"] = warnings;
  if (!options.plot_path.empty())
    draw_plot(options.plot_path, rec, window.begin, window.end, f0, rec.names);
  return out;
}

}  // namespace wavetank::transducers
