// libFuzzer target: the `wavetank fit` table (theory/fit_table.hpp): read_fit_table on the
// input written to a scratch file, then fit_table_json. Expected outcomes: a fit, InputError
// or NumericalError. On success the result must be finite where the contract promises a
// number (never a silent NaN: DESIGN.md), n must equal the rows read, and the result must
// be writable the way `fit --json` writes it (write_json_atomic).

#include <gsl/gsl_errno.h>

#include <cmath>
#include <cstdlib>

#include "core/error.hpp"
#include "core/output.hpp"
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
  // As apps/main.cpp: GSL reports failures by status/NaN instead of abort().
  static const bool gsl_quiet = [] {
    gsl_set_error_handler_off();
    return true;
  }();
  (void)gsl_quiet;
  const std::string path = dir.write("table.csv", wavetank::fuzz::as_text(data, size));
  try {
    const auto table = wavetank::theory::read_fit_table(path);
    check(table.rows.size() >= 3 && table.groups.size() == table.rows.size());
    const nlohmann::json fit = wavetank::theory::fit_table_json(table);
    check(fit["n"].get<std::size_t>() == table.rows.size());
    // From finite positive inputs the least-squares line is finite (or the reader must
    // have refused the table): slope, intercept and the fixed-slope intercept.
    const bool finite = std::isfinite(fit["slope"].get<double>());
    // Known bug 4: k h or A k^2 D overflowing double gives a silent NaN slope
    // (src/theory/fit_table.cpp:49).
    if (finite || wavetank::fuzz::kKnownBugsFatal) {
      check_finite(fit, "slope");
      check_finite(fit, "intercept");
      check_finite(fit, "fixed_slope_intercept");
    }
    // Known bug 5: F(1, n - 2) at 0.99 does not converge in GSL for many n >= 599 (NaN, or
    // abort with GSL's default handler), src/theory/regression.cpp:63.
    if (std::isfinite(fit["f_critical_99"].get<double>()) || wavetank::fuzz::kKnownBugsFatal) {
      check_finite(fit, "f_critical_99");
    }
    try {
      wavetank::write_json_atomic(dir.file("fit.json"), fit);
    } catch (const nlohmann::json::type_error& e) {
      // Known bug 3: a group name that is not UTF-8 makes the JSON dump throw (type_error
      // 316) in write_json_atomic (src/core/output.cpp:65).
      if (e.id != 316 || wavetank::fuzz::kKnownBugsFatal) throw;
    }
  } catch (const wavetank::InputError& e) {
    check(!e.file().empty() || e.field() == "regression");
  } catch (const wavetank::NumericalError&) {
  }
  return 0;
}
