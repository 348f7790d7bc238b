// libFuzzer target: the strict CSV reader (core/csv.hpp) under the option sets its callers use.
// Expected outcomes: a table, or InputError. On success the table's invariants are checked
// (every row as wide as the header, no infinities, NaN only where allowed, the increasing
// column strictly increasing); a violation aborts so libFuzzer records the input.

#include <cmath>
#include <cstdlib>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "fuzz_support.hpp"

namespace {

using wavetank::CsvOptions;
using wavetank::CsvTable;

void check(bool ok) {
  if (!ok) std::abort();
}

void check_table(const CsvTable& t, const CsvOptions& o) {
  check(t.numeric.size() == t.header.size() && t.text.size() == t.header.size());
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    const bool text = o.text_columns.count(t.header[c]) > 0;
    check((text ? t.text[c].size() : t.numeric[c].size()) == t.rows());
    check((text ? t.numeric[c].size() : t.text[c].size()) == 0);
    for (std::size_t r = 0; r < t.numeric[c].size(); ++r) {
      const double v = t.numeric[c][r];
      check(!std::isinf(v));
      check(o.allow_nan || !std::isnan(v));
      if (r > 0 && t.header[c] == o.increasing_column) check(v > t.numeric[c][r - 1]);
    }
  }
  for (const auto& name : o.required_columns) check(t.has(name));
  for (std::size_t r = 1; r < t.rows(); ++r) check(t.line_of_row(r) > t.line_of_row(r - 1));
}

// The option sets of the callers: plain numeric (fit table without groups), the fit table
// (text column "group"), a transducer record (time_s increasing, NaN allowed for gaps) and
// required columns.
CsvOptions option_set(int which) {
  CsvOptions o;
  switch (which) {
    case 0:
      break;
    case 1:
      o.text_columns = {"group"};
      break;
    case 2:
      o.allow_nan = true;
      o.increasing_column = "time_s";
      break;
    default:
      o.required_columns = {"amplitude_m", "thickness_m"};
      o.text_columns = {"group", "name"};
      break;
  }
  return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto text = wavetank::fuzz::as_text(data, size);
  for (int which = 0; which < 4; ++which) {
    const CsvOptions options = option_set(which);
    try {
      CsvTable t = wavetank::parse_csv(text, "fuzz.csv", options);
      check_table(t, options);
      // The accessors callers use, on every column: numeric or text, else InputError.
      for (const auto& name : t.header) {
        try {
          (void)t.column(name);
        } catch (const wavetank::InputError&) {
        }
        (void)t.text_column(name);
      }
    } catch (const wavetank::InputError& e) {
      check(e.file() == "fuzz.csv");
    }
  }
  return 0;
}
