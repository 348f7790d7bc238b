// Step 1: calibration, gap filling, mean and drift removal.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "core/run_file.hpp"
#include "support/cli.hpp"
#include "transducers/records.hpp"

using namespace wavetank::transducers;
using wavetank::testing::ScratchDir;
using wavetank::testing::write_text;

TEST(Records, VoltsToPascalIsGainTimesOffsetVolts) {
  ChannelCalibration c{"ch1", 8618.4, 1.0};
  EXPECT_DOUBLE_EQ(volts_to_pascal(1.0, c), 0.0);
  EXPECT_DOUBLE_EQ(volts_to_pascal(5.0, c), 4.0 * 8618.4);  // full scale of a 0-5 psi 1-5 V loop
}

TEST(Records, FillGapsInterpolatesLinearDataExactly) {
  std::vector<double> x{0, 1, NAN, NAN, 4, 5, NAN};
  EXPECT_EQ(fill_gaps(x, 2, "f", "c"), 3u);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(x[i], i);  // linear data: interpolation is exact
  EXPECT_DOUBLE_EQ(x[6], 5.0);                            // trailing gap: held
  std::vector<double> long_gap{0, NAN, NAN, NAN, 4};
  EXPECT_THROW(fill_gaps(long_gap, 2, "f", "c"), wavetank::InputError);
  std::vector<double> empty{NAN, NAN};
  EXPECT_THROW(fill_gaps(empty, 5, "f", "c"), wavetank::InputError);
}

TEST(Records, LinearTrendRemovedExactly) {
  std::vector<double> t, x;
  for (int i = 0; i < 101; ++i) t.push_back(0.1 * i), x.push_back(0.3 - 0.02 * 0.1 * i);
  auto [mean, slope] = remove_linear_trend(x, t);
  EXPECT_NEAR(slope, -0.02, 1e-14);            // a line is fitted exactly (rounding only)
  EXPECT_NEAR(mean, 0.3 - 0.02 * 5.0, 1e-14);  // value at the record's mid time
  for (double v : x) EXPECT_NEAR(v, 0.0, 1e-14);
}

TEST(Records, LoadCalibratesVoltsToHeadAndReportsMeanDepth) {
  ScratchDir dir;
  write_text(dir.file("cal.yaml"),
             "channels:\n  - {name: a, gain_pa_per_volt: 9810, offset_volt: 1}\n"
             "  - {name: b, gain_pa_per_volt: 4905, offset_volt: 0.5}\n");
  std::string csv = "time_s,a,b\n";
  for (int i = 0; i < 64; ++i) {
    const double head = 0.175 + 0.01 * std::sin(0.3 * i);
    // 9810 Pa/V and rho g = 9810: one volt per metre of water.
    csv += std::to_string(0.02 * i) + "," + std::to_string(1.0 + head) + "," +
           std::to_string(0.5 + 2 * head) + "\n";
  }
  write_text(dir.file("t.csv"), csv);
  write_text(dir.file("run.yaml"),
             "water_depth_m: 0.5\ntransducers: {file: t.csv, units: volt, calibration: cal.yaml, "
             "depth_m: 0.175, x_m: [0, 0.2]}\n");
  Records r = load_records(wavetank::read_run(dir.path().string()), 0.1);
  ASSERT_EQ(r.channels(), 2u);
  EXPECT_NEAR(r.dt_s, 0.02, 1e-12);
  // Mean head = sensor depth plus the small mean of the sine; to_string keeps 6 decimals.
  EXPECT_NEAR(r.mean_m[0], 0.175, 2e-3);
  EXPECT_NEAR(r.mean_m[1], r.mean_m[0], 2e-6);
  for (std::size_t i = 0; i < r.samples(); ++i) EXPECT_NEAR(r.head_m[0][i], r.head_m[1][i], 3e-6);
}
