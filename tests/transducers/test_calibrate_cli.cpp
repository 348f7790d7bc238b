// `wavetank calibrate transducers`: gains and offsets recovered from a synthetic static
// calibration with known truth, a nonlinear channel flagged, the YAML readable by the pipeline.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "support/cli.hpp"
#include "transducers/records.hpp"

using wavetank::testing::read_text;
using wavetank::testing::run_cli;
using wavetank::testing::ScratchDir;
using wavetank::testing::write_text;

TEST(CalibrateCli, RecoversGainsAndFlagsANonlinearChannel) {
  ScratchDir dir;
  const double gains[3] = {8612.7, 8650.0, 8600.0}, offsets[3] = {1.003, 0.996, 1.01};
  const double heads[5] = {0.05, 0.15, 0.25, 0.35, 0.45};
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0.0, 1e-3);  // 1 mV of noise per sample
  std::string csv = "time_s,ch1,ch2,bad\n";
  for (int level = 0; level < 5; ++level) {
    for (int i = 0; i < 500; ++i) {  // 10 s holds at 50 Hz, 2 s of level change between them
      const double t = level * 12.0 + i * 0.02;
      const double p = 9810.0 * heads[level];
      csv += std::to_string(t);
      for (int c = 0; c < 3; ++c) {
        double v = offsets[c] + p / gains[c] + noise(rng);
        if (c == 2)
          v += 2e-6 * (p - 2000.0) * (p - 2000.0) / 1000.0;  // quadratic: ~1 % of span off
        char buf[32];
        std::snprintf(buf, sizeof buf, ",%.6f", v);
        csv += buf;
      }
      csv += "\n";
    }
  }
  write_text(dir.file("static.csv"), csv);
  const std::string levels = "0:10=0.05,12:22=0.15,24:34=0.25,36:46=0.35,48:58=0.45";
  auto r = run_cli("calibrate transducers " + dir.file("static.csv") + " --levels " + levels +
                   " --out " + dir.file("cal.yaml") + " --json " + dir.file("c.json") + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = nlohmann::json::parse(read_text(dir.file("c.json")));
  auto cal = wavetank::transducers::read_calibration(dir.file("cal.yaml"));
  ASSERT_EQ(cal.size(), 3u);
  for (int c = 0; c < 2; ++c) {
    // Mean of 500 samples: 1 mV / sqrt(500) = 45 uV per level, ~0.03 % of the 0.46 V span
    // on the slope; 0.1 % on the gain is > 3 sigma. Offsets to 0.2 mV likewise.
    EXPECT_NEAR(cal[c].gain_pa_per_volt, gains[c], 1e-3 * gains[c]) << c;
    EXPECT_NEAR(cal[c].offset_volt, offsets[c], 2e-4) << c;
    EXPECT_FALSE(j["channels"][c]["bad"].get<bool>());
    EXPECT_LT(j["channels"][c]["linearity_percent_span"].get<double>(), 0.1);
  }
  EXPECT_TRUE(j["channels"][2]["bad"].get<bool>());
  EXPECT_GT(j["warnings"].size(), 0u);
}

TEST(CalibrateCli, BadLevelsExitTwo) {
  ScratchDir dir;
  write_text(dir.file("s.csv"), "time_s,ch1\n0,1\n1,1\n2,1\n");
  for (const char* levels :
       {"0:1", "0:1=0.1", "2:1=0.1,3:4=0.2", "0:1=abc,1:2=0.2", "50:60=0.1,70:80=0.2"}) {
    auto r = run_cli("calibrate transducers " + dir.file("s.csv") + " --levels " + levels);
    EXPECT_EQ(r.exit_code, 2) << levels << r.err;
    EXPECT_NE(r.err.find("--levels"), std::string::npos) << levels << r.err;
  }
  auto missing =
      run_cli("calibrate transducers " + dir.file("none.csv") + " --levels 0:1=0.1,1:2=0.2");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("none.csv"), std::string::npos);
}
