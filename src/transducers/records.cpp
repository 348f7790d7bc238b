#include "transducers/records.hpp"

#include <algorithm>
#include <cmath>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/yaml_fields.hpp"
#include "transducers/threads.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::transducers {
namespace {

// Sampling intervals may jitter by 1 % (logger clocks); more means a non-uniform record.
constexpr double kSamplingJitter = 0.01;
// A pressure head or elevation beyond 1 km of water is a units mistake, not a tank signal.
constexpr double kMaxHeadM = 1.0e3;
// Fraction of a channel's samples at its raw extreme above which it is flagged as clipped
// (a sinusoid spends far less than 0.5 % of its samples within one ADC count of its peak).
constexpr double kClipFraction = 0.005;
// Gauges read at most a few hundred kPa or tens of volts: larger raw numbers are garbage.
constexpr double kMaxGainPaPerVolt = 1.0e9;

}  // namespace

std::vector<ChannelCalibration> read_calibration(const std::string& path) {
  YamlMap root = YamlMap::load_file(path);
  std::vector<ChannelCalibration> out;
  for (const YamlMap& m : root.maps("channels")) {
    ChannelCalibration c;
    c.name = m.text("name");
    c.gain_pa_per_volt = m.number("gain_pa_per_volt", {-kMaxGainPaPerVolt, kMaxGainPaPerVolt});
    if (c.gain_pa_per_volt == 0.0) m.fail("gain_pa_per_volt", "expected a non-zero gain");
    c.offset_volt = m.number("offset_volt", {-1.0e3, 1.0e3});
    m.finish();
    out.push_back(c);
  }
  if (out.empty()) root.fail("channels", "expected at least one channel");
  root.finish();
  return out;
}

double volts_to_pascal(double volt, const ChannelCalibration& c) {
  return c.gain_pa_per_volt * (volt - c.offset_volt);
}

std::size_t fill_gaps(std::vector<double>& x, std::size_t max_gap_samples, const std::string& file,
                      const std::string& field) {
  const std::size_t n = x.size();
  std::size_t filled = 0;
  std::size_t i = 0;
  bool any_value = false;
  for (double v : x) any_value = any_value || !std::isnan(v);
  if (!any_value) throw InputError(file, field, "channel has no valid samples");
  while (i < n) {
    if (!std::isnan(x[i])) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < n && std::isnan(x[j])) ++j;
    const std::size_t gap = j - i;
    if (gap > max_gap_samples) {
      throw InputError(file, field + ", rows " + std::to_string(i + 1) + "-" + std::to_string(j),
                       "gap of " + std::to_string(gap) + " missing samples, at most " +
                           std::to_string(max_gap_samples) + " can be interpolated");
    }
    for (std::size_t m = i; m < j; ++m) {
      if (i == 0) {
        x[m] = x[j];
      } else if (j == n) {
        x[m] = x[i - 1];
      } else {
        const double w = double(m - i + 1) / double(gap + 1);
        x[m] = (1.0 - w) * x[i - 1] + w * x[j];
      }
    }
    filled += gap;
    i = j;
  }
  return filled;
}

std::pair<double, double> remove_linear_trend(std::vector<double>& x,
                                              const std::vector<double>& time_s) {
  const std::size_t n = x.size();
  if (n == 0) return {0.0, 0.0};
  const double t_mid = 0.5 * (time_s.front() + time_s.back());
  double sx = 0.0, st = 0.0, stt = 0.0, stx = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = time_s[i] - t_mid;
    sx += x[i];
    st += t;
    stt += t * t;
    stx += t * x[i];
  }
  const double nn = double(n);
  const double det = nn * stt - st * st;
  const double slope = det > 0.0 ? (nn * stx - st * sx) / det : 0.0;
  const double mean = (sx - slope * st) / nn;
  for (std::size_t i = 0; i < n; ++i) x[i] -= mean + slope * (time_s[i] - t_mid);
  return {mean, slope};
}

Records load_records(const wavetank::RunSpec& run, double max_gap_s) {
  if (!run.transducers)
    throw InputError(run.path, "transducers", "the run has no transducers section");
  const TransducerSpec& spec = *run.transducers;
  if (spec.kind == "elevation" && spec.units != "metre") {
    throw InputError(run.path, "transducers.units",
                     "wave staffs (kind: elevation) must be in metre, not " + spec.units);
  }
  // Empty or "nan" channel cells are gaps (interpolated or refused below); time must be
  // present, finite and strictly increasing.
  CsvOptions csv;
  csv.allow_nan = true;
  csv.increasing_column = "time_s";
  csv.threads = worker_threads();  // `--threads`, as for the channels below
  CsvTable table = read_csv(spec.file, csv);
  const std::size_t time_col = 0;
  if (table.header[time_col] != "time_s") {
    throw InputError(spec.file, "header",
                     "first column must be 'time_s', found '" + table.header[time_col] + "'");
  }
  for (std::size_t i = 0; i < table.rows(); ++i) {
    if (std::isnan(table.numeric[time_col][i])) {
      throw InputError(spec.file,
                       "line " + std::to_string(table.line_of_row(i)) + ", column 'time_s'",
                       "missing time");
    }
  }
  Records r;
  r.file = spec.file;
  for (std::size_t c = 1; c < table.header.size(); ++c) r.names.push_back(table.header[c]);
  if (r.names.size() != spec.x_m.size()) {
    throw InputError(spec.file, "header",
                     std::to_string(r.names.size()) + " channel columns but transducers.x_m in " +
                         run.path + " lists " + std::to_string(spec.x_m.size()) + " positions");
  }
  if (table.rows() < 16) throw InputError(spec.file, "rows", "expected at least 16 samples");
  r.time_s = std::move(table.numeric[time_col]);
  const std::size_t n = r.time_s.size();
  r.dt_s = (r.time_s.back() - r.time_s.front()) / double(n - 1);
  for (std::size_t i = 1; i < n; ++i) {
    const double step = r.time_s[i] - r.time_s[i - 1];
    if (std::abs(step - r.dt_s) > kSamplingJitter * r.dt_s) {
      throw InputError(spec.file,
                       "line " + std::to_string(table.line_of_row(i)) + ", column 'time_s'",
                       "non-uniform sampling: step " + std::to_string(step) + " s, expected " +
                           std::to_string(r.dt_s) + " s");
    }
  }
  std::vector<ChannelCalibration> calibration;
  if (spec.units == "volt") calibration = read_calibration(spec.calibration);
  const double rho_g = run.water_density_kg_m3 * waves::kGravity_m_per_s2;
  const std::size_t max_gap = std::max<std::size_t>(1, std::size_t(max_gap_s / r.dt_s));
  // The channels (columns after time) each on their own, spread over threads.
  const std::size_t nch = table.header.size() - 1;
  std::vector<std::size_t> clipped(nch), filled(nch);
  std::vector<std::pair<double, double>> trend(nch);
  r.head_m.resize(nch);
  parallel_ranges(nch, 1, [&](std::size_t from, std::size_t to) {
    for (std::size_t col = from; col < to; ++col) {
      const std::size_t c = col + 1;  // the CSV column
      const std::string& name = table.header[c];
      std::vector<double>& x = r.head_m[col];
      x = std::move(table.numeric[c]);
      // Clipping: count samples at the raw extremes before any scaling.
      double lo = INFINITY, hi = -INFINITY;
      std::size_t gaps = 0;
      for (double v : x) {
        if (std::isnan(v)) {
          ++gaps;
        } else {
          lo = std::min(lo, v), hi = std::max(hi, v);
        }
      }
      std::size_t at_extreme = 0;
      for (double v : x) at_extreme += (v == lo || v == hi) ? 1 : 0;
      clipped[col] = hi > lo && double(at_extreme) > kClipFraction * double(n) ? at_extreme : 0;
      double scale = 1.0, offset = 0.0;
      if (spec.units == "volt") {
        auto it = std::find_if(calibration.begin(), calibration.end(),
                               [&](const ChannelCalibration& k) { return k.name == name; });
        if (it == calibration.end()) {
          throw InputError(spec.calibration, "channels",
                           "no calibration for channel '" + name + "' of " + spec.file);
        }
        scale = it->gain_pa_per_volt / rho_g;
        offset = it->offset_volt;
      } else if (spec.units == "pascal") {
        scale = 1.0 / rho_g;
      }
      for (std::size_t i = 0; i < n; ++i) {
        if (std::isnan(x[i])) continue;
        x[i] = scale * (x[i] - offset);
        if (!(std::abs(x[i]) <= kMaxHeadM)) {
          throw InputError(
              spec.file, "line " + std::to_string(table.line_of_row(i)) + ", column '" + name + "'",
              "value is " + std::to_string(x[i]) +
                  " m of water after calibration, "
                  "beyond " +
                  std::to_string(kMaxHeadM) + " m: wrong units?");
        }
      }
      // Without gaps there is nothing to fill (and n >= 16 valid samples).
      filled[col] = gaps > 0 ? fill_gaps(x, max_gap, spec.file, "column '" + name + "'") : 0;
      trend[col] = remove_linear_trend(x, r.time_s);
    }
  });
  for (std::size_t col = 0; col < nch; ++col) {
    if (filled[col] > 0) {
      r.warnings.push_back("channel " + r.names[col] + ": " + std::to_string(filled[col]) +
                           " missing samples interpolated");
    }
    r.mean_m.push_back(trend[col].first);
    r.drift_m_per_s.push_back(trend[col].second);
    r.clipped.push_back(clipped[col]);
  }
  return r;
}

}  // namespace wavetank::transducers
