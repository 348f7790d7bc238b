// The `wavetank fit` table reader (theory/fit_table.hpp): its CSV parse's thread count.

#include <gtest/gtest.h>

#include <cstdio>
#include <initializer_list>
#include <string>
#include <vector>

#include "core/parallel.hpp"
#include "support/cli.hpp"
#include "theory/fit_table.hpp"

namespace t = wavetank::theory;

namespace {

// A sweep-like table long enough (>= 1 MB after the header, core/csv.cpp) for its parse to
// run in two halves on two threads, with its truth: values written with 17 digits (they
// round-trip exactly), the groups and each row's file line (the header is line 1).
struct LongFitTable {
  std::string text;
  std::vector<t::RaftingObservation> rows;
  std::vector<std::string> groups;
};

LongFitTable long_fit_table(std::size_t n) {
  LongFitTable r;
  r.text = "amplitude_m,wavelength_m,floe_diameter_m,thickness_m,group,name\n";
  char line[160];
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 0.25 + 1e-4 * static_cast<double>(i % 9973);
    const double wavelength = 20.0 + 0.37 * static_cast<double>(i % 89);
    const double d = 1.0 + 0.5 * static_cast<double>(i % 5);
    const double h = 0.1 + 1e-3 * static_cast<double>(i % 977);
    const std::string group = i % 3 == 0 ? "mu0" : "mu035";
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%s,case_%zu\n", a, wavelength, d, h,
                  group.c_str(), i);
    r.text += line;
    t::RaftingObservation o;
    o.amplitude_m = a;
    o.wave_number_rad_per_m = 2.0 * 3.14159265358979323846 / wavelength;
    o.floe_diameter_m = d;
    o.thickness_m = h;
    r.rows.push_back(o);
    r.groups.push_back(group);
  }
  return r;
}

}  // namespace

// The caller's thread count reaches the parse (1: no thread started; 2: the two halves, a
// thread started) and the table is the same either way, and the truth.
TEST(FitTable, CsvThreadCountIsObeyedAndLeavesTheTableUnchanged) {
  constexpr std::size_t kRows = 20000;  // about 1.5 MB
  const LongFitTable truth = long_fit_table(kRows);
  ASSERT_GE(truth.text.size(), std::size_t(1) << 20);
  wavetank::testing::ScratchDir dir;
  const std::string path = dir.file("long.csv");
  wavetank::testing::write_text(path, truth.text);

  const std::size_t before = wavetank::threads_started();
  const t::FitTable one = t::read_fit_table(path, 1);
  EXPECT_EQ(wavetank::threads_started(), before) << "a thread was started at 1 thread";
  const t::FitTable two = t::read_fit_table(path, 2);
  EXPECT_GT(wavetank::threads_started(), before) << "no thread was started at 2 threads";

  ASSERT_EQ(one.rows.size(), kRows);
  ASSERT_EQ(two.rows.size(), kRows);
  EXPECT_TRUE(one.has_groups);
  EXPECT_TRUE(two.has_groups);
  EXPECT_EQ(one.groups, truth.groups);
  EXPECT_EQ(two.groups, truth.groups);
  for (std::size_t i = 0; i < kRows; ++i) {
    const t::RaftingObservation& w = truth.rows[i];
    for (const t::FitTable* table : {&one, &two}) {
      const t::RaftingObservation& g = table->rows[i];
      ASSERT_EQ(g.amplitude_m, w.amplitude_m) << i;
      ASSERT_EQ(g.wave_number_rad_per_m, w.wave_number_rad_per_m) << i;
      ASSERT_EQ(g.floe_diameter_m, w.floe_diameter_m) << i;
      ASSERT_EQ(g.thickness_m, w.thickness_m) << i;
      ASSERT_EQ(table->lines[i], i + 2) << i;
    }
  }
  EXPECT_EQ(t::fit_table_json(one), t::fit_table_json(two));
}
