// The bad-input battery for run.yaml, through the library (no command reads a run yet):
// missing, empty, truncated, binary-garbage and huge files, NaN/Inf values, wrong units,
// unknown keys and nonphysical values. Each must end in InputError naming the run file and
// the dotted key (the field the user has to fix), never another exception.

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "battery.hpp"
#include "core/error.hpp"
#include "core/run_file.hpp"
#include "support/cli.hpp"

using wavetank::InputError;
using wavetank::read_run;
using wavetank::testing::ScratchDir;
using wavetank::testing::write_text;

namespace {

// The DESIGN.md example with files that exist in the scratch directory.
const std::string kGoodRun = R"(id: run5
water_depth_m: 0.515
wave: {frequency_hz: 0.86, paddle_stroke: maximum}
transducers:
  file: transducers.csv
  units: volt
  calibration: calibration.yaml
  depth_m: 0.175
  x_m: [12.0, 12.2, 12.4]
floes: {shape: square, size_m: 0.05, thickness_m: 0.006, density_kg_m3: 900, friction: 0.3}
barrier_x_m: 15.0
)";

// "Huge" run.yaml: far beyond any hand-written run, quick to parse.
constexpr std::size_t kHugeBytes = 8u << 20;
// A transducer list far longer than any array (8-16 channels), still quick for yaml-cpp.
constexpr int kManyChannels = 20000;

class RunFileBattery : public ::testing::Test {
 protected:
  void SetUp() override {
    write_text(dir_.file("transducers.csv"), "time_s,p1,p2,p3\n0,0,0,0\n0.1,1,1,1\n");
    write_text(dir_.file("calibration.yaml"), "p1: {gain_pa_per_volt: 1000, offset_volt: 0}\n");
  }

  // The InputError message for `yaml` as run.yaml, or a failure if it was accepted.
  std::string refused(const std::string& yaml, const std::string& name) {
    write_text(dir_.file("run.yaml"), yaml);
    try {
      (void)read_run(dir_.path().string());
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), dir_.file("run.yaml")) << name;
      return e.what();
    }
    ADD_FAILURE() << name << ": accepted";
    return "";
  }

  void expect_refused(const std::string& yaml, const std::string& field, const std::string& name) {
    const std::string message = refused(yaml, name);
    EXPECT_NE(message.find(field), std::string::npos)
        << name << " must name " << field << ": " << message;
  }

  ScratchDir dir_;
};

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

}  // namespace

TEST_F(RunFileBattery, GoodRunIsTheBaseline) {
  write_text(dir_.file("run.yaml"), kGoodRun);
  const auto run = read_run(dir_.path().string());
  EXPECT_EQ(run.id, "run5");
  EXPECT_DOUBLE_EQ(run.water_depth_m, 0.515);
  ASSERT_TRUE(run.transducers.has_value());
  EXPECT_EQ(run.transducers->depth_m.size(), 3u);
}

TEST_F(RunFileBattery, MissingEmptyGarbageAndHugeFiles) {
  try {
    (void)read_run(dir_.file("absent.yaml"));
    ADD_FAILURE() << "a missing run file was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir_.file("absent.yaml"));
  }
  expect_refused("", "expected a YAML map", "empty file");  // an empty YAML is not a map
  expect_refused("# only a comment\n", "expected a YAML map", "comment only");
  std::mt19937 rng(8);
  std::string garbage(4096, '\0');
  for (auto& ch : garbage) ch = static_cast<char>(rng() & 0xff);
  (void)refused(garbage, "binary garbage");
  // Huge: a valid run followed by megabytes of text under an unknown key.
  expect_refused(kGoodRun + "padding: \"" + std::string(kHugeBytes, 'x') + "\"\n", "padding",
                 "huge file with an unknown key");
  expect_refused(std::string(kHugeBytes, '#') + "\n", "expected a YAML map", "huge comment");
  // Huge and valid: a long x_m list of one transducer per millimetre.
  std::string many = replace(kGoodRun, "x_m: [12.0, 12.2, 12.4]", "x_m: [");
  std::string xs;
  for (int i = 0; i < kManyChannels; ++i) xs += (i ? ", " : "") + std::to_string(i * 1e-3);
  many = replace(many, "x_m: [", "x_m: [" + xs + "]");
  write_text(dir_.file("run.yaml"), many);
  EXPECT_EQ(read_run(dir_.path().string()).transducers->x_m.size(),
            static_cast<std::size_t>(kManyChannels));
}

TEST_F(RunFileBattery, TruncatedAnywhereIsAValidRunOrAnInputError) {
  // Cut at every byte: a prefix may still be a valid run (ends after a complete line), but it
  // must never be anything but a RunSpec or an InputError naming the file.
  for (std::size_t n = 0; n < kGoodRun.size(); ++n) {
    write_text(dir_.file("run.yaml"), kGoodRun.substr(0, n));
    try {
      (void)read_run(dir_.path().string());
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), dir_.file("run.yaml")) << "cut at " << n;
    }
  }
  // Cuts that must be refused, with the field or line that is incomplete.
  expect_refused(kGoodRun.substr(0, kGoodRun.find("paddle_stroke")), "YAML syntax error",
                 "open flow map");
  expect_refused(kGoodRun.substr(0, kGoodRun.find("12.4]")), "YAML syntax error", "open flow list");
  expect_refused(kGoodRun.substr(0, kGoodRun.find("x_m")), "transducers.x_m", "missing x_m");
}

TEST_F(RunFileBattery, NaNInfWrongUnitsUnknownKeysAndNonphysicalValues) {
  struct Case {
    std::string from, to, field;
  };
  const std::vector<Case> cases = {
      {"water_depth_m: 0.515", "water_depth_m: .nan", "water_depth_m"},
      {"water_depth_m: 0.515", "water_depth_m: nan", "water_depth_m"},
      {"water_depth_m: 0.515", "water_depth_m: .inf", "water_depth_m"},
      {"water_depth_m: 0.515", "water_depth_m: 1e999", "water_depth_m"},
      {"water_depth_m: 0.515", "water_depth_m: -0.515", "water_depth_m"},
      {"water_depth_m: 0.515", "water_depth_m: 0", "water_depth_m"},
      {"water_depth_m: 0.515", "water_depth_m: 51500", "water_depth_m"},
      {"water_depth_m: 0.515", "water_depth_m: 0.515 m", "water_depth_m"},
      {"water_depth_m: 0.515", "water_depth_cm: 51.5", "water_depth"},
      {"water_depth_m: 0.515", "water_depth_m: [0.515]", "water_depth_m"},
      {"frequency_hz: 0.86", "frequency_hz: -0.86", "wave.frequency_hz"},
      {"frequency_hz: 0.86", "frequency_hz: .inf", "wave.frequency_hz"},
      {"frequency_hz: 0.86", "period_s: 1.16", "wave.period_s"},
      {"units: volt", "units: millivolt", "transducers.units"},
      {"units: volt", "units: volt\n  gain: 2", "transducers.gain"},
      {"depth_m: 0.175", "depth_m: .nan", "transducers.depth_m"},
      {"depth_m: 0.175", "depth_m: 0.6", "transducers.depth_m"},             // below the bed
      {"depth_m: 0.175", "depth_m: [0.175, 0.175]", "transducers.depth_m"},  // 2 for 3
      {"depth_m: 0.175", "depth_m: -0.1", "transducers.depth_m"},
      {"x_m: [12.0, 12.2, 12.4]", "x_m: []", "transducers.x_m"},
      {"x_m: [12.0, 12.2, 12.4]", "x_m: [12.0, .nan, 12.4]", "transducers.x_m[1]"},
      {"x_m: [12.0, 12.2, 12.4]", "x_m: [12.0, -.inf, 12.4]", "transducers.x_m[1]"},
      {"file: transducers.csv", "file: missing.csv", "transducers.file"},
      {"calibration: calibration.yaml", "calibration: none.yaml", "transducers.calibration"},
      {"density_kg_m3: 900", "density_kg_m3: 1100", "floes.density_kg_m3"},
      {"density_kg_m3: 900", "density_kg_m3: 0", "floes.density_kg_m3"},
      {"thickness_m: 0.006", "thickness_m: 0.06", "floes.thickness_m"},  // thicker than size
      {"size_m: 0.05", "size_m: .nan", "floes.size_m"},
      {"friction: 0.3", "friction: -0.3", "floes.friction"},
      {"friction: 0.3", "friction: 0.3, concentration: 0", "floes.concentration"},
      {"shape: square", "shape: hexagon", "floes.shape"},
      {"shape: square", "shape: square, colour: white", "floes.colour"},
      {"barrier_x_m: 15.0", "barrier_x_m: .inf", "barrier_x_m"},
      {"barrier_x_m: 15.0", "barrier_x_m: 15.0\nbarrier_y_m: 1", "barrier_y_m"},
      {"id: run5", "id: [run5]", "id"},
  };
  for (const auto& c : cases) {
    const std::string name = "'" + c.from + "' -> '" + c.to + "'";
    expect_refused(replace(kGoodRun, c.from, c.to), c.field, name);
  }
}
