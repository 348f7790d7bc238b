// The accuracy targets of issue 3 over the whole parameter range, in process: each case is
// written to disk by write_synthetic_run (as `wavetank synth waves` does) and read back by
// read_run + analyze_run (as `wavetank waves` does), so only the process start is skipped.
// Targets (SNR >= 20 dB): k 0.5 %, incident A 1 %, Kr 0.02, f0 0.1 %.
#include <gtest/gtest.h>

#include <cmath>

#include "core/run_file.hpp"
#include "support/cli.hpp"
#include "transducers/pipeline.hpp"
#include "transducers/synth.hpp"

using namespace wavetank::transducers;
using nlohmann::json;

namespace {

constexpr double kTolK = 0.005;
constexpr double kTolA = 0.01;
constexpr double kTolKr = 0.02;
constexpr double kTolF = 0.001;

struct Case {
  const char* label;
  SynthOptions o;
  bool reflection = true;
};

void check(Case c) {
  wavetank::testing::ScratchDir dir;
  c.o.out_dir = dir.file("run");
  c.o.calibration = wavetank::testing::source_path("calib/transducers.yaml");
  const json truth = write_synthetic_run(c.o);
  const json r = analyze_run(wavetank::read_run(c.o.out_dir), {});
  auto rel = [&](const char* got, const char* want) {
    return std::abs(r[got].get<double>() / truth[want].get<double>() - 1.0);
  };
  EXPECT_LT(rel("frequency_hz", "frequency_hz"), kTolF) << c.label;
  EXPECT_LT(rel("wave_number_rad_per_m", "wave_number_rad_per_m"), kTolK) << c.label;
  EXPECT_LT(rel("amplitude_m", "amplitude_m"), kTolA) << c.label;
  if (c.reflection) {
    EXPECT_NEAR(r["reflection_coefficient"].get<double>(),
                truth["reflection_coefficient"].get<double>(), kTolKr)
        << c.label;
  }
  // The stated 1-sigma uncertainties cover the actual errors (5 sigma: a gross miss only).
  EXPECT_LT(std::abs(r["wave_number_rad_per_m"].get<double>() -
                     truth["wave_number_rad_per_m"].get<double>()),
            5 * r["wave_number_uncertainty_rad_per_m"].get<double>() + 1e-9)
      << c.label;
  EXPECT_LT(std::abs(r["amplitude_m"].get<double>() - truth["amplitude_m"].get<double>()),
            5 * r["amplitude_uncertainty_m"].get<double>() + 1e-9)
      << c.label;
}

SynthOptions base() {
  SynthOptions o;
  o.amplitude_m = 0.02;
  return o;
}

}  // namespace

TEST(PipelineAccuracy, AllTable1Runs) {
  for (int run = 1; run <= 8; ++run) {
    Case c{"table1", {}};
    apply_table1_run(run, c.o);
    check(c);
  }
}

TEST(PipelineAccuracy, AcrossKhChannelsSpacingDepthsAndUnits) {
  std::vector<Case> cases;
  {  // kh = 0.3: f 0.205 Hz, lambda 10.8 m; 8 uneven sensors over 3.7 m, uneven depths.
    Case c{"kh0.3", base()};
    c.o.frequency_hz = 0.205, c.o.amplitude_m = 0.01, c.o.duration_s = 400, c.o.ramp_s = 25,
    c.o.sample_rate_hz = 20;
    c.o.x_m = {10, 10.4, 11.1, 11.5, 12.3, 12.6, 13.2, 13.7};
    c.o.depth_m = {0.1, 0.2, 0.3, 0.175, 0.25, 0.4, 0.1, 0.2};
    c.o.units = "pascal";
    cases.push_back(c);
  }
  {  // kh = 6: f 1.70 Hz, lambda 0.54 m; span 1.62 m = 3 wavelengths, shallow sensors.
    Case c{"kh6", base()};
    c.o.frequency_hz = 1.70, c.o.amplitude_m = 0.008, c.o.noise_m = 1e-4, c.o.units = "metre";
    c.o.x_m = {12, 12.13, 12.37, 12.52, 12.8, 13.05, 13.3, 13.62};
    c.o.depth_m = {0.03, 0.05, 0.04, 0.06, 0.03, 0.05, 0.04, 0.02};
    cases.push_back(c);
  }
  {  // 3 sensors (Mansard & Funke), uneven depths, strong reflection.
    Case c{"three", base()};
    c.o.x_m = {12, 12.3, 12.75}, c.o.depth_m = {0.1, 0.175, 0.25}, c.o.reflection_coefficient = 0.2;
    cases.push_back(c);
  }
  {  // 2 sensors: dispersion k, Goda & Suzuki split.
    Case c{"two", base()};
    c.o.x_m = {12, 12.3}, c.o.reflection_coefficient = 0.1, c.o.units = "metre";
    cases.push_back(c);
  }
  {  // 1 sensor, no reflection: dispersion k.
    Case c{"one", base(), false};
    c.o.x_m = {12}, c.o.reflection_coefficient = 0.0, c.o.units = "pascal";
    cases.push_back(c);
  }
  {  // Wave staffs at the surface, strong reflection.
    Case c{"staffs", base()};
    c.o.kind = "elevation", c.o.units = "metre", c.o.x_m = {12, 12.21, 12.47, 12.6, 12.93};
    c.o.reflection_coefficient = 0.3, c.o.noise_m = 5e-4;
    cases.push_back(c);
  }
  {  // k 2 % off dispersion (a current or a depth error): the array finds the truth.
    Case c{"k_off", base()};
    c.o.k_factor = 1.02, c.o.reflection_coefficient = 0.1, c.o.noise_m = 1e-4;
    cases.push_back(c);
    c.label = "k_off3";
    c.o.x_m = {12, 12.27, 12.6};
    cases.push_back(c);
  }
  {  // SNR 20 dB per sensor (pressure amplitude 5.4 mm, noise 0.38 mm).
    Case c{"snr20", base()};
    c.o.amplitude_m = 0.01, c.o.noise_m = 3.8e-4, c.o.reflection_coefficient = 0.1, c.o.seed = 7;
    cases.push_back(c);
  }
  {  // kh -> 0: kh = 0.03 (f 0.021 Hz), lambda 110 m, a 12 m array.
    Case c{"kh->0", base(), false};
    c.o.frequency_hz = 0.0206, c.o.amplitude_m = 0.005, c.o.duration_s = 2400, c.o.ramp_s = 200;
    c.o.sample_rate_hz = 4, c.o.x_m = {0, 2, 4, 6, 8, 10, 12}, c.o.depth_m = {0.3},
    c.o.units = "metre";
    c.o.noise_m = 1e-4;
    cases.push_back(c);
  }
  {  // kh -> 1e3: 1000 m deep, 1 Hz; pressure sensors 0.1-0.3 m down.
    Case c{"kh->1e3", base()};
    c.o.water_depth_m = 1000, c.o.frequency_hz = 1.0, c.o.amplitude_m = 0.01, c.o.units = "pascal";
    c.o.x_m = {0, 0.3, 0.5, 0.9, 1.2, 1.6}, c.o.depth_m = {0.1, 0.2, 0.3, 0.1, 0.2, 0.3};
    cases.push_back(c);
  }
  for (const auto& c : cases) check(c);
}

TEST(PipelineAccuracy, GapsInterpolatedAndADisagreeingChannelFlagged) {
  wavetank::testing::ScratchDir dir;
  SynthOptions o = base();
  o.units = "metre";
  o.out_dir = dir.file("run");
  const json truth = write_synthetic_run(o);
  // Rewrite the CSV: ch3 gains 20 % (a wrong calibration), ch5 loses 3 samples (a logger
  // hiccup) in the steady part.
  const std::string csv = wavetank::testing::read_text(o.out_dir + "/transducers.csv");
  std::string out;
  std::size_t pos = 0, line = 0;
  while (pos < csv.size()) {
    const std::size_t eol = csv.find('\n', pos);
    std::string row = csv.substr(pos, eol - pos);
    pos = eol + 1;
    ++line;
    if (line > 2) {
      std::vector<std::string> cells;
      std::size_t a = 0;
      for (std::size_t b; (b = row.find(',', a)) != std::string::npos; a = b + 1)
        cells.push_back(row.substr(a, b - a));
      cells.push_back(row.substr(a));
      cells[3] = std::to_string(0.175 + 1.2 * (std::stod(cells[3]) - 0.175));
      if (line >= 2003 && line < 2006) cells[5] = "";  // t = 40.00-40.04 s
      row.clear();
      for (std::size_t c = 0; c < cells.size(); ++c) row += (c ? "," : "") + cells[c];
    }
    out += row + "\n";
  }
  wavetank::testing::write_text(o.out_dir + "/transducers.csv", out);
  const json r = analyze_run(wavetank::read_run(o.out_dir), {});
  bool gap = false, disagree = false;
  for (const auto& w : r["warnings"]) {
    const std::string s = w;
    gap =
        gap || (s.find("ch5") != std::string::npos && s.find("interpolated") != std::string::npos);
    disagree = disagree ||
               (s.find("ch3") != std::string::npos && s.find("disagrees") != std::string::npos);
  }
  EXPECT_TRUE(gap) << r["warnings"].dump();
  EXPECT_TRUE(disagree) << r["warnings"].dump();
  // One channel of eight 20 % high moves the weighted fit by less than about 20 % / 8 = 2.5 %.
  EXPECT_NEAR(r["amplitude_m"].get<double>(), truth["amplitude_m"].get<double>(),
              0.04 * truth["amplitude_m"].get<double>());
}
