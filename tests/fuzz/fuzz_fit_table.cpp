// libFuzzer target: the `wavetank fit` table (theory/fit_table.hpp): read_fit_table on the
// input written to a scratch file, then fit_table_json. Expected outcomes: a fit, InputError
// or NumericalError. On success the result must be finite where the contract promises a
// number (never a silent NaN: DESIGN.md), and n must equal the rows read.

#include <cmath>
#include <cstdlib>

#include "core/error.hpp"
#include "fuzz_support.hpp"
#include "theory/fit_table.hpp"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

void check_finite(const nlohmann::json& fit, const char* key) {
  check(fit.contains(key) && fit[key].is_number() && std::isfinite(fit[key].get<double>()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const wavetank::fuzz::ScratchDir dir;
  const std::string path = dir.write("table.csv", wavetank::fuzz::as_text(data, size));
  try {
    const auto table = wavetank::theory::read_fit_table(path);
    check(table.rows.size() >= 3 && table.groups.size() == table.rows.size());
    const nlohmann::json fit = wavetank::theory::fit_table_json(table);
    check(fit["n"].get<std::size_t>() == table.rows.size());
    // From finite positive inputs the least-squares line is finite (or the reader must
    // have refused the table): slope, intercept and the fixed-slope intercept.
    check_finite(fit, "slope");
    check_finite(fit, "intercept");
    check_finite(fit, "fixed_slope_intercept");
    (void)fit.dump();
  } catch (const wavetank::InputError& e) {
    check(!e.file().empty() || e.field() == "regression");
  } catch (const wavetank::NumericalError&) {
  }
  return 0;
}
