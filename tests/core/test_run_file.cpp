#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/run_file.hpp"
#include "support/cli.hpp"

using wavetank::InputError;
using wavetank::read_run;
using wavetank::testing::ScratchDir;
using wavetank::testing::write_text;

namespace {

const char* kRun = R"(id: run5
water_depth_m: 0.515
wave: {frequency_hz: 0.86, paddle_stroke: maximum}
transducers:
  file: transducers.csv
  units: pascal
  depth_m: 0.175
  x_m: [12.0, 12.2]
floes: {shape: square, size_m: 0.05, thickness_m: 0.006, density_kg_m3: 900, friction: 0.3}
barrier_x_m: 15.0
)";

std::string error_for(const ScratchDir& dir, const std::string& yaml) {
  write_text(dir.file("run.yaml"), yaml);
  try {
    read_run(dir.path().string());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(RunFile, ReadsTheDesignExample) {
  ScratchDir dir;
  write_text(dir.file("run.yaml"), kRun);
  write_text(dir.file("transducers.csv"), "time_s,a,b\n0,0,0\n");
  auto run = read_run(dir.path().string());
  EXPECT_EQ(run.id, "run5");
  EXPECT_DOUBLE_EQ(run.water_depth_m, 0.515);
  ASSERT_TRUE(run.transducers);
  EXPECT_EQ(run.transducers->depth_m.size(), 2u);
  EXPECT_DOUBLE_EQ(run.transducers->depth_m[1], 0.175);
  EXPECT_EQ(run.transducers->file, dir.file("transducers.csv"));
  EXPECT_DOUBLE_EQ(run.floes.friction, 0.3);
  EXPECT_FALSE(run.video);
}

TEST(RunFile, RejectsUnknownKeysAndNonphysicalValues) {
  ScratchDir dir;
  write_text(dir.file("transducers.csv"), "time_s,a,b\n0,0,0\n");
  std::string base = kRun;
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = base;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  std::string e = error_for(dir, base + "colour: red\n");
  EXPECT_NE(e.find("colour"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  e = error_for(dir, replaced("water_depth_m: 0.515", "water_depth_m: -1"));
  EXPECT_NE(e.find("water_depth_m"), std::string::npos) << e;
  e = error_for(dir, replaced("depth_m: 0.175", "depth_m: 0.6"));
  EXPECT_NE(e.find("transducers.depth_m"), std::string::npos) << e;
  EXPECT_NE(e.find("above the bed"), std::string::npos) << e;
  e = error_for(dir, replaced("density_kg_m3: 900", "density_kg_m3: 1100"));
  EXPECT_NE(e.find("floes.density_kg_m3"), std::string::npos) << e;
  e = error_for(dir, replaced("units: pascal", "units: psi"));
  EXPECT_NE(e.find("transducers.units"), std::string::npos) << e;
  e = error_for(dir, replaced("units: pascal", "units: volt"));
  EXPECT_NE(e.find("transducers.calibration"), std::string::npos) << e;
  e = error_for(dir, replaced("file: transducers.csv", "file: nope.csv"));
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
  e = error_for(dir, replaced("depth_m: 0.175", "depth_m: [0.1, 0.1, 0.1]"));
  EXPECT_NE(e.find("expected one or 2"), std::string::npos) << e;
}

TEST(RunFile, MissingRunFile) {
  ScratchDir dir;
  EXPECT_THROW(read_run(dir.path().string()), InputError);
}
