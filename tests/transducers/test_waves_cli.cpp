// End to end: `wavetank synth waves` writes a run with truth.json, `wavetank waves` must
// recover it. Accuracy targets of issue 3 (SNR >= 20 dB): k 0.5 %, incident A 1 %,
// Kr 0.02, f0 0.1 %.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

using nlohmann::json;
using wavetank::testing::read_text;
using wavetank::testing::run_cli;
using wavetank::testing::ScratchDir;
using wavetank::testing::source_path;
using wavetank::testing::write_text;

namespace {

// Issue 3's accuracy targets.
constexpr double kTolK = 0.005;
constexpr double kTolA = 0.01;
constexpr double kTolKr = 0.02;
constexpr double kTolF = 0.001;

struct Outcome {
  json truth;
  json result;
};

Outcome synth_and_analyse(const ScratchDir& dir, const std::string& synth_args,
                          const std::string& waves_args = "") {
  const std::string run = dir.file("run");
  auto s = run_cli("synth waves --out " + run + " -q --calibration " +
                   source_path("calib/transducers.yaml") + " " + synth_args);
  EXPECT_EQ(s.exit_code, 0) << synth_args << "\n" << s.err;
  auto w = run_cli("waves " + run + " -q --json " + dir.file("w.json") + " " + waves_args);
  EXPECT_EQ(w.exit_code, 0) << synth_args << "\n" << w.err;
  Outcome o;
  o.truth = json::parse(read_text(run + "/truth.json"))["waves"];
  if (w.exit_code == 0) o.result = json::parse(read_text(dir.file("w.json")));
  return o;
}

double rel(const json& got, const json& want) {
  return std::abs(got.get<double>() / want.get<double>() - 1.0);
}

void expect_accurate(const Outcome& o, const std::string& label, bool reflection = true) {
  ASSERT_FALSE(o.result.is_null()) << label;
  EXPECT_LT(rel(o.result["frequency_hz"], o.truth["frequency_hz"]), kTolF) << label;
  EXPECT_LT(rel(o.result["wave_number_rad_per_m"], o.truth["wave_number_rad_per_m"]), kTolK)
      << label;
  EXPECT_LT(rel(o.result["amplitude_m"], o.truth["amplitude_m"]), kTolA) << label;
  if (reflection) {
    EXPECT_NEAR(o.result["reflection_coefficient"].get<double>(),
                o.truth["reflection_coefficient"].get<double>(), kTolKr)
        << label;
  }
}

}  // namespace

TEST(WavesCli, Table1RunFiveInVolts) {
  ScratchDir dir;
  Outcome o = synth_and_analyse(dir, "--table1-run 5");
  expect_accurate(o, "run5");
  const json& r = o.result;
  // Array and dispersion agree (no current, depth known): their inverse-variance mean.
  EXPECT_EQ(r["wave_number_source"], "combined");
  EXPECT_LT(rel(r["wave_number_array_rad_per_m"], o.truth["wave_number_rad_per_m"]), kTolK);
  EXPECT_EQ(r["channels"].size(), 8u);
  // PHYSICS.md s. 4: k = 3.204 for run 5 (dispersion from 0.86 Hz, 0.515 m).
  EXPECT_NEAR(r["wave_number_dispersion_rad_per_m"].get<double>(), 3.204, 2e-3);
  // The response factor at 0.175 m lies in PHYSICS.md's 0.39-0.67 range.
  const double resp = r["channels"][0]["response_factor"];
  EXPECT_GT(resp, 0.39);
  EXPECT_LT(resp, 0.67);
  // Mean depth of each sensor recovered from the calibrated hydrostatic mean (0.175 m,
  // calibration within 1 mV x 8618 Pa/V / 9810 = 1 mm).
  for (const auto& ch : r["channels"]) EXPECT_NEAR(ch["mean_depth_m"].get<double>(), 0.175, 1e-3);
  // The steady window excludes the 10 s ramps.
  EXPECT_GE(r["window_s"][0].get<double>(), 8.0);
  EXPECT_LE(r["window_s"][1].get<double>(), 112.0);
  // Uncertainties are positive and the errors are within a few of them.
  const double k_sd = r["wave_number_uncertainty_rad_per_m"], a_sd = r["amplitude_uncertainty_m"];
  EXPECT_GT(k_sd, 0.0);
  EXPECT_GT(a_sd, 0.0);
  EXPECT_LT(std::abs(r["wave_number_rad_per_m"].get<double>() -
                     o.truth["wave_number_rad_per_m"].get<double>()),
            5 * k_sd);
  // Keys of the DESIGN.md contract.
  for (const char* key : {"frequency_hz",
                          "period_s",
                          "wave_number_rad_per_m",
                          "wave_number_dispersion_rad_per_m",
                          "wave_number_deep_rad_per_m",
                          "wave_number_array_rad_per_m",
                          "wavelength_m",
                          "kh",
                          "amplitude_m",
                          "wave_height_m",
                          "reflected_amplitude_m",
                          "reflection_coefficient",
                          "steepness_ak",
                          "channels",
                          "warnings",
                          "window_s",
                          "harmonics",
                          "statistics",
                          "k_residual",
                          "wave_number_uncertainty_rad_per_m",
                          "amplitude_uncertainty_m"}) {
    EXPECT_TRUE(r.contains(key)) << key;
  }
  // The 2 % free second harmonic is seen (as measured at the sensor, not amplified).
  EXPECT_GT(r["harmonics"][0]["ratio_to_fundamental"].get<double>(), 0.0);
  // Statistics of the reconstructed surface: a regular wave of height ~2 A (reflection
  // 8 % and the 2nd harmonic modulate it by about 10 %).
  EXPECT_NEAR(r["statistics"]["h_mean_m"].get<double>(), 2 * o.truth["amplitude_m"].get<double>(),
              0.15 * 2 * o.truth["amplitude_m"].get<double>());
  EXPECT_NEAR(r["statistics"]["t_z_s"].get<double>(), 1 / 0.86, 0.01);
}

TEST(WavesCli, FewChannelsAndStaffsThroughTheCli) {
  // The full parameter sweep runs in process (test_pipeline_accuracy.cpp); here two cases
  // go through both executables: wave staffs, and 3 uneven pressure sensors in pascal.
  {
    ScratchDir dir;
    expect_accurate(
        synth_and_analyse(dir, "--kind elevation --x-m 12,12.21,12.47,12.6,12.93 --reflection 0.3"),
        "staffs");
  }
  {
    ScratchDir dir;
    expect_accurate(
        synth_and_analyse(dir,
                          "--x-m 12,12.3,12.75 --depth-m 0.1,0.175,0.25 --reflection 0.2 "
                          "--units pascal"),
        "three");
  }
}

TEST(WavesCli, SingleChannelFallsBackToDispersionWithWarning) {
  ScratchDir dir;
  Outcome o = synth_and_analyse(dir, "--x-m 12 --reflection 0 --units pascal");
  expect_accurate(o, "single", false);
  EXPECT_EQ(o.result["wave_number_source"], "dispersion");
  EXPECT_TRUE(o.result["wave_number_array_rad_per_m"].is_null());
  EXPECT_TRUE(o.result["reflection_coefficient"].is_null());
  bool warned = false;
  for (const auto& w : o.result["warnings"])
    warned = warned || w.get<std::string>().find("single channel") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(WavesCli, SensorAtTheSurfaceHasResponseOne) {
  // kh -> 0 and kh -> 1e3 run in process (test_pipeline_accuracy.cpp).
  ScratchDir dir;
  Outcome o = synth_and_analyse(dir, "--depth-m 0 --units metre");
  expect_accurate(o, "surface");
  for (const auto& ch : o.result["channels"])
    EXPECT_DOUBLE_EQ(ch["response_factor"].get<double>(), 1.0);
}

TEST(WavesCli, SteepWaveIsWarned) {
  ScratchDir dir;
  Outcome o = synth_and_analyse(dir, "--amplitude-m 0.14 --units metre");
  ASSERT_FALSE(o.result.is_null());
  bool warned = false;
  for (const auto& w : o.result["warnings"])
    warned = warned || w.get<std::string>().find("Miche") != std::string::npos;
  EXPECT_TRUE(warned) << o.result["warnings"].dump();
}

TEST(WavesCli, ConstantSignalExitsThree) {
  ScratchDir dir;
  const std::string run = dir.file("run");
  ASSERT_EQ(run_cli("synth waves -q --out " + run + " --amplitude-m 0.01 --units metre").exit_code,
            0);
  std::string csv = "time_s,ch1,ch2,ch3,ch4,ch5,ch6,ch7,ch8\n";
  for (int i = 0; i < 3000; ++i)
    csv += std::to_string(0.02 * i) + ",0.175,0.175,0.175,0.175,0.175,0.175,0.175,0.175\n";
  write_text(run + "/transducers.csv", csv);
  auto r = run_cli("waves " + run + " --json " + dir.file("w.json"));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("flat signal"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("w.json")));
}

TEST(WavesCli, BadInputExitsTwoNamingTheProblem) {
  ScratchDir dir;
  const std::string run = dir.file("run");
  ASSERT_EQ(run_cli("synth waves -q --out " + run + " --units metre --duration-s 60").exit_code, 0);
  const std::string yaml = read_text(run + "/run.yaml");
  const std::string csv = read_text(run + "/transducers.csv");
  const std::string out = dir.file("w.json");
  write_text(out, "previous");
  auto replace = [](std::string s, const std::string& from, const std::string& to) {
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
    return s;
  };
  // The CSV with cell `col` (0 = time_s) of file line `line` (1-based) replaced by `value`.
  auto set_cell = [&](int line, int col, const std::string& value) {
    std::size_t pos = 0;
    for (int i = 1; i < line; ++i) pos = csv.find('\n', pos) + 1;
    for (int c = 0; c < col; ++c) pos = csv.find(',', pos) + 1;
    const std::size_t end = csv.find_first_of(",\n", pos);
    std::string out = csv;
    out.replace(pos, end - pos, value);
    return out;
  };
  struct Case {
    std::string label, yaml, csv, fragment;
  };
  const Case cases[] = {
      {"count", replace(yaml, "x_m: [12", "x_m: [11, 12"), csv, "9 positions"},
      {"time", yaml, set_cell(10, 0, "0.1"), "line 10"},
      {"missing", replace(yaml, "file: transducers.csv", "file: nothere.csv"), csv, "nothere.csv"},
      {"units", replace(yaml, "units: metre", "units: furlong"), csv, "units"},
      {"staff_units",
       replace(replace(yaml, "units: metre", "units: pascal"), "kind: pressure", "kind: elevation"),
       csv, "transducers.units"},
      {"unknown", replace(yaml, "units: metre", "units: metre\n  colour: red"), csv, "colour"},
      {"below_bed", replace(yaml, "water_depth_m: 0.515", "water_depth_m: 0.1"), csv, "depth_m"},
      {"negative", replace(yaml, "water_depth_m: 0.515", "water_depth_m: -0.5"), csv,
       "water_depth_m"},
      {"huge", yaml, set_cell(20, 3, "1e9"), "line 20, column 'ch3'"},
      {"malformed", yaml, set_cell(30, 2, "abc"), "line 30"},
  };
  for (const auto& c : cases) {
    write_text(run + "/run.yaml", c.yaml);
    write_text(run + "/transducers.csv", c.csv);
    auto r = run_cli("waves " + run + " --json " + out);
    EXPECT_EQ(r.exit_code, 2) << c.label << "\n" << r.err;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << c.label << "\n" << r.err;
    EXPECT_EQ(read_text(out), "previous") << c.label;
  }
}

TEST(WavesCli, SynthKeepsOtherWritersKeys) {
  ScratchDir dir;
  const std::string run = dir.file("run");
  std::filesystem::create_directories(run);
  write_text(run + "/truth.json",
             R"({"thickness": {"equilibrium_thickness_m": 0.02}, "waves": {"old": 1}})");
  write_text(run + "/run.yaml",
             "id: keep\nwater_depth_m: 0.4\nvideo: {file: side_window.avi, camera: cam.yaml}\n");
  ASSERT_EQ(run_cli("synth waves -q --table1-run 3 --out " + run + " --calibration " +
                    source_path("calib/transducers.yaml"))
                .exit_code,
            0);
  json truth = json::parse(read_text(run + "/truth.json"));
  EXPECT_DOUBLE_EQ(truth["thickness"]["equilibrium_thickness_m"].get<double>(), 0.02);
  EXPECT_FALSE(truth["waves"].contains("old"));
  EXPECT_DOUBLE_EQ(truth["waves"]["frequency_hz"].get<double>(), 0.78);
  YAML::Node y = YAML::LoadFile(run + "/run.yaml");
  EXPECT_EQ(y["video"]["file"].as<std::string>(), "side_window.avi");
  EXPECT_EQ(y["id"].as<std::string>(), "run3");
  EXPECT_DOUBLE_EQ(y["water_depth_m"].as<double>(), 0.515);
  // The calibration path is relative to the run directory and resolves to the file.
  const auto cal = std::filesystem::path(run) / y["transducers"]["calibration"].as<std::string>();
  EXPECT_TRUE(std::filesystem::equivalent(cal, source_path("calib/transducers.yaml")));
}

TEST(WavesCli, WindowOptionAndPlot) {
  ScratchDir dir;
  Outcome o = synth_and_analyse(dir, "--units metre", "--window 20:80 --plot " + dir.file("w.png"));
  ASSERT_FALSE(o.result.is_null());
  EXPECT_EQ(o.result["window_source"], "option");
  EXPECT_NEAR(o.result["window_s"][0].get<double>(), 20.0, 0.02);
  // Cut to whole periods: at most one period shorter than asked.
  EXPECT_GT(o.result["window_s"][1].get<double>(), 80.0 - 1 / 0.86 - 0.02);
  EXPECT_NEAR(std::fmod(o.result["window_periods"].get<double>() + 0.5, 1.0), 0.5, 0.02);
  const std::string png = read_text(dir.file("w.png"));
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  auto bad = run_cli("waves " + dir.file("run") + " --window 80:20");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--window"), std::string::npos);
}
