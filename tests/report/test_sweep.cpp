#include <gtest/gtest.h>

#include <cstdlib>

#include "core/error.hpp"
#include "report/sweep.hpp"
#include "support/cli.hpp"

namespace r = wavetank::report;
using wavetank::testing::read_text;
using wavetank::testing::ScratchDir;
using wavetank::testing::write_text;

namespace {

// Three scene files and a CASES.yaml; the fake runner returns h = 0.1 * (index + 1).
std::vector<r::SweepCase> make_cases(const ScratchDir& dir) {
  for (int i = 0; i < 3; ++i)
    write_text(dir.file("c" + std::to_string(i) + ".scene.yaml"), "x: " + std::to_string(i) + "\n");
  write_text(dir.file("cases.yaml"),
             "cases:\n  - {scene: c0.scene.yaml, group: frictionless}\n  - {scene: c1.scene.yaml}\n"
             "  - {scene: c2.scene.yaml, name: third, group: friction}\n");
  return r::read_cases(dir.file("cases.yaml"));
}

nlohmann::json row(const r::SweepCase&, const nlohmann::json& result) {
  return {{"thickness_m", result["h"]},
          {"wave_height_m", 3.0},
          {"wavelength_m", 80.0},
          {"floe_diameter_m", 1.0}};
}

}  // namespace

TEST(Sweep, ReadsCasesWithNamesAndGroups) {
  ScratchDir dir;
  auto cases = make_cases(dir);
  ASSERT_EQ(cases.size(), 3u);
  EXPECT_EQ(cases[0].name, "c0");
  EXPECT_EQ(cases[0].group, "frictionless");
  EXPECT_EQ(cases[2].name, "third");
  write_text(dir.file("bad.yaml"), "cases:\n  - {scene: nope.yaml}\n");
  EXPECT_THROW(r::read_cases(dir.file("bad.yaml")), wavetank::InputError);
  write_text(dir.file("dup.yaml"),
             "cases:\n  - {scene: c0.scene.yaml}\n  - {scene: c0.scene.yaml}\n");
  EXPECT_THROW(r::read_cases(dir.file("dup.yaml")), wavetank::InputError);
  write_text(dir.file("typo.yaml"), "cases:\n  - {scene: c0.scene.yaml, grop: x}\n");
  EXPECT_THROW(r::read_cases(dir.file("typo.yaml")), wavetank::InputError);
}

TEST(Sweep, ResumesSkippingFinishedCasesAndRerunsChangedOnes) {
  ScratchDir dir;
  auto cases = make_cases(dir);
  int calls = 0;
  auto runner = [&](const r::SweepCase& c) {
    ++calls;
    if (c.name == "c1" && calls < 3) throw wavetank::NumericalError("blew up", "case c1");
    return nlohmann::json{{"h", 0.1 * (c.name == "c0" ? 1 : c.name == "c1" ? 2 : 3)}};
  };
  const std::string out = dir.file("out");
  auto first = r::run_sweep(cases, out, {}, runner, row);
  EXPECT_EQ(first.ran, 2u);
  EXPECT_EQ(first.failed, 1u);
  EXPECT_FALSE(first.table_written);  // c1 is not done
  auto second = r::run_sweep(cases, out, {}, runner, row);
  EXPECT_EQ(second.skipped, 2u);
  EXPECT_EQ(second.ran, 1u);
  ASSERT_TRUE(second.table_written);
  EXPECT_EQ(calls, 4);
  const std::string csv = read_text(out + "/results.csv");
  EXPECT_NE(csv.find("third,friction,3,80,1,0.3"), std::string::npos) << csv;
  // Changing a scene file invalidates only that case.
  write_text(dir.file("c2.scene.yaml"), "x: changed\n");
  auto third = r::run_sweep(cases, out, {}, runner, row);
  EXPECT_EQ(third.ran, 1u);
  EXPECT_EQ(third.skipped, 2u);
}

TEST(Sweep, RanksSplitTheCasesAndTheLastWritesTheTable) {
  ScratchDir dir;
  auto cases = make_cases(dir);
  auto runner = [](const r::SweepCase&) { return nlohmann::json{{"h", 0.5}}; };
  const std::string out = dir.file("out");
  auto rank1 = r::run_sweep(cases, out, {1, 2, "test"}, runner, row);
  EXPECT_EQ(rank1.ran, 1u);  // case 1 of 0..2
  EXPECT_EQ(rank1.other_ranks, 2u);
  EXPECT_FALSE(rank1.table_written);
  auto rank0 = r::run_sweep(cases, out, {0, 2, "test"}, runner, row);
  EXPECT_EQ(rank0.ran, 2u);
  EXPECT_TRUE(rank0.table_written);
}

TEST(Sweep, DetectsRankFromLauncherEnvironment) {
  ::setenv("OMPI_COMM_WORLD_RANK", "1", 1);
  ::setenv("OMPI_COMM_WORLD_SIZE", "4", 1);
  auto info = r::detect_rank();
  EXPECT_EQ(info.rank, 1);
  EXPECT_EQ(info.size, 4);
  ::setenv("OMPI_COMM_WORLD_RANK", "9", 1);  // rank >= size: not trusted
  EXPECT_EQ(r::detect_rank().size, 1);
  ::unsetenv("OMPI_COMM_WORLD_RANK");
  ::unsetenv("OMPI_COMM_WORLD_SIZE");
}

TEST(Sweep, ShippedFieldCasesAreThePapers27InTheirFrictionGroups) {
  const auto cases =
      r::read_cases(wavetank::testing::source_path("sample_data/scenes/field_cases.yaml"));
  ASSERT_EQ(cases.size(), 27u);  // PHYSICS.md section 5: 16 frictionless, 11 frictional
  int frictionless = 0, frictional = 0;
  for (const auto& c : cases) {
    const std::string scene = read_text(c.scene_path);
    const bool mu0 = scene.find("friction: 0.0\n") != std::string::npos;
    const bool mu035 = scene.find("friction: 0.35\n") != std::string::npos;
    EXPECT_NE(mu0, mu035) << c.scene_path;
    if (c.group == "frictionless") {
      ++frictionless;
      EXPECT_TRUE(mu0) << c.name;
    } else {
      ++frictional;
      EXPECT_EQ(c.group, "frictional");
      EXPECT_TRUE(mu035) << c.name;
    }
  }
  EXPECT_EQ(frictionless, 16);
  EXPECT_EQ(frictional, 11);
}
