#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

using wavetank::testing::read_text;
using wavetank::testing::run_cli;
using wavetank::testing::ScratchDir;
using wavetank::testing::write_text;

namespace {

// Rows with h' = 0.01 (S D')^2 exactly, in two groups, with wave heights and wavelengths.
std::string power_law_table() {
  std::string csv =
      "# synthetic: kc/kr = 0.01\nwave_height_m,wavelength_m,floe_diameter_m,thickness_m,group\n";
  const double two_pi = 6.283185307179586;
  for (int g = 0; g < 2; ++g) {
    for (double height : {1.0, 2.0, 3.0, 4.0}) {
      const double lambda = 80.0 + 20.0 * g, k = two_pi / lambda, a = height / 2;
      const double sd = a * k * k * 1.0;
      char row[256];
      std::snprintf(row, sizeof row, "%.17g,%.17g,1.0,%.17g,%s\n", height, lambda,
                    0.01 * sd * sd / k, g ? "friction" : "frictionless");
      csv += row;
    }
  }
  return csv;
}

}  // namespace

TEST(Fit, PowerLawTableWithGroups) {
  ScratchDir dir;
  write_text(dir.file("t.csv"), power_law_table());
  auto r = run_cli("fit " + dir.file("t.csv") + " --json " + dir.file("f.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(read_text(dir.file("f.json")));
  EXPECT_EQ(j["n"], 8);
  EXPECT_NEAR(j["slope"].get<double>(), 2.0, 1e-10);
  EXPECT_NEAR(j["kc_over_kr"].get<double>(), 0.01, 1e-12);
  for (const char* key : {"slope_ci95", "intercept", "intercept_ci95", "r2", "f_statistic",
                          "f_critical_99", "kc_over_kr_ci95"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  ASSERT_TRUE(j["groups"].contains("friction"));
  EXPECT_EQ(j["groups"]["frictionless"]["n"], 4);
  EXPECT_NEAR(j["groups"]["friction"]["slope"].get<double>(), 2.0, 1e-10);
}

TEST(Fit, BadTablesExitTwoNamingTheProblem) {
  ScratchDir dir;
  const std::string out = dir.file("f.json");
  write_text(out, "previous");
  struct Case {
    const char* csv;
    const char* fragment;
  };
  const Case cases[] = {
      {"amplitude_m,wavelength_m,floe_diameter_m,thickness_m\n1,80,1,0.5\n2,80,1,0.9\n",
       "at least 3"},
      {"amplitude_m,wavelength_m,thickness_m\n1,80,0.5\n2,80,0.9\n3,80,1\n", "floe_diameter_m"},
      {"amplitude_m,floe_diameter_m,thickness_m\n1,1,0.5\n2,1,0.9\n3,1,1\n", "wavelength_m"},
      {"amplitude_m,wavelength_m,floe_diameter_m,thickness_m\n1,80,1,0.5\n2,80,1,-0.9\n3,80,1,1\n",
       "line 3, column 'thickness_m'"},
      {"amplitude_m,wavelength_m,floe_diameter_m,thickness_m\n1,80,1,0.5\n2,80,1,x\n3,80,1,1\n",
       "not a number"},
  };
  for (const auto& c : cases) {
    write_text(dir.file("bad.csv"), c.csv);
    auto r = run_cli("fit " + dir.file("bad.csv") + " --json " + out);
    EXPECT_EQ(r.exit_code, 2) << c.csv;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("bad.csv"), std::string::npos) << r.err;
    EXPECT_EQ(read_text(out), "previous");
  }
  EXPECT_EQ(run_cli("fit " + dir.file("missing.csv")).exit_code, 2);
}
