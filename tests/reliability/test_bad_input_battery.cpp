// The bad-input battery, end to end through the `wavetank` executable (issue 8): missing,
// empty, truncated, binary-garbage and huge files, NaN/Inf cells, wrong columns,
// nonphysical values and bad options. Each must exit 2 with a message naming the file and the
// line/column (or the option), and leave an existing --json output byte for byte untouched
// with no temporary left beside it. Truth here is the contract of DESIGN.md, not a number.
// Every fit-table case is checked through the library (fast); one case of each kind also
// through the executable, whose start-up (~0.2 s CPU, ~1 s on the loaded shared machine)
// would otherwise put the battery far beyond its ~30 s budget.

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "battery.hpp"
#include "core/error.hpp"
#include "support/cli.hpp"
#include "theory/fit_table.hpp"

using wavetank::testing::good_fit_table;
using wavetank::testing::kPreviousOutput;
using wavetank::testing::read_text;
using wavetank::testing::run_cli;
using wavetank::testing::run_cli_all;
using wavetank::testing::ScratchDir;
using wavetank::testing::stray_files;
using wavetank::testing::write_text;

namespace {

constexpr int kExitBadInput = 2;

// "Huge": far beyond any tank table (a few hundred rows) yet quick to write and parse;
// 16 MiB keeps the battery within its ~30 s budget on a shared 2-core machine.
constexpr std::size_t kHugeBytes = 16u << 20;

struct FitCase {
  std::string name;     // what is wrong, for the failure message
  std::string content;  // the table written to bad.csv
  std::string field;    // what the message must name besides the file ("" when only the file)
  bool e2e = false;     // also run through the executable
};

// The library path of `fit`: read_fit_table then fit_table_json must throw InputError
// naming the file and the field.
void expect_fit_table_refused(const FitCase& c) {
  ScratchDir dir;
  const std::string table = dir.file("bad.csv");
  write_text(table, c.content);
  try {
    (void)wavetank::theory::fit_table_json(wavetank::theory::read_fit_table(table));
    ADD_FAILURE() << c.name << ": accepted";
  } catch (const wavetank::InputError& e) {
    EXPECT_EQ(e.file(), table) << c.name << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos)
        << c.name << " must name " << c.field << ": " << e.what();
  }
}

// Runs `fit` on each case's content with an existing --json file (concurrently); checks
// exit 2, the message and that each output directory holds exactly the untouched previous
// output.
void expect_fit_refused_all(const std::vector<FitCase>& cases) {
  std::vector<std::unique_ptr<ScratchDir>> dirs;
  std::vector<std::string> args;
  for (const auto& c : cases) {
    dirs.push_back(std::make_unique<ScratchDir>());
    write_text(dirs.back()->file("bad.csv"), c.content);
    write_text(dirs.back()->file("fit.json"), kPreviousOutput);
    args.push_back("fit '" + dirs.back()->file("bad.csv") + "' -q --json '" +
                   dirs.back()->file("fit.json") + "'");
  }
  const auto results = run_cli_all(args);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    const auto& r = results[i];
    const std::string table = dirs[i]->file("bad.csv");
    EXPECT_EQ(r.exit_code, kExitBadInput) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(table), std::string::npos) << c.name << " must name the file: " << r.err;
    if (!c.field.empty()) {
      EXPECT_NE(r.err.find(c.field), std::string::npos)
          << c.name << " must name " << c.field << ": " << r.err;
    }
    EXPECT_EQ(read_text(dirs[i]->file("fit.json")), kPreviousOutput)
        << c.name << ": previous output changed";
    EXPECT_EQ(stray_files(dirs[i]->path(), "bad.csv"), "fit.json ") << c.name;
  }
}

void expect_fit_refused(const FitCase& c) { expect_fit_refused_all({c}); }

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

std::string without_nul(std::string s) {
  for (auto& ch : s) {
    if (ch == '\0') ch = 'x';
  }
  return s;
}

std::string random_bytes(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (auto& ch : s) ch = static_cast<char>(rng() & 0xff);
  return s;
}

}  // namespace

TEST(BadInputBattery, FitGoodTableIsTheBaseline) {
  // The battery's cases are one defect away from this table: it must pass.
  ScratchDir dir;
  write_text(dir.file("t.csv"), good_fit_table());
  const auto r = run_cli("fit '" + dir.file("t.csv") + "' -q --json '" + dir.file("f.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(read_text(dir.file("f.json")))["n"], 3);
}

TEST(BadInputBattery, FitMissingFile) {
  ScratchDir dir;
  const auto r = run_cli("fit '" + dir.file("nowhere.csv") + "'");
  EXPECT_EQ(r.exit_code, kExitBadInput);
  EXPECT_NE(r.err.find(dir.file("nowhere.csv")), std::string::npos) << r.err;
}

TEST(BadInputBattery, FitDirectoryInsteadOfFile) {
  ScratchDir dir;
  const auto r = run_cli("fit '" + dir.path().string() + "'");
  EXPECT_EQ(r.exit_code, kExitBadInput);
  EXPECT_NE(r.err.find(dir.path().string()), std::string::npos) << r.err;
}

TEST(BadInputBattery, FitMalformedTables) {
  const std::string good = good_fit_table();
  const std::vector<FitCase> cases = {
      {"empty file", "", "", true},
      {"only comments and blank lines", "# nothing\n\n   \n#\n", ""},
      {"header only", "amplitude_m,wavelength_m,floe_diameter_m,thickness_m\n", "rows"},
      {"truncated mid-row", good.substr(0, good.size() - 7), "line 4", true},
      {"truncated mid-header", good.substr(0, 30), "column"},
      {"binary garbage", random_bytes(4096, 1), "", true},
      {"garbage without NUL bytes", without_nul(random_bytes(4096, 2)), ""},
      {"NUL byte inside a cell",
       replace(good, "0.030",
               std::string("0.0\0"
                           "30",
                           6)),
       ""},
      {"NaN cell", replace(good, "0.03,", "nan,"), "line 3, column 'amplitude_m'", true},
      {"NaN cell (capitals)", replace(good, "0.03,", "NaN,"), "line 3, column 'amplitude_m'"},
      {"empty cell", replace(good, "0.03,", ","), "line 3, column 'amplitude_m'"},
      {"Inf cell", replace(good, "2.0,0.05,0.020", "inf,0.05,0.020"),
       "line 3, column 'wavelength_m'", true},
      {"-Inf cell", replace(good, "0.010", "-inf"), "line 2, column 'thickness_m'"},
      {"overflowing number", replace(good, "0.010", "1e999"), "line 2, column 'thickness_m'"},
      {"text in a number cell", replace(good, "0.05,0.020", "five cm,0.020"),
       "line 3, column 'floe_diameter_m'"},
      {"hex number", replace(good, "0.05,0.020", "0x1p-4,0.020"),
       "line 3, column 'floe_diameter_m'"},
      {"negative thickness", replace(good, "0.020", "-0.020"), "line 3, column 'thickness_m'",
       true},
      {"zero wavelength", replace(good, "1.5,", "0,"), "line 4, column 'wavelength_m'"},
      {"negative amplitude", replace(good, "0.02,2.0", "-0.02,2.0"),
       "line 2, column 'amplitude_m'"},
      {"ragged row", replace(good, "0.03,2.0,0.05,0.020", "0.03,2.0,0.05"), "line 3"},
      {"extra cell", replace(good, "0.03,2.0,0.05,0.020", "0.03,2.0,0.05,0.020,1"), "line 3"},
      {"wrong units in a column name", replace(good, "thickness_m", "thickness_cm"), "thickness_m"},
      {"missing wave column", replace(good, "wavelength_m", "period_s"), "wavelength_m"},
      {"duplicate column", replace(good, "floe_diameter_m", "amplitude_m"), "amplitude_m"},
      {"empty column name", replace(good, "floe_diameter_m,", ","), "line 1"},
  };
  std::vector<FitCase> e2e;
  for (const auto& c : cases) {
    expect_fit_table_refused(c);
    if (c.e2e) e2e.push_back(c);
  }
  expect_fit_refused_all(e2e);
}

// Found by this battery: `fit` aborted (SIGABRT, exit 134) on tables of 599 rows or more:
// gsl_cdf_fdist_Pinv(0.99, 1, n - 2) fails to converge for many n - 2 >= 597 and GSL's
// default error handler calls abort(). The fix belongs to src/theory/regression.cpp:63:
// F(1, v) at 0.99 is exactly t(v) at 0.995 squared (gsl_cdf_tdist_Pinv converges).
bool gsl_abort(const wavetank::testing::CliResult& r) {
  return r.exit_code == 128 + 6 || r.err.find("gsl:") != std::string::npos;
}

constexpr const char* kGslFix = "src/theory/regression.cpp:63 (f_critical_99 = t_0.995(v)^2)";

TEST(BadInputBattery, FitTableOf599RowsIsFitted) {
  ScratchDir dir;
  const std::string path = dir.file("rows599.csv");
  std::string csv = "amplitude_m,wavelength_m,floe_diameter_m,thickness_m\n";
  constexpr int kRows = 599;  // n - 2 = 597: the first F(1, n - 2) quantile GSL cannot invert
  char line[96];
  for (int i = 0; i < kRows; ++i) {
    std::snprintf(line, sizeof line, "%.6f,2.0,0.05,%.6f\n", 0.01 + 1e-5 * i,
                  0.01 + 1e-6 * (i % 13));
    csv += line;
  }
  write_text(path, csv);
  const auto r = run_cli("fit '" + path + "' -q --json '" + dir.file("f.json") + "'");
  WAVETANK_PENDING_FIX(gsl_abort(r), kGslFix);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_text(dir.file("f.json")));
  EXPECT_EQ(j["n"], kRows);
  // Truth: F(1, 597) at 0.99 = t(597) at 0.995 squared = 2.58409^2 = 6.67752, checked
  // independently by P(F <= 6.67752) = 0.99000 (gsl_cdf_fdist_P); 1e-3 covers the 6 digits
  // quoted and any root-finder tolerance.
  ASSERT_TRUE(j["f_critical_99"].is_number()) << "silent NaN: " << j["f_critical_99"];
  EXPECT_NEAR(j["f_critical_99"].get<double>(), 6.67752, 1e-3);
}

TEST(BadInputBattery, FitHugeValidTable) {
  // A huge table of valid rows is data, not an error: every row must be counted.
  ScratchDir dir;
  const std::string path = dir.file("huge_valid.csv");
  std::ofstream out(path, std::ios::binary);
  out << "amplitude_m,wavelength_m,floe_diameter_m,thickness_m\n";
  std::size_t rows = 0, bytes = 0;
  char line[128];
  while (bytes < kHugeBytes) {
    const int n = std::snprintf(line, sizeof line, "%.6f,2.0,0.05,%.6f\n",
                                0.01 + 1e-7 * static_cast<double>(rows % 100000),
                                0.01 + 1e-7 * static_cast<double>(rows % 7919));
    out.write(line, n);
    bytes += static_cast<std::size_t>(n);
    ++rows;
  }
  out.close();
  const auto r = run_cli("fit '" + path + "' -q --json '" + dir.file("f.json") + "'");
  WAVETANK_PENDING_FIX(gsl_abort(r), kGslFix);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(read_text(dir.file("f.json")))["n"].get<std::size_t>(), rows);
}

TEST(BadInputBattery, FitHugeInvalidFiles) {
  // Huge garbage, and one huge line without a newline, are refused without a crash.
  expect_fit_refused({"huge binary garbage", random_bytes(kHugeBytes, 3), ""});
  expect_fit_table_refused({"one huge line", std::string(kHugeBytes, '7'), ""});
  // A huge valid table with one bad cell at the very end: the error names its line.
  std::string big = "amplitude_m,wavelength_m,floe_diameter_m,thickness_m\n";
  const std::size_t bad_line = 200001;
  for (std::size_t i = 2; i < bad_line; ++i) big += "0.02,2.0,0.05,0.01\n";
  big += "0.02,2.0,0.05,nan\n";
  expect_fit_refused({"huge table, NaN in the last row", big,
                      "line " + std::to_string(bad_line) + ", column 'thickness_m'"});
}

namespace {

// The options of a valid predict (run 5 of Table 1); a case changes one of them.
const std::string kWave = "--frequency-hz 0.86 --water-depth-m 0.515";
const std::string kValid = kWave + " --amplitude-m 0.02";

struct PredictCase {
  std::string args;    // after `predict -q`
  std::string option;  // the option the message must name
};

void expect_predict_refused_all(const std::vector<PredictCase>& cases) {
  std::vector<std::unique_ptr<ScratchDir>> dirs;
  std::vector<std::string> args;
  for (const auto& c : cases) {
    dirs.push_back(std::make_unique<ScratchDir>());
    write_text(dirs.back()->file("p.json"), kPreviousOutput);
    args.push_back("predict -q " + c.args + " --json '" + dirs.back()->file("p.json") + "'");
  }
  const auto results = run_cli_all(args);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    const auto& r = results[i];
    EXPECT_EQ(r.exit_code, kExitBadInput) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.option), std::string::npos)
        << c.args << " must name " << c.option << ": " << r.err;
    EXPECT_EQ(read_text(dirs[i]->file("p.json")), kPreviousOutput) << c.args;
    EXPECT_EQ(stray_files(dirs[i]->path(), "p.json"), "") << c.args;
  }
}

}  // namespace

TEST(BadInputBattery, PredictBaselineSucceeds) {
  ScratchDir dir;
  const auto r = run_cli("predict -q " + kValid + " --json '" + dir.file("p.json") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(nlohmann::json::parse(read_text(dir.file("p.json")))["equilibrium_thickness_m"], 0.0);
}

TEST(BadInputBattery, PredictBadOptions) {
  const std::string a = " --amplitude-m 0.02";
  const std::vector<PredictCase> cases = {
      {kWave + " --amplitude-m nan", "--amplitude-m"},
      {kWave + " --amplitude-m -0.02", "--amplitude-m"},
      {kWave + " --amplitude-m two", "--amplitude-m"},
      {kValid + " --wave-height-m 0.04", "--wave-height-m"},
      {kWave, "--amplitude-m"},
      {"--frequency-hz nan --water-depth-m 0.515" + a, "--frequency-hz"},
      {kValid + " --wavelength-m 2", "--wavelength-m"},
      {"--frequency-hz 0.86 --water-depth-m -1" + a, "--water-depth-m"},
      {"--frequency-hz 0.86" + a, "--water-depth-m"},
      {kValid + " --deep", "--deep"},
      {kValid + " --porosity 1", "--porosity"},
      {kValid + " --friction-angle-deg 90", "--friction-angle-deg"},
      {kValid + " --ice-density-kg-m3 1000", "--ice-density-kg-m3"},
      {kValid + " --concentration 0", "--concentration"},
      {kValid + " --incoming-concentration nan", "--incoming-concentration"},
      {kValid + " --kc-over-kr 0", "--kc-over-kr"},
      {kValid + " --drift-speed-m-per-s 0.1", "--floe-thickness-m"},
      {kValid + " --no-such-option 1", "--no-such-option"},
      {kValid + " --threads -1", "--threads"},
  };
  expect_predict_refused_all(cases);
}

// Found by this battery: values that pass predict's checks although nonphysical. The fix
// belongs to apps/cmd_predict.cpp (validation next to the others, lines 49-71).
TEST(BadInputBattery, PredictRefusesInfiniteWaterDensity) {
  ScratchDir dir;
  const auto r = run_cli("predict -q " + kValid + " --water-density-kg-m3 inf --json '" +
                         dir.file("p.json") + "'");
  WAVETANK_PENDING_FIX(r.exit_code == 0, "apps/cmd_predict.cpp:59 (water density must be finite)");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.err;
  EXPECT_NE(r.err.find("--water-density-kg-m3"), std::string::npos) << r.err;
}

TEST(BadInputBattery, PredictRefusesNaNDriftSpeed) {
  ScratchDir dir;
  const auto r = run_cli("predict -q " + kValid +
                         " --floe-thickness-m 0.006 --drift-speed-m-per-s nan --json '" +
                         dir.file("p.json") + "'");
  WAVETANK_PENDING_FIX(r.exit_code == 0, "apps/cmd_predict.cpp:141 (drift speed must be finite)");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.err;
  EXPECT_NE(r.err.find("--drift-speed-m-per-s"), std::string::npos) << r.err;
}

TEST(BadInputBattery, PredictNamesTheOptionForInfiniteFloeDiameter) {
  // Exits 2 already, but the message names the derived "beta", not the option given.
  const auto r = run_cli("predict -q " + kValid + " --floe-diameter-m inf");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.err;
  WAVETANK_PENDING_FIX(r.err.find("--floe-diameter-m") == std::string::npos,
                       "apps/cmd_predict.cpp:55 (floe diameter must be finite)");
}

// Found by this battery: a table whose rows all have the same A k^2 D is refused with exit 2,
// but the message names only "regression", not the file (fit_line has no path; the fix is to
// catch and rethrow with the path in theory::fit_table_json, src/theory/fit_table.cpp:90).
TEST(BadInputBattery, FitDegenerateTableNamesTheFile) {
  ScratchDir dir;
  const std::string table = dir.file("same_x.csv");
  write_text(table,
             "amplitude_m,wavelength_m,floe_diameter_m,thickness_m\n0.02,2,0.05,0.01\n"
             "0.02,2,0.05,0.02\n0.02,2,0.05,0.03\n");
  const auto r = run_cli("fit '" + table + "'");
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.err;
  EXPECT_NE(r.err.find("regression"), std::string::npos) << r.err;
  WAVETANK_PENDING_FIX(r.err.find(table) == std::string::npos,
                       "src/theory/fit_table.cpp:90 (rethrow fit_line's InputError with the path)");
}
