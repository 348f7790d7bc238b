#include "transducers/static_calibration.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "transducers/threads.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::transducers {
namespace {

// The PX439 is specified to 0.08 % BFSL; a channel 0.5 % off a straight line is faulty.
constexpr double kBadLinearityPercent = 0.5;
// Gains of one sensor model agree to a few %; 10 % off the median is a wrong sensor or wiring.
constexpr double kBadGainFraction = 0.10;
// A hold needs a few samples for a mean.
constexpr std::size_t kMinSamplesPerLevel = 3;

double parse_double(const std::string& s, const std::string& what) {
  double v = 0.0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v)) {
    throw InputError("", "--levels", "'" + s + "' is not a number (" + what + ")");
  }
  return v;
}

}  // namespace

std::vector<CalibrationLevel> parse_levels(const std::string& text) {
  std::vector<CalibrationLevel> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto colon = item.find(':'), eq = item.find('=');
    if (colon == std::string::npos || eq == std::string::npos || eq < colon) {
      throw InputError("", "--levels", "expected T0:T1=HEAD_M, got '" + item + "'");
    }
    CalibrationLevel l;
    l.t0_s = parse_double(item.substr(0, colon), "start time");
    l.t1_s = parse_double(item.substr(colon + 1, eq - colon - 1), "end time");
    l.head_m = parse_double(item.substr(eq + 1), "head");
    if (!(l.t1_s > l.t0_s)) throw InputError("", "--levels", "'" + item + "': T1 must exceed T0");
    if (!(l.head_m >= 0.0)) throw InputError("", "--levels", "'" + item + "': head must be >= 0");
    out.push_back(l);
  }
  if (out.size() < 2) throw InputError("", "--levels", "expected at least 2 levels");
  return out;
}

StaticCalibration calibrate_static(const std::string& csv_path,
                                   const std::vector<CalibrationLevel>& levels,
                                   double water_density_kg_m3) {
  CsvOptions options;
  options.increasing_column = "time_s";
  options.required_columns = {"time_s"};
  options.threads = worker_threads();  // `--threads`
  const CsvTable table = read_csv(csv_path, options);
  const auto& t = table.column("time_s");
  const double rho_g = water_density_kg_m3 * waves::kGravity_m_per_s2;
  double p_min = INFINITY, p_max = -INFINITY;
  for (const auto& l : levels)
    p_min = std::min(p_min, rho_g * l.head_m), p_max = std::max(p_max, rho_g * l.head_m);
  if (!(p_max > p_min)) throw InputError("", "--levels", "levels must span more than one head");
  StaticCalibration out;
  for (std::size_t c = 0; c < table.header.size(); ++c) {
    if (table.header[c] == "time_s") continue;
    const auto& v = table.numeric[c];
    StaticChannelFit fit;
    fit.name = table.header[c];
    for (const auto& l : levels) {
      double sum = 0.0;
      std::size_t count = 0;
      for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] >= l.t0_s && t[i] <= l.t1_s) sum += v[i], ++count;
      }
      if (count < kMinSamplesPerLevel) {
        throw InputError(csv_path, "--levels",
                         "level " + std::to_string(l.t0_s) + ":" + std::to_string(l.t1_s) +
                             " s holds " + std::to_string(count) + " samples, expected at least " +
                             std::to_string(kMinSamplesPerLevel));
      }
      fit.mean_volt.push_back(sum / double(count));
    }
    // Least squares V = a + b p over the levels.
    const double n = double(levels.size());
    double sp = 0, sv = 0, spp = 0, spv = 0;
    for (std::size_t i = 0; i < levels.size(); ++i) {
      const double p = rho_g * levels[i].head_m, vi = fit.mean_volt[i];
      sp += p, sv += vi, spp += p * p, spv += p * vi;
    }
    const double sxx = spp - sp * sp / n;
    const double b = (spv - sp * sv / n) / sxx;
    const double a = (sv - b * sp) / n;
    if (!(std::abs(b) > 0.0) || !std::isfinite(b)) {
      throw NumericalError("channel " + fit.name + " does not respond to the water level",
                           "slope " + std::to_string(b) + " V/Pa");
    }
    fit.gain_pa_per_volt = 1.0 / b;
    fit.offset_volt = a;
    double ss = 0.0;
    for (std::size_t i = 0; i < levels.size(); ++i) {
      const double r =
          (fit.mean_volt[i] - (a + b * rho_g * levels[i].head_m)) * fit.gain_pa_per_volt;
      ss += r * r;
      fit.linearity_residual_pa = std::max(fit.linearity_residual_pa, std::abs(r));
    }
    fit.linearity_percent_span = 100.0 * fit.linearity_residual_pa / (p_max - p_min);
    if (levels.size() > 2) {
      // sd(b) = s / sqrt(Sxx) in V/Pa with s in V; gain = 1/b so sd(gain) = gain^2 sd(b).
      const double s_volt = std::sqrt(ss / (n - 2.0)) / std::abs(fit.gain_pa_per_volt);
      fit.gain_sd_pa_per_volt =
          fit.gain_pa_per_volt * fit.gain_pa_per_volt * s_volt / std::sqrt(sxx);
    }
    out.channels.push_back(fit);
  }
  if (out.channels.empty())
    throw InputError(csv_path, "header", "no channel columns besides time_s");
  std::vector<double> gains;
  for (const auto& f : out.channels) gains.push_back(std::abs(f.gain_pa_per_volt));
  std::nth_element(gains.begin(), gains.begin() + long(gains.size() / 2), gains.end());
  const double median = gains[gains.size() / 2];
  for (auto& f : out.channels) {
    if (f.linearity_percent_span > kBadLinearityPercent) {
      f.bad = true;
      out.warnings.push_back("channel " + f.name + ": linearity residual " +
                             std::to_string(f.linearity_percent_span) +
                             " % of span (> 0.5 %): check the sensor");
    }
    if (std::abs(std::abs(f.gain_pa_per_volt) - median) > kBadGainFraction * median) {
      f.bad = true;
      out.warnings.push_back("channel " + f.name + ": gain " + std::to_string(f.gain_pa_per_volt) +
                             " Pa/V is more than 10 % from the median " + std::to_string(median));
    }
  }
  return out;
}

std::string calibration_yaml(const StaticCalibration& c, const std::string& source) {
  std::ostringstream y;
  y.precision(10);
  y << "# written by wavetank calibrate transducers from " << source << "\n"
    << "# V = offset_volt + p / gain_pa_per_volt, least squares over the static levels\n"
    << "channels:\n";
  for (const auto& f : c.channels) {
    y << "  - {name: " << f.name << ", gain_pa_per_volt: " << f.gain_pa_per_volt
      << ", offset_volt: " << f.offset_volt << "}  # linearity " << f.linearity_percent_span
      << " % of span" << (f.bad ? ", BAD" : "") << "\n";
  }
  return y.str();
}

}  // namespace wavetank::transducers
