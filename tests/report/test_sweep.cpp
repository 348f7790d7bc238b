#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "core/error.hpp"
#include "report/sweep.hpp"
#include "support/cli.hpp"
#include "theory/fit_table.hpp"
#include "twin/scene.hpp"

namespace r = wavetank::report;
using wavetank::testing::read_text;
using wavetank::testing::ScratchDir;
using wavetank::testing::write_text;

namespace {

// Scene file i ("c<i>.scene.yaml", content "x: <i>").
std::string write_scene(const ScratchDir& dir, int i) {
  const std::string index = std::to_string(i);
  std::string name = "c";
  name += index;
  name += ".scene.yaml";
  write_text(dir.file(name), "x: " + index + "\n");
  return name;
}

// Three scene files and a CASES.yaml; the fake runner returns h = 0.1 * (index + 1).
std::vector<r::SweepCase> make_cases(const ScratchDir& dir) {
  for (int i = 0; i < 3; ++i) write_scene(dir, i);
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
  auto rank1 = r::run_sweep(cases, out, {1, 2, "test", ""}, runner, row);
  EXPECT_EQ(rank1.ran, 1u);  // case 1 of 0..2
  EXPECT_EQ(rank1.other_ranks, 2u);
  EXPECT_FALSE(rank1.table_written);
  auto rank0 = r::run_sweep(cases, out, {0, 2, "test", ""}, runner, row);
  EXPECT_EQ(rank0.ran, 2u);
  EXPECT_TRUE(rank0.table_written);
}

// Two ranks of one launch, run side by side: the rank that drew a long case (it returns only
// once the other rank has run three cases) leaves every other case to the free rank. Under the
// round robin the free rank would run two, and the long case would wait out its 20 s.
TEST(Sweep, RanksOfOneLaunchClaimTheNextCaseWhenFree) {
  ScratchDir dir;
  std::string list = "cases:\n";
  for (int i = 0; i < 4; ++i) list += "  - {scene: " + write_scene(dir, i) + "}\n";
  write_text(dir.file("cases.yaml"), list);
  const auto cases = r::read_cases(dir.file("cases.yaml"));
  const std::string out = dir.file("out");
  std::mutex m;
  std::condition_variable cv;
  int short_done = 0;
  bool long_drawn = false, long_waited_out = false;
  auto runner = [&](const r::SweepCase&) {
    std::unique_lock lock(m);
    if (!long_drawn) {  // the first case drawn is the long one
      long_drawn = true;
      long_waited_out =
          !cv.wait_for(lock, std::chrono::seconds(20), [&] { return short_done == 3; });
    } else {
      ++short_done;
      cv.notify_all();
    }
    return nlohmann::json{{"h", 0.5}};
  };
  r::SweepOutcome outcome[2];
  std::thread ranks[2];
  for (int k = 0; k < 2; ++k) {
    ranks[k] = std::thread([&, k] {
      outcome[k] = r::run_sweep(cases, out, {k, 2, "test", "launch-1"}, runner, row);
    });
  }
  for (auto& t : ranks) t.join();
  EXPECT_FALSE(long_waited_out) << "the free rank did not take the other three cases";
  std::multiset<std::string> ran;
  for (const auto& o : outcome) {
    ran.insert(o.ran_cases.begin(), o.ran_cases.end());
    EXPECT_EQ(o.ran + o.other_ranks + o.skipped, 4u);
    EXPECT_EQ(o.summary["distribution"], "claims");
  }
  EXPECT_EQ(ran, (std::multiset<std::string>{"c0", "c1", "c2", "c3"}));  // each exactly once
  EXPECT_EQ(std::min(outcome[0].ran, outcome[1].ran), 1u);
  EXPECT_TRUE(outcome[0].table_written || outcome[1].table_written);
  EXPECT_FALSE(std::filesystem::exists(out + "/claims"));  // removed with the table
}

// A claim holds a case only within its launch: a failed case's claim keeps another rank of the
// same launch off it, and a later launch runs it.
TEST(Sweep, ClaimsHoldACaseOnlyWithinTheirLaunch) {
  ScratchDir dir;
  const auto cases = make_cases(dir);
  const std::string out = dir.file("out");
  auto fails_c1 = [](const r::SweepCase& c) {
    if (c.name == "c1") throw wavetank::NumericalError("blew up", "case c1");
    return nlohmann::json{{"h", 0.5}};
  };
  auto first = r::run_sweep(cases, out, {0, 2, "test", "launch-1"}, fails_c1, row);
  EXPECT_EQ(first.ran, 2u);
  EXPECT_EQ(first.failed, 1u);
  EXPECT_EQ(first.ran_cases, (std::vector<std::string>{"c0", "c1", "third"}));
  int calls = 0;
  auto counts = [&](const r::SweepCase&) {
    ++calls;
    return nlohmann::json{{"h", 0.5}};
  };
  auto other_rank = r::run_sweep(cases, out, {1, 2, "test", "launch-1"}, counts, row);
  EXPECT_EQ(calls, 0);
  EXPECT_EQ(other_rank.skipped, 2u);
  EXPECT_EQ(other_rank.other_ranks, 1u);  // c1: claimed in this launch
  EXPECT_FALSE(other_rank.table_written);
  auto next_launch = r::run_sweep(cases, out, {1, 2, "test", "launch-2"}, counts, row);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(next_launch.ran_cases, (std::vector<std::string>{"c1"}));
  EXPECT_TRUE(next_launch.table_written);
}

TEST(Sweep, DetectsRankFromLauncherEnvironment) {
  ::setenv("OMPI_COMM_WORLD_RANK", "1", 1);
  ::setenv("OMPI_COMM_WORLD_SIZE", "4", 1);
  ::unsetenv("PMIX_NAMESPACE");
  ::unsetenv("OMPI_MCA_ess_base_jobid");
  ::unsetenv("WAVETANK_SWEEP_LAUNCH");
  auto info = r::detect_rank();
  EXPECT_EQ(info.rank, 1);
  EXPECT_EQ(info.size, 4);
  EXPECT_EQ(info.launch, "");  // no job id: the round robin
  ::setenv("PMIX_NAMESPACE", "1974272001", 1);
  ::setenv("OMPI_MCA_orte_hnp_uri", "1974272000.0;tcp://192.0.2.2:56011", 1);
  EXPECT_EQ(r::detect_rank().launch, "ompi:1974272001:1974272000.0;tcp://192.0.2.2:56011");
  ::setenv("WAVETANK_SWEEP_LAUNCH", "mine", 1);
  EXPECT_EQ(r::detect_rank().launch, "mine");
  ::setenv("OMPI_COMM_WORLD_RANK", "9", 1);  // rank >= size: not trusted
  EXPECT_EQ(r::detect_rank().size, 1);
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE", "PMIX_NAMESPACE",
                           "OMPI_MCA_orte_hnp_uri", "WAVETANK_SWEEP_LAUNCH"})
    ::unsetenv(name);
  ::setenv("SLURM_PROCID", "0", 1);
  ::setenv("SLURM_NTASKS", "2", 1);
  ::setenv("SLURM_JOB_ID", "4242", 1);
  ::setenv("SLURM_STEP_ID", "3", 1);
  info = r::detect_rank();
  EXPECT_EQ(info.source, "SLURM_PROCID");
  EXPECT_EQ(info.launch, "slurm:4242.3");
  for (const char* name : {"SLURM_PROCID", "SLURM_NTASKS", "SLURM_JOB_ID", "SLURM_STEP_ID"})
    ::unsetenv(name);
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

TEST(Sweep, ItsTableFeedsTheFieldFitWithNamesAndPlateauFlags) {
  // The table the sweep writes (text `name` column included) is what `campaign --field` and
  // `fit` read: the three rows come back with their thicknesses, the plateau flag as 1 / 0.
  ScratchDir dir;
  auto cases = make_cases(dir);
  auto runner = [](const r::SweepCase& c) {
    return nlohmann::json{{"h", c.name == "c0"   ? 0.2
                                : c.name == "c1" ? 0.4
                                                 : 0.6},
                          {"reached", c.name != "c1"}};
  };
  auto row_with_plateau = [](const r::SweepCase& c, const nlohmann::json& result) {
    nlohmann::json out = row(c, result);
    out["equilibrium_reached"] = result["reached"];
    out["steps"] = 100;  // every numeric column of the table must be filled to be read
    out["floes"] = 10;
    return out;
  };
  const std::string out = dir.file("out");
  ASSERT_TRUE(r::run_sweep(cases, out, {}, runner, row_with_plateau).table_written);
  const auto table = wavetank::theory::read_fit_table(out + "/results.csv");
  ASSERT_EQ(table.rows.size(), 3u);
  EXPECT_EQ(table.rows[1].thickness_m, 0.4);
  EXPECT_EQ(table.rows[0].amplitude_m, 1.5);  // wave_height_m 3 -> A = H / 2
  EXPECT_EQ(table.groups[2], "friction");
  const std::string csv = read_text(out + "/results.csv");
  EXPECT_NE(csv.find("c0,frictionless,3,80,1,0.2,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",1\nc1,"), std::string::npos) << csv;  // c0 reached its plateau
  EXPECT_NE(csv.find(",0\nthird,"), std::string::npos) << csv;
}

TEST(Sweep, ReducedFieldCasesKeepThePaperGradePhysics) {
  // sample_data/scenes/field_reduced/ (make_scenes.py): the same 27 names and groups as the
  // paper-grade cases, and per case Table 4's physics and the case's wave unchanged; only the
  // strip, the supply (closed cover), the duration and the numerics differ.
  const auto paper =
      r::read_cases(wavetank::testing::source_path("sample_data/scenes/field_cases.yaml"));
  const auto reduced = r::read_cases(
      wavetank::testing::source_path("sample_data/scenes/field_reduced/field_cases.yaml"));
  ASSERT_EQ(reduced.size(), paper.size());
  std::map<std::string, r::SweepCase> by_name;
  for (const auto& c : paper) by_name[c.name] = c;
  for (const auto& c : reduced) {
    ASSERT_TRUE(by_name.count(c.name)) << c.name;
    const auto& p = by_name[c.name];
    EXPECT_EQ(c.group, p.group) << c.name;
    const auto a = wavetank::twin::read_scene(p.scene_path);
    const auto b = wavetank::twin::read_scene(c.scene_path);
    EXPECT_EQ(b.wave.amplitude_m, a.wave.amplitude_m) << c.name;
    EXPECT_EQ(b.wave.frequency_hz, a.wave.frequency_hz) << c.name;
    EXPECT_EQ(b.domain.water_depth_m, a.domain.water_depth_m) << c.name;
    EXPECT_EQ(b.domain.width_m, a.domain.width_m) << c.name;
    EXPECT_EQ(b.domain.sides, a.domain.sides) << c.name;
    EXPECT_EQ(b.domain.barrier_x_m, a.domain.barrier_x_m) << c.name;
    EXPECT_EQ(b.floes.shape, a.floes.shape) << c.name;
    EXPECT_EQ(b.floes.size_m, a.floes.size_m) << c.name;
    EXPECT_EQ(b.floes.thickness_m, a.floes.thickness_m) << c.name;
    EXPECT_EQ(b.floes.density_kg_m3, a.floes.density_kg_m3) << c.name;
    EXPECT_EQ(b.floes.friction, a.floes.friction) << c.name;
    EXPECT_EQ(b.floes.restitution, a.floes.restitution) << c.name;
    EXPECT_EQ(b.floes.stiffness_n_per_m, a.floes.stiffness_n_per_m) << c.name;
    EXPECT_EQ(b.hydro.form_drag, a.hydro.form_drag) << c.name;
    EXPECT_EQ(b.hydro.skin_drag, a.hydro.skin_drag) << c.name;
    EXPECT_EQ(b.hydro.linear_damping, a.hydro.linear_damping) << c.name;
    EXPECT_EQ(b.hydro.drag_on, a.hydro.drag_on) << c.name;
    EXPECT_EQ(b.hydro.quadrature, a.hydro.quadrature) << c.name;
    // The reduction: closed cover from the start and from the feeder, a shorter strip and run.
    EXPECT_EQ(b.supply.initial_concentration, 1.0) << c.name;
    EXPECT_EQ(b.supply.feeder_concentration, 1.0) << c.name;
    EXPECT_TRUE(b.supply.feeder) << c.name;
    EXPECT_LT(b.domain.barrier_x_m - b.domain.x_min_m,
              0.2 * (a.domain.barrier_x_m - a.domain.x_min_m))
        << c.name;
    EXPECT_LT(b.run.duration_s, a.run.duration_s) << c.name;
  }
}
