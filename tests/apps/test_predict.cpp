#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

using wavetank::testing::read_text;
using wavetank::testing::run_cli;
using wavetank::testing::ScratchDir;
using wavetank::testing::write_text;

TEST(Predict, TankRunFiveEndToEnd) {
  ScratchDir dir;
  const std::string out = dir.file("p.json");
  auto r = run_cli(
      "predict --amplitude-m 0.02 --frequency-hz 0.86 --water-depth-m 0.515 "
      "--floe-diameter-m 0.05 --floe-thickness-m 0.006 --drift-speed-m-per-s 0.01 "
      "--incoming-concentration 0.8 --json " +
      out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(read_text(out));
  EXPECT_NEAR(j["wave_number_rad_per_m"].get<double>(), 3.204, 6e-4);  // PHYSICS.md s. 4
  EXPECT_EQ(j["dispersion"], "finite_depth");
  const double k = j["wave_number_rad_per_m"];
  const double beta = 436.5158322401661 * std::pow(0.02 * k * k * 0.05, 2);
  EXPECT_NEAR(j["beta"].get<double>(), beta, 1e-15);
  // The exact thickness satisfies the balance u^2 = (beta/2)(1 - e^{-2u}) with u = k h, and
  // beta ~ 0.08 here: the truncation beta/(1+beta) is within a few percent of it.
  const double u = k * j["equilibrium_thickness_m"].get<double>();
  EXPECT_NEAR(u * u, 0.5 * beta * (-std::expm1(-2.0 * u)), 1e-14);
  EXPECT_NEAR(u, beta / (1 + beta), 0.05 * u);
  EXPECT_NEAR(j["forms"]["small_amplitude"]["thickness_m"].get<double>(), beta / k, 1e-15);
  EXPECT_TRUE(j.contains("boundary_speed_m_per_s"));
  EXPECT_NE(r.out.find("equilibrium_thickness_m"), std::string::npos);  // summary on stdout
}

TEST(Predict, DeepWaterAndWavelengthInput) {
  ScratchDir dir;
  const std::string out = dir.file("p.json");
  auto r = run_cli(
      "predict --wave-height-m 3 --wavelength-m 100 --deep --floe-diameter-m 1 "
      "--json " +
      out + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  auto j = nlohmann::json::parse(read_text(out));
  // PHYSICS.md s. 5: the listed frequency 0.1250 Hz is the deep-water value for 100 m.
  EXPECT_NEAR(j["frequency_hz"].get<double>(), 0.1250, 5e-5);
  EXPECT_EQ(j["dispersion"], "deep");
}

TEST(Predict, BadInputExitsTwoAndLeavesOutputUntouched) {
  ScratchDir dir;
  const std::string out = dir.file("p.json");
  write_text(out, "previous");
  struct Case {
    const char* args;
    const char* fragment;
  };
  const Case cases[] = {
      {"--amplitude-m 0.02 --frequency-hz 0.86", "--water-depth-m"},
      {"--amplitude-m -1 --frequency-hz 0.86 --deep", "--amplitude-m"},
      {"--amplitude-m 0.02 --wave-height-m 0.04 --frequency-hz 0.86 --deep", "exactly one"},
      {"--amplitude-m 0.02 --frequency-hz 0.86 --wavelength-m 2 --deep", "exactly one"},
      {"--amplitude-m 0.02 --frequency-hz 0.86 --deep --porosity 1.5", "--porosity"},
      {"--amplitude-m 0.02 --frequency-hz 0.86 --deep --ice-density-kg-m3 1200", "ice density"},
      {"--amplitude-m abc --frequency-hz 0.86 --deep", "amplitude"},
  };
  for (const auto& c : cases) {
    auto r = run_cli(std::string("predict ") + c.args + " --json " + out);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(read_text(out), "previous") << c.args;
  }
}

TEST(Predict, AsPublishedPoleIsWarnedNotCrashed) {
  ScratchDir dir;
  const std::string out = dir.file("p.json");
  // Steep wave, large floe: beta > 1.
  auto r = run_cli(
      "predict --amplitude-m 0.1 --frequency-hz 1.13 --water-depth-m 0.515 "
      "--floe-diameter-m 0.5 --kc-over-kr 1 --json " +
      out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(read_text(out));
  EXPECT_GT(j["beta"].get<double>(), 1.0);
  EXPECT_TRUE(j["forms"]["as_published"]["thickness_m"].is_null());
  EXPECT_GT(j["warnings"].size(), 0u);
}
