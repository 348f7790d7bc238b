#include "video/analysis.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>
#include <utility>

#include "core/error.hpp"
#include "core/periods.hpp"

namespace wavetank::video {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Running-mean half width for finding the plateau edge and crossing: 1 cm, a fifth of a floe,
// enough to calm per-column noise without moving a transition tens of cm long.
constexpr double kSmoothHalfWidthM = 0.01;
// The plateau is where the smoothed profile stays within 10 % of the plateau value.
constexpr double kPlateauFraction = 0.9;
// Columns this close to the plateau edge belong to the transition's shoulder, not the plateau.
constexpr double kPlateauTrimM = 0.02;
// A plateau needs at least this many columns for a median and an sd.
constexpr int kMinPlateauColumns = 5;
// The plateau's first estimate: the median of the 10 % of columns nearest the barrier.
constexpr double kBarrierSideFraction = 0.1;
// Plateau passes: each re-estimates the level from the previous plateau's median (the first
// estimate may include a barrier-side dip and sit low).
constexpr int kPlateauPasses = 3;
// A drop below the plateau must last 1 cm (a fifth of a floe) to end it, not one noisy column.
constexpr double kEdgeRunM = 0.01;
// Robust "largest" thickness: the 90th percentile, so a few noisy columns do not set it.
constexpr double kReferenceQuantile = 0.9;
// Hysteresis of the mean-crossing frequency estimate, in signal standard deviations.
constexpr double kCrossingHysteresis = 0.3;
// Boundary outliers: residuals beyond 4 robust sigmas (MAD x 1.4826, the Gaussian factor).
constexpr double kOutlierSigmas = 4.0;
constexpr double kMadToSigma = 1.4826;
// A rafted zone needs a plateau clearly thicker than one floe.
constexpr double kMinRaftedLayers = 1.5;

double quantile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return kNaN;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

std::vector<double> smooth(const std::vector<double>& h, int half) {
  std::vector<double> out(h.size(), kNaN);
  const int n = static_cast<int>(h.size());
  for (int j = 0; j < n; ++j) {
    double s = 0;
    int c = 0;
    for (int k = std::max(0, j - half); k <= std::min(n - 1, j + half); ++k) {
      if (std::isfinite(h[k])) {
        s += h[k];
        ++c;
      }
    }
    if (c > 0 && std::isfinite(h[j])) out[j] = s / c;
  }
  return out;
}

struct Line {
  double slope = 0, intercept = 0, slope_se = 0, t_mean = 0;
  std::size_t n = 0;
  double at(double t) const { return intercept + slope * (t - t_mean); }
};

// Ordinary least squares x = intercept + slope (t - mean t), with the slope's standard error.
Line line_fit(const std::vector<double>& t, const std::vector<double>& x) {
  Line l;
  l.n = t.size();
  const double n = static_cast<double>(t.size());
  l.t_mean = std::accumulate(t.begin(), t.end(), 0.0) / n;
  const double xm = std::accumulate(x.begin(), x.end(), 0.0) / n;
  double stt = 0, stx = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    stt += (t[i] - l.t_mean) * (t[i] - l.t_mean);
    stx += (t[i] - l.t_mean) * (x[i] - xm);
  }
  l.slope = stt > 0 ? stx / stt : 0.0;
  l.intercept = xm;
  double sse = 0;
  for (std::size_t i = 0; i < t.size(); ++i) sse += std::pow(x[i] - l.at(t[i]), 2);
  l.slope_se = n > 2 && stt > 0 ? std::sqrt(sse / (n - 2) / stt) : 0.0;
  return l;
}

}  // namespace

ProfileFeatures profile_features(const std::vector<double>& x, const std::vector<double>& h,
                                 double d, double c0) {
  ProfileFeatures f;
  const int n = static_cast<int>(h.size());
  if (n < 2) return f;
  const double dx = std::abs(x[1] - x[0]);
  const int half = std::max(1, static_cast<int>(std::lround(kSmoothHalfWidthM / dx)));
  const auto hs = smooth(h, half);
  // The rafted zone lies against the barrier (the last columns): start from its median there.
  const int side = std::max(kMinPlateauColumns, static_cast<int>(kBarrierSideFraction * n));
  double ref = quantile(std::vector<double>(h.end() - std::min(side, n), h.end()), 0.5);
  if (!std::isfinite(ref)) ref = quantile(hs, kReferenceQuantile);
  if (!std::isfinite(ref)) return f;
  const int run_needed = std::max(1, static_cast<int>(std::lround(kEdgeRunM / dx)));
  const int trim = static_cast<int>(std::lround(kPlateauTrimM / dx));
  int edge = -1;  // first column (going upwave) of a sustained drop below the plateau
  for (int pass = 0; pass < kPlateauPasses; ++pass) {
    // The pile's downwave end: the wave pulls the pile off the barrier and back every period,
    // so the last centimetres can be a thinner, intermittent wedge (the orbital gap, 2 A coth kh
    // wide; docs/video.md). Such a barrier-side dip is skipped, not taken for the plateau's edge:
    // the plateau ends at the first column, from the barrier, that reaches the plateau level.
    int last = -1;
    for (int j = n - 1; j >= 0 && last < 0; --j) {
      if (std::isfinite(hs[j]) && hs[j] >= kPlateauFraction * ref) last = j;
    }
    if (last < 0) return f;
    const bool dip = last < n - 1 && std::any_of(hs.begin() + last + 1, hs.end(),
                                                 [](double v) { return std::isfinite(v); });
    edge = -1;
    int run = 0, run_start = -1;
    for (int j = last; j >= 0; --j) {
      if (!std::isfinite(hs[j])) continue;
      if (hs[j] < kPlateauFraction * ref) {
        if (run == 0) run_start = j;
        if (++run >= run_needed) {
          edge = run_start;
          break;
        }
      } else {
        run = 0;
      }
    }
    // Trim the shoulders: the upwave transition's, and the dip's when there is one.
    auto collect = [&](int from, int to) {
      std::vector<double> v;
      for (int j = from; j <= to; ++j) {
        if (std::isfinite(h[j])) v.push_back(h[j]);
      }
      return std::pair{v, std::pair{from, to}};
    };
    auto [plateau, range] = collect(edge + 1 + trim, dip ? last - trim : last);
    if (static_cast<int>(plateau.size()) < kMinPlateauColumns) {
      std::tie(plateau, range) = collect(edge + 1, last);
    }
    if (plateau.empty()) return f;
    f.plateau_first = range.first;
    f.plateau_last = range.second;
    f.plateau_thickness_m = quantile(plateau, 0.5);
    const double mean = std::accumulate(plateau.begin(), plateau.end(), 0.0) / plateau.size();
    double ss = 0;
    for (double v : plateau) ss += (v - mean) * (v - mean);
    f.plateau_sd_m = plateau.size() > 1 ? std::sqrt(ss / (plateau.size() - 1)) : 0.0;
    ref = f.plateau_thickness_m;
  }
  if (!(f.plateau_thickness_m > kMinRaftedLayers * d)) return f;  // no rafted zone: no boundary
  const double level = 0.5 * (f.plateau_thickness_m + c0 * d);
  int prev = -1;
  for (int j = std::min(n - 1, std::max(edge + 1, 0)); j >= 0; --j) {
    if (!std::isfinite(hs[j])) continue;
    if (hs[j] < level && prev >= 0 && hs[prev] >= level) {
      const double frac = (hs[prev] - level) / (hs[prev] - hs[j]);
      f.x0_m = x[prev] + frac * (x[j] - x[prev]);
      break;
    }
    if (hs[j] >= level) prev = j;
  }
  return f;
}

std::optional<double> crossing_frequency_hz(const std::vector<double>& t,
                                            const std::vector<double>& v) {
  std::vector<double> tt, vv;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (std::isfinite(v[i])) {
      tt.push_back(t[i]);
      vv.push_back(v[i]);
    }
  }
  if (vv.size() < 8) return std::nullopt;
  // Remove a linear trend (the pile drifts and grows slowly) before counting crossings.
  const double n = static_cast<double>(vv.size());
  const double tm = std::accumulate(tt.begin(), tt.end(), 0.0) / n;
  const double vm = std::accumulate(vv.begin(), vv.end(), 0.0) / n;
  double stt = 0, stv = 0;
  for (std::size_t i = 0; i < vv.size(); ++i) {
    stt += (tt[i] - tm) * (tt[i] - tm);
    stv += (tt[i] - tm) * (vv[i] - vm);
  }
  const double slope = stt > 0 ? stv / stt : 0.0;
  double ss = 0;
  for (std::size_t i = 0; i < vv.size(); ++i) {
    vv[i] -= vm + slope * (tt[i] - tm);
    ss += vv[i] * vv[i];
  }
  const double sd = std::sqrt(ss / n);
  if (!(sd > 0)) return std::nullopt;
  const double band = kCrossingHysteresis * sd;
  int state = 0;
  std::vector<double> up;  // times of upward crossings
  for (std::size_t i = 0; i < vv.size(); ++i) {
    if (vv[i] > band && state <= 0) {
      if (state < 0) {
        // Interpolate the zero crossing between the previous sample and this one.
        const double f = i > 0 && vv[i] != vv[i - 1] ? -vv[i - 1] / (vv[i] - vv[i - 1]) : 0.0;
        up.push_back(i > 0 ? tt[i - 1] + std::clamp(f, 0.0, 1.0) * (tt[i] - tt[i - 1]) : tt[i]);
      }
      state = 1;
    } else if (vv[i] < -band) {
      state = -1;
    }
  }
  if (up.size() < 3) return std::nullopt;
  return (up.size() - 1.0) / (up.back() - up.front());
}

Analysis analyse(const std::vector<FrameColumns>& frames, const AnalysisInputs& in) {
  Analysis a;
  const std::size_t columns = in.x_m.size();
  if (frames.empty())
    throw NumericalError("no frames to analyse", "the time window holds no frame");
  std::size_t ice = 0;
  std::vector<double> t, heave;
  for (const auto& f : frames) {
    double s = 0;
    int c = 0;
    for (std::size_t j = 0; j < columns; ++j) {
      if (std::isfinite(f.top_z_m[j])) {
        s += f.top_z_m[j];
        ++c;
      }
    }
    ice += c;
    t.push_back(f.t_s);
    heave.push_back(c > 0 ? s / c : kNaN);
  }
  a.ice_column_fraction = static_cast<double>(ice) / (frames.size() * columns);
  if (ice == 0) {
    throw NumericalError("no ice found in any frame",
                         std::to_string(frames.size()) + " frames x " + std::to_string(columns) +
                             " columns searched; no column showed a floe against the air/water "
                             "background");
  }
  {
    std::vector<double> hv;
    for (double v : heave) {
      if (std::isfinite(v)) hv.push_back(v);
    }
    const double q_hi = quantile(hv, 0.95), q_lo = quantile(hv, 0.05);
    a.heave_amplitude_m = 0.5 * (q_hi - q_lo);
  }
  if (in.frequency_hz && *in.frequency_hz > 0) {
    a.frequency_hz = *in.frequency_hz;
    a.frequency_source = "given";
  } else if (auto f = crossing_frequency_hz(t, heave)) {
    a.frequency_hz = *f;
    a.frequency_source = "heave";
  } else {
    a.frequency_source = "none";
    a.warnings.push_back(
        "wave frequency unknown and not visible in the heave: averaging over "
        "the whole record instead of whole wave periods");
  }
  // Whole periods measured from the first frame's sampling interval (core/periods.hpp: synth
  // run's truth averages its profile over the same frames).
  std::vector<std::pair<std::size_t, std::size_t>> windows = whole_periods(t, a.frequency_hz);
  if (windows.empty()) {
    if (a.frequency_hz > 0) {
      a.warnings.push_back("record shorter than one wave period: averaging over all frames");
    }
    windows.emplace_back(0, frames.size());
  }
  for (const auto& [b, e] : windows) {
    PeriodResult p;
    p.t_s = 0.5 * (t[b] + t[e - 1]);
    p.profile_m.assign(columns, kNaN);
    for (std::size_t j = 0; j < columns; ++j) {
      double s = 0;
      int c = 0;
      for (std::size_t i = b; i < e; ++i) {
        const double h = static_cast<double>(frames[i].top_z_m[j]) - frames[i].bottom_z_m[j];
        if (std::isfinite(h)) {
          s += h;
          ++c;
        }
      }
      if (c > 0) p.profile_m[j] = s / c;
    }
    const auto feat = profile_features(in.x_m, p.profile_m, in.floe_thickness_m, in.concentration);
    p.plateau_thickness_m = feat.plateau_last >= 0 ? feat.plateau_thickness_m : kNaN;
    p.x0_m = feat.x0_m;
    a.periods.push_back(std::move(p));
  }
  // Equilibrium thickness: mean over periods of the plateau median.
  std::vector<double> hp;
  for (const auto& p : a.periods) {
    if (std::isfinite(p.plateau_thickness_m)) hp.push_back(p.plateau_thickness_m);
  }
  if (hp.empty()) {
    throw NumericalError("no plateau of ice found",
                         "ice was seen in " + std::to_string(a.ice_column_fraction * 100) +
                             " % of column samples but never as a pile");
  }
  const double mean = std::accumulate(hp.begin(), hp.end(), 0.0) / hp.size();
  double ss = 0;
  for (double v : hp) ss += (v - mean) * (v - mean);
  a.equilibrium_thickness_m = mean;
  a.equilibrium_thickness_se_m = hp.size() > 1 ? std::sqrt(ss / (hp.size() - 1) / hp.size()) : kNaN;
  // Reported profile: the last few periods.
  a.profile_m.assign(columns, kNaN);
  const std::size_t from = first_profile_period(a.periods.size());
  a.profile_t_from_s = t[windows[from].first];
  a.profile_t_to_s = t[windows.back().second - 1];
  for (std::size_t j = 0; j < columns; ++j) {
    double s = 0;
    int c = 0;
    for (std::size_t k = from; k < a.periods.size(); ++k) {
      if (std::isfinite(a.periods[k].profile_m[j])) {
        s += a.periods[k].profile_m[j];
        ++c;
      }
    }
    if (c > 0) a.profile_m[j] = s / c;
  }
  const auto feat = profile_features(in.x_m, a.profile_m, in.floe_thickness_m, in.concentration);
  a.equilibrium_thickness_sd_m = feat.plateau_sd_m;
  if (feat.plateau_last >= feat.plateau_first && feat.plateau_last >= 0) {
    a.plateau_x_min_m = in.x_m[feat.plateau_first];
    a.plateau_x_max_m = in.x_m[feat.plateau_last];
  }
  if (!(a.equilibrium_thickness_m > kMinRaftedLayers * in.floe_thickness_m)) {
    a.warnings.push_back("no rafted zone: the plateau is not clearly thicker than one floe");
  }
  // Boundary speed: least-squares slope of x0(t) with a Student-t 95 % interval.
  std::vector<double> bt, bx;
  for (const auto& p : a.periods) {
    if (p.x0_m) {
      bt.push_back(p.t_s);
      bx.push_back(*p.x0_m);
    }
  }
  if (bt.size() >= 3) {
    auto fit = line_fit(bt, bx);
    // One refit without periods whose x0 is off the line by more than kOutlierSigmas robust
    // sigmas (1.4826 MAD): a drifting floe at the toe can fake one period's crossing.
    std::vector<double> res;
    for (std::size_t i = 0; i < bt.size(); ++i) res.push_back(std::abs(bx[i] - fit.at(bt[i])));
    const double sigma = kMadToSigma * quantile(res, 0.5);
    std::vector<double> kt, kx;
    for (std::size_t i = 0; i < bt.size(); ++i) {
      if (!(res[i] > kOutlierSigmas * sigma)) {
        kt.push_back(bt[i]);
        kx.push_back(bx[i]);
      }
    }
    if (kt.size() >= 3 && kt.size() < bt.size()) {
      fit = line_fit(kt, kx);
      a.warnings.push_back(std::to_string(bt.size() - kt.size()) +
                           " period(s) left out of the boundary regression as outliers");
    }
    const double half = gsl_cdf_tdist_Pinv(0.975, fit.n - 2.0) * fit.slope_se;
    a.boundary_speed_m_per_s = fit.slope;
    a.boundary_speed_ci95_m_per_s = std::array<double, 2>{fit.slope - half, fit.slope + half};
    a.boundary_periods_used = static_cast<int>(fit.n);
  } else {
    a.warnings.push_back("boundary found in fewer than 3 wave periods: no boundary speed");
  }
  return a;
}

}  // namespace wavetank::video
