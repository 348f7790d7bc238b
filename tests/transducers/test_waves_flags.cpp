// Issue 3 leftovers: the quality flags of `wavetank waves` on synthetic records (clipping,
// aliasing) and the steady window against a reflection that arrives late in the record.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "transducers/synth.hpp"

using wavetank::testing::read_text;
using wavetank::testing::run_cli;
using wavetank::testing::ScratchDir;
using wavetank::testing::source_path;
using wavetank::testing::write_text;

namespace {

nlohmann::json synth_and_analyse(const ScratchDir& dir, const std::string& name,
                                 const std::string& synth_args, const std::string& waves_args = "",
                                 const std::function<void(const std::string&)>& edit = {}) {
  const std::string run = dir.file(name);
  auto s = run_cli("synth waves --out " + run + " -q --calibration " +
                   source_path("calib/transducers.yaml") + " " + synth_args);
  EXPECT_EQ(s.exit_code, 0) << s.err;
  if (edit) edit(run + "/transducers.csv");
  auto w = run_cli("waves " + run + " -q --json " + dir.file(name + ".json") + " " + waves_args);
  EXPECT_EQ(w.exit_code, 0) << w.err;
  return nlohmann::json::parse(read_text(dir.file(name + ".json")));
}

bool warned(const nlohmann::json& r, const std::string& text) {
  for (const auto& w : r["warnings"]) {
    if (w.get<std::string>().find(text) != std::string::npos) return true;
  }
  return false;
}

// Rows of a transducer CSV: comment and header lines kept verbatim, data as numbers.
struct Csv {
  std::vector<std::string> head;
  std::vector<std::vector<double>> rows;
};

Csv read_csv(const std::string& path) {
  Csv c;
  std::istringstream in(read_text(path));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] == '#' || line.rfind("time_s", 0) == 0) {
      c.head.push_back(line);
      continue;
    }
    std::vector<double> row;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
    c.rows.push_back(row);
  }
  return c;
}

void write_csv(const std::string& path, const Csv& c) {
  std::ostringstream out;
  out.precision(10);
  for (const auto& h : c.head) out << h << '\n';
  for (const auto& r : c.rows) {
    for (std::size_t i = 0; i < r.size(); ++i) out << (i ? "," : "") << r[i];
    out << '\n';
  }
  write_text(path, out.str());
}

// Channel 2 saturates: its volts are clamped to the 10-90 % range of the record, as an ADC or
// a sensor at its rated limit would (about 10 % of the samples at each extreme).
void clip_channel_2(const std::string& path) {
  Csv c = read_csv(path);
  std::vector<double> v;
  for (const auto& r : c.rows) v.push_back(r[2]);
  std::sort(v.begin(), v.end());
  const double lo = v[v.size() / 10], hi = v[v.size() * 9 / 10];
  for (auto& r : c.rows) r[2] = std::clamp(r[2], lo, hi);
  write_csv(path, c);
}

}  // namespace

TEST(WavesFlags, ClippingFlagsTheSaturatedChannelOnly) {
  ScratchDir dir;
  const auto clean = synth_and_analyse(dir, "clean", "--duration-s 120");
  EXPECT_FALSE(warned(clean, "clipped")) << clean["warnings"];
  const auto clipped = synth_and_analyse(dir, "clipped", "--duration-s 120", "", clip_channel_2);
  EXPECT_TRUE(warned(clipped, "channel ch2 looks clipped")) << clipped["warnings"];
  int flagged = 0;  // and no other channel
  for (const auto& w : clipped["warnings"])
    flagged += w.get<std::string>().find("looks clipped") != std::string::npos ? 1 : 0;
  EXPECT_EQ(flagged, 1) << clipped["warnings"];
}

TEST(WavesFlags, AliasingFlagsAtLowSampleRates) {
  ScratchDir dir;
  // 50 Hz: Nyquist far above the 3 fitted harmonics of 0.86 Hz, no flag.
  const auto fine = synth_and_analyse(dir, "r50", "--sample-rate-hz 50 --duration-s 200");
  EXPECT_FALSE(warned(fine, "aliasing")) << fine["warnings"];
  // 4 Hz: Nyquist 2 Hz is below the third harmonic (2.58 Hz): not fitted, flagged; the
  // fundamental is still measured (issue 3: f within 0.1 %).
  const auto coarse = synth_and_analyse(dir, "r4", "--sample-rate-hz 4 --duration-s 200");
  EXPECT_TRUE(warned(coarse, "harmonics above Nyquist")) << coarse["warnings"];
  EXPECT_FALSE(warned(coarse, "spectral power near Nyquist")) << coarse["warnings"];
  EXPECT_NEAR(coarse["frequency_hz"].get<double>(), 0.86, 0.001 * 0.86);
  // 1.85 Hz: the wave itself sits in the top 10 % of the band (0.86 of 0.925 Hz): the
  // near-Nyquist power hint fires.
  const auto edge = synth_and_analyse(dir, "r185", "--sample-rate-hz 1.85 --duration-s 300");
  EXPECT_TRUE(warned(edge, "spectral power near Nyquist")) << edge["warnings"];
  EXPECT_TRUE(warned(edge, "not fitted: aliasing possible")) << edge["warnings"];
  EXPECT_NEAR(edge["frequency_hz"].get<double>(), 0.86, 0.001 * 0.86);  // still below Nyquist
}

namespace {
// From t = arrival_s a reflection arrives (the same incident wave and noise: both records come
// from the same seed), as when the beach starts to reflect late in a long run. `reflected` is
// the run written with the reflection from the start.
std::function<void(const std::string&)> splice_reflection(const std::string& reflected,
                                                          double arrival_s) {
  return [=](const std::string& path) {
    const Csv after = read_csv(reflected + "/transducers.csv");
    Csv out = read_csv(path);
    for (std::size_t i = 0; i < out.rows.size(); ++i) {
      if (out.rows[i][0] >= arrival_s) out.rows[i] = after.rows[i];
    }
    write_csv(path, out);
  };
}

const double kPeriodS = 1.0 / 0.86;

// The window of a record whose reflection (truth Kr 0 before arrival_s) arrives late ends at
// the arrival: the block where the change is seen and the one before it are dropped, and the
// window is cut to whole periods, so it ends 1-3 periods before (or, for a block straddling the
// arrival whose change is still within the tolerance, at most one period after) the arrival.
// It still starts at the end of the 10 s ramp-up (the steady part starts at 10 s; the first
// block within the 10 % tolerance is at about 0.8 of the ramp): it does not shrink needlessly.
void expect_ends_at_arrival(const nlohmann::json& r, const nlohmann::json& truth,
                            double arrival_s) {
  EXPECT_GE(r["window_s"][0].get<double>(), 7.0) << r["window_s"];
  EXPECT_LE(r["window_s"][0].get<double>(), 10.0 + kPeriodS) << r["window_s"];
  EXPECT_LE(r["window_s"][1].get<double>(), arrival_s + kPeriodS) << r["window_s"];
  EXPECT_GE(r["window_s"][1].get<double>(), arrival_s - 3 * kPeriodS) << r["window_s"];
  EXPECT_EQ(r["window_source"], "steady_envelope");
  // Issue 3's accuracy targets against the truth inside the window (no reflection yet).
  const double k = truth["wave_number_rad_per_m"], a = truth["amplitude_m"];
  EXPECT_NEAR(r["wave_number_rad_per_m"].get<double>(), k, 0.005 * k);
  EXPECT_NEAR(r["amplitude_m"].get<double>(), a, 0.01 * a);
}

nlohmann::json truth_of(const ScratchDir& dir, const std::string& name) {
  return nlohmann::json::parse(read_text(dir.file(name + "/truth.json")))["waves"];
}

// A record of 300 s with a reflection of 0.5 arriving at arrival_s, on `synth_args`' sensors,
// analysed; its window is checked to end at the arrival. `reflected_k` gets the truth k.
nlohmann::json window_at_late_reflection(double arrival_s, const std::string& synth_args = "",
                                         double* reflected_k = nullptr) {
  ScratchDir dir;
  const std::string common = "--duration-s 300 " + synth_args;
  synth_and_analyse(dir, "reflected", common + " --reflection 0.5");
  const auto r = synth_and_analyse(dir, "late", common + " --reflection 0", "",
                                   splice_reflection(dir.file("reflected"), arrival_s));
  expect_ends_at_arrival(r, truth_of(dir, "late"), arrival_s);
  if (reflected_k) *reflected_k = truth_of(dir, "reflected")["wave_number_rad_per_m"];
  return r;
}

void expect_pattern_change(const nlohmann::json& r) {
  EXPECT_EQ(r["window_end_reason"], "pattern_change");
  EXPECT_TRUE(warned(r, "wave pattern across the channels changed")) << r["warnings"];
  // The reflected part after it is steady too (for 88-188 s): said, not analysed.
  EXPECT_TRUE(warned(r, "the record is steady again from")) << r["warnings"];
  ASSERT_TRUE(r["reflection_coefficient"].is_number());
  EXPECT_LT(r["reflection_coefficient"].get<double>(), 0.02);  // truth 0 inside the window
}
}  // namespace

// With the default 8-sensor array (12-13.4 m) the channel-averaged normalised envelope changes
// by only a few per cent when a reflection of 0.5 arrives (channels near nodes drop, near
// antinodes rise); each channel's complex amplitude changes by about 50 %, which ends the
// window (the previous envelope test ran it to the end: Kr read 0.25).
TEST(WavesFlags, SteadyWindowExcludesALateReflection) {
  expect_pattern_change(window_at_late_reflection(150.0));
}

TEST(WavesFlags, SteadyWindowEndsAtAnEarlyReflection) {
  expect_pattern_change(window_at_late_reflection(100.0));
}

TEST(WavesFlags, SteadyWindowEndsAtALaterReflection) {
  expect_pattern_change(window_at_late_reflection(200.0));
}

// No change of the reflection (none, or 0.5 from the start): the window keeps the whole
// steady record, 10-290 s, less the ramps' last 20 % and a period or two at each end, and ends
// at the paddle's ramp-down (every channel alike), with no warning about it.
TEST(WavesFlags, SteadyWindowKeepsASteadyRecordWhole) {
  ScratchDir dir;
  for (const char* reflection : {"0", "0.5"}) {
    const double kr = std::stod(reflection);
    const auto r = synth_and_analyse(dir, std::string("kr") + reflection,
                                     std::string("--duration-s 300 --reflection ") + reflection);
    EXPECT_LE(r["window_s"][0].get<double>(), 10.0 + kPeriodS) << r["window_s"];
    EXPECT_GE(r["window_s"][1].get<double>(), 290.0 - 3 * kPeriodS) << r["window_s"];
    EXPECT_LE(r["window_s"][1].get<double>(), 292.0) << r["window_s"];  // ramp-down excluded
    EXPECT_EQ(r["window_end_reason"], "amplitude_change");
    EXPECT_FALSE(warned(r, "wave pattern")) << r["warnings"];
    EXPECT_FALSE(warned(r, "steady again")) << r["warnings"];  // the ramp-down is not steady
    EXPECT_NEAR(r["reflection_coefficient"].get<double>(), kr, 0.02);
  }
}

// Wave staffs (elevation, metre) see the same change: the window ends at the arrival.
TEST(WavesFlags, SteadyWindowExcludesALateReflectionAtWaveStaffs) {
  expect_pattern_change(window_at_late_reflection(150.0, "--kind elevation --units metre"));
}

// One sensor: no pattern across channels, but its own envelope. At x = 12 m the reflection of
// 0.5 raises it to |1 + 0.5 e^{i(phi_R - phi_I - 2 k x)}| = 1.31 (checked below from the truth),
// far beyond the tolerance: the window ends there, as an amplitude change. (Where that modulus
// is 1, a single sensor cannot see the reflection at all: only its phase moves.)
TEST(WavesFlags, SteadyWindowOfOneSensorEndsAtALateReflection) {
  double k = 0.0;
  const auto r = window_at_late_reflection(150.0, "--x-m 12 --units pascal", &k);
  const wavetank::transducers::SynthOptions synth;  // its default phases
  const double turn = synth.reflection_phase_rad - synth.incident_phase_rad - 2.0 * k * 12.0;
  const double envelope = std::abs(std::complex<double>(1.0, 0.0) + 0.5 * std::polar(1.0, turn));
  EXPECT_GT(envelope, 1.25);  // the test's premise: a change the envelope shows
  EXPECT_EQ(r["window_end_reason"], "amplitude_change");
  EXPECT_TRUE(warned(r, "the record is steady again from")) << r["warnings"];
  EXPECT_TRUE(r["reflection_coefficient"].is_null());
}
