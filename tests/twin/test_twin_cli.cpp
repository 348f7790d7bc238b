// End to end: `wavetank twin` on scenes and a run directory; bad scene files exit 2 naming the
// key. (The rafting run is in test_twin_rafting.cpp.)

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "scene_helpers.hpp"
#include "support/cli.hpp"

using wavetank::testing::read_text;
using wavetank::testing::run_cli;
using wavetank::testing::ScratchDir;
using wavetank::testing::write_text;

namespace {

const char* kGood = R"(name: good
domain: {x_min_m: 14.2, barrier_x_m: 15.0, width_m: 0.2, water_depth_m: 0.515}
wave: {amplitude_m: 0.02, frequency_hz: 0.86, ramp_periods: 1}
floes: {shape: square, size_m: 0.05, thickness_m: 0.006, density_kg_m3: 900, collision_time_s: 0.02}
supply:
  initial: {concentration: 0.85, x_from_m: 14.25, x_to_m: 15.0}
hydrodynamics: {quadrature: 1}
run: {duration_s: 1.0}
probes: {points: 50, interval_s: 0.25}
)";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

}  // namespace

TEST(TwinCli, SceneRunsAndWritesTheContractKeys) {
  ScratchDir dir;
  write_text(dir.file("good.scene.yaml"), kGood);
  auto r = run_cli("twin " + dir.file("good.scene.yaml") + " -q --json " + dir.file("out.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(read_text(dir.file("out.json")));
  for (const char* key : {"equilibrium_thickness_m", "profile", "thickness_history", "boundary",
                          "boundary_speed_m_per_s", "drift_speed_m_per_s", "floes", "steps", "dt_s",
                          "wall_s", "warnings", "equilibrium_thickness_sd_m", "settings"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["profile"]["x_m"].size(), 50u);
  EXPECT_EQ(j["settings"]["dispersion"], "finite_depth");
}

TEST(TwinCli, BadSceneFilesExitTwoNamingTheKey) {
  ScratchDir dir;
  struct Case {
    std::string from, to, key;
  };
  const Case cases[] = {
      {"ramp_periods: 1", "ramp_periods: 1, colour: red", "wave.colour"},
      {"density_kg_m3: 900", "density_kg_m3: -900", "floes.density_kg_m3"},
      {"density_kg_m3: 900", "density_kg_m3: 1100", "floes.density_kg_m3"},
      {"collision_time_s: 0.02", "collision_time_s: 0.02, restitution: 1.5", "floes.restitution"},
      {"size_m: 0.05, ", "", "floes.size_m"},
      {"run: {duration_s: 1.0}", "run: {duration_s: 1.0, dt_s: 0.5}", "run.dt_s"},
      {"water_depth_m: 0.515", "water_depth_m: shallow", "domain.water_depth_m"},
      {"shape: square", "shape: hexagon", "floes.shape"},
  };
  for (const Case& c : cases) {
    write_text(dir.file("bad.scene.yaml"), replace(kGood, c.from, c.to));
    auto r = run_cli("twin " + dir.file("bad.scene.yaml") + " -q");
    EXPECT_EQ(r.exit_code, 2) << c.key << ": " << r.err;
    EXPECT_NE(r.err.find(c.key), std::string::npos) << c.key << ": " << r.err;
  }
}

TEST(TwinCli, RunDirectoryNeedsAnAmplitude) {
  ScratchDir dir;
  write_text(dir.file("run.yaml"),
             "id: r\nwater_depth_m: 0.515\nwave: {frequency_hz: 0.86}\n"
             "barrier_x_m: 15.0\n");
  auto r = run_cli("twin " + dir.path().string() + " -q");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--amplitude-m"), std::string::npos) << r.err;
}

// A run directory's preset may run on to its plateau (run.max_duration_s = 2 x its duration);
// --duration-s means exactly that long unless --max-duration-s says more, and a maximum below
// the duration is bad input (exit 2 naming the option).
TEST(TwinCli, DurationOptionsSetTheRunsEndAndItsMaximum) {
  ScratchDir dir;
  write_text(dir.file("run.yaml"),
             "id: r\nwater_depth_m: 0.515\nwave: {frequency_hz: 0.86}\n"
             "barrier_x_m: 15.0\nfloes: {size_m: 0.05, thickness_m: 0.006}\n");
  const std::string base = "twin " + dir.path().string() + " --amplitude-m 0.01 --fidelity low -q";
  auto r = run_cli(base + " --duration-s 0.5 --json " + dir.file("a.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto a = nlohmann::json::parse(read_text(dir.file("a.json")));
  EXPECT_EQ(a["settings"]["max_duration_s"].get<double>(), 0.5);
  r = run_cli(base + " --duration-s 0.5 --max-duration-s 0.75 --json " + dir.file("b.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto b = nlohmann::json::parse(read_text(dir.file("b.json")));
  EXPECT_EQ(b["settings"]["max_duration_s"].get<double>(), 0.75);
  r = run_cli(base + " --duration-s 0.5 --max-duration-s 0.25");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--max-duration-s"), std::string::npos) << r.err;
}

// A granular scene (dry spheres, no pile) has no plateau to run on to: --max-duration-s is
// refused for it (exit 2 naming the option), not ignored.
TEST(TwinCli, AGranularSceneRefusesAMaximumDuration) {
  ScratchDir dir;
  write_text(dir.file("g.scene.yaml"), wavetank::twin::testing::kGranularScene);
  const std::string base = "twin " + dir.file("g.scene.yaml") + " -q";
  auto r = run_cli(base + " --json " + dir.file("g.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli(base + " --max-duration-s 0.02");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--max-duration-s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("granular"), std::string::npos) << r.err;
}
