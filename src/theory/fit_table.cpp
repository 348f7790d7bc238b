#include "theory/fit_table.hpp"

#include <cmath>
#include <map>

#include "core/csv.hpp"
#include "core/error.hpp"

namespace wavetank::theory {
namespace {

constexpr double kTwoPi = 6.283185307179586;

const std::vector<double>& either(const CsvTable& t, const char* a, const char* b) {
  if (t.has(a)) return t.column(a);
  if (t.has(b)) return t.column(b);
  throw InputError(t.path, std::string("column '") + a + "' or '" + b + "'", "missing column");
}

void require_positive(const CsvTable& t, const std::vector<double>& values,
                      const std::string& name) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!(values[i] > 0.0)) {
      throw InputError(t.path,
                       "line " + std::to_string(t.line_of_row(i)) + ", column '" + name + "'",
                       "expected a positive value");
    }
  }
}

std::string present(const CsvTable& t, const char* a, const char* b) { return t.has(a) ? a : b; }

}  // namespace

FitTable read_fit_table(const std::string& path, std::size_t csv_threads) {
  CsvOptions options;
  options.text_columns = {"group", "name"};  // name: the case names of a `wavetank sweep` table
  options.threads = csv_threads;
  CsvTable t = read_csv(path, options);
  const auto& amplitude = either(t, "amplitude_m", "wave_height_m");
  const auto& wave = either(t, "wavelength_m", "wave_number_rad_per_m");
  const auto& diameter = t.column("floe_diameter_m");
  const auto& thickness = t.column("thickness_m");
  require_positive(t, amplitude, present(t, "amplitude_m", "wave_height_m"));
  require_positive(t, wave, present(t, "wavelength_m", "wave_number_rad_per_m"));
  require_positive(t, diameter, "floe_diameter_m");
  require_positive(t, thickness, "thickness_m");
  const bool height = !t.has("amplitude_m");
  const bool wavelength = t.has("wavelength_m");
  FitTable table;
  table.path = path;
  table.has_groups = t.has("group");
  for (std::size_t i = 0; i < t.rows(); ++i) {
    RaftingObservation r;
    r.amplitude_m = height ? 0.5 * amplitude[i] : amplitude[i];
    r.wave_number_rad_per_m = wavelength ? kTwoPi / wave[i] : wave[i];
    r.floe_diameter_m = diameter[i];
    r.thickness_m = thickness[i];
    // The regression variables must be finite: positive finite inputs can still overflow
    // (k h = 1e200 * 1e200) or underflow to zero, and would give a silent NaN fit.
    const double x = std::log10(r.amplitude_m * r.wave_number_rad_per_m * r.wave_number_rad_per_m *
                                r.floe_diameter_m);
    const double y = std::log10(r.wave_number_rad_per_m * r.thickness_m);
    if (!std::isfinite(x) || !std::isfinite(y)) {
      throw InputError(path, "line " + std::to_string(t.line_of_row(i)),
                       "log10(S D') or log10(k h) is not finite: the values overflow or underflow "
                       "double precision (check the units)");
    }
    table.rows.push_back(r);
    table.lines.push_back(t.line_of_row(i));
    table.groups.push_back(table.has_groups ? t.text_column("group")[i] : "");
  }
  if (table.rows.size() < 3) {
    throw InputError(
        path, "rows",
        "the regression needs at least 3 rows, got " + std::to_string(table.rows.size()));
  }
  return table;
}

nlohmann::json to_json(const LineFit& f) {
  return {
      {"n", f.n},
      {"slope", f.slope},
      {"slope_ci95", f.slope_ci95},
      {"slope_se", f.slope_se},
      {"intercept", f.intercept},
      {"intercept_ci95", f.intercept_ci95},
      {"intercept_se", f.intercept_se},
      {"r2", f.r2},
      {"f_statistic", f.f_statistic},
      {"f_critical_99", f.f_critical_99},
      {"f_significant_99", f.f_statistic > f.f_critical_99},
      {"residual_sd", f.residual_sd},
      {"fixed_slope", f.fixed_slope},
      {"fixed_slope_intercept", f.fixed_intercept},
      {"fixed_slope_intercept_ci95", f.fixed_intercept_ci95},
      {"kc_over_kr", f.kc_over_kr},
      {"kc_over_kr_ci95", f.kc_over_kr_ci95},
  };
}

nlohmann::json fit_table_json(const FitTable& table) {
  std::vector<double> x, y;
  regression_variables(table.rows, x, y);
  nlohmann::json out;
  try {
    out = to_json(fit_line(x, y));
  } catch (const InputError& e) {
    throw InputError(table.path, e.field(), e.problem());  // name the table, not just the fit
  }
  out["x_definition"] = "log10(S D') = log10(A k^2 D)";
  out["y_definition"] = "log10(h') = log10(k h)";
  out["warnings"] = nlohmann::json::array();
  if (!table.has_groups) return out;
  std::map<std::string, std::vector<RaftingObservation>> by_group;
  for (std::size_t i = 0; i < table.rows.size(); ++i)
    by_group[table.groups[i]].push_back(table.rows[i]);
  nlohmann::json groups = nlohmann::json::object();
  for (const auto& [name, rows] : by_group) {
    if (rows.size() < 3) {
      groups[name] = {{"n", rows.size()}, {"error", "fewer than 3 rows: no regression"}};
      out["warnings"].push_back("group '" + name + "' has " + std::to_string(rows.size()) +
                                " rows, fewer than the 3 a regression needs");
      continue;
    }
    regression_variables(rows, x, y);
    try {
      groups[name] = to_json(fit_line(x, y));
    } catch (const InputError& e) {
      groups[name] = {{"n", rows.size()}, {"error", e.problem()}};
      out["warnings"].push_back("group '" + name + "': " + e.problem());
    }
  }
  out["groups"] = groups;
  return out;
}

}  // namespace wavetank::theory
