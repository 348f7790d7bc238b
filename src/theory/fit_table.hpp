#pragma once
// The `wavetank fit` table: CSV columns by header name (DESIGN.md): amplitude_m or
// wave_height_m (A = H/2), wavelength_m or wave_number_rad_per_m, floe_diameter_m,
// thickness_m, optional group and name (text: a `wavetank sweep` table has both). Also the JSON
// form of a LineFit (contract keys).

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

#include "theory/regression.hpp"

namespace wavetank::theory {

struct FitTable {
  std::vector<RaftingObservation> rows;
  std::vector<std::string> groups;  // empty strings when the table has no group column
  std::vector<std::size_t> lines;   // file line of each row, for messages
  std::string path;
  bool has_groups = false;
};

/// Reads and validates the table; throws InputError naming file, line and column.
/// `csv_threads`: the threads its CSV parse may use (CsvOptions::threads; 0: the parse's
/// default). The table is the same for any count.
FitTable read_fit_table(const std::string& path, std::size_t csv_threads = 0);

/// JSON with the contract keys: n, slope, slope_ci95, intercept, intercept_ci95, r2,
/// f_statistic, f_critical_99, kc_over_kr, kc_over_kr_ci95 (+ a few extra keys).
nlohmann::json to_json(const LineFit& fit);

/// The full `fit` result: overall fit plus `groups` keyed by name when groups are given.
nlohmann::json fit_table_json(const FitTable& table);

}  // namespace wavetank::theory
