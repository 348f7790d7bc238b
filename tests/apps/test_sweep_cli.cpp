#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

using wavetank::testing::read_text;
using wavetank::testing::run_cli;
using wavetank::testing::ScratchDir;
using wavetank::testing::write_text;

namespace {

// Two tiny tank-scale scenes (28 floes, 2 s): a sweep in well under a second per case.
void write_cases(const ScratchDir& dir) {
  const std::string scene =
      "domain: {x_min_m: 0.0, barrier_x_m: 1.0, width_m: 0.3, sides: periodic, water_depth_m: "
      "0.5}\n"
      "floes: {shape: square, size_m: 0.05, thickness_m: 0.006, density_kg_m3: 900}\n"
      "supply: {initial: {concentration: 0.5, x_from_m: 0.5, x_to_m: 1.0}}\n"
      "run: {duration_s: 2.0}\n";
  write_text(dir.file("a.scene.yaml"),
             "name: a\nwave: {amplitude_m: 0.010, frequency_hz: 1.0}\n" + scene);
  write_text(dir.file("b.scene.yaml"),
             "name: b\nwave: {amplitude_m: 0.015, frequency_hz: 1.0}\n" + scene);
  write_text(dir.file("c.scene.yaml"),
             "name: c\nwave: {amplitude_m: 0.020, frequency_hz: 1.0}\n" + scene);
  write_text(
      dir.file("cases.yaml"),
      "cases:\n  - {scene: a.scene.yaml, group: small}\n  - {scene: b.scene.yaml, group: small}\n"
      "  - {scene: c.scene.yaml, group: large}\n");
}

int count_lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

}  // namespace

TEST(SweepCli, RunsEveryCaseThenResumesWithoutRedoingAny) {
  ScratchDir dir;
  write_cases(dir);
  const std::string out = dir.file("out");
  auto first = run_cli("sweep " + dir.file("cases.yaml") + " --out " + out + " --json " +
                       dir.file("s1.json"));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  auto s1 = nlohmann::json::parse(read_text(dir.file("s1.json")));
  EXPECT_EQ(s1["ran"], 3);
  EXPECT_TRUE(s1["complete"]);
  const std::string csv = read_text(out + "/results.csv");
  EXPECT_EQ(count_lines(csv), 4) << csv;  // header + 3 cases
  // Wave height is 2 A, the wavelength the finite-depth value for 1 Hz in 0.5 m (1.513 m).
  EXPECT_NE(csv.find("a,small,0.02,1.51298"), std::string::npos) << csv;
  // results.json's rows carry each case's CPU and floe-steps (free + touching of its result).
  const auto results = nlohmann::json::parse(read_text(out + "/results.json"));
  double cpu = 0.0;
  for (const auto& row : results["cases"]) {
    const auto result = nlohmann::json::parse(
        read_text(out + "/cases/" + row["name"].get<std::string>() + ".json"))["result"];
    const auto& counts = result["floe_steps"];
    EXPECT_EQ(row["floe_steps"], counts["free"].get<double>() + counts["touching"].get<double>());
    EXPECT_GT(row["floe_steps"].get<double>(), 0.0);
    EXPECT_GT(row["case_cpu_s"].get<double>(), 0.0);
    cpu += row["case_cpu_s"].get<double>();
  }
  EXPECT_DOUBLE_EQ(results["total_case_cpu_s"].get<double>(), cpu);
  auto second = run_cli("sweep " + dir.file("cases.yaml") + " --out " + out + " --json " +
                        dir.file("s2.json"));
  ASSERT_EQ(second.exit_code, 0) << second.err;
  auto s2 = nlohmann::json::parse(read_text(dir.file("s2.json")));
  EXPECT_EQ(s2["ran"], 0);
  EXPECT_EQ(s2["skipped_finished"], 3);
  EXPECT_EQ(read_text(out + "/results.csv"), csv);
}

TEST(SweepCli, BadCasesFileExitsTwo) {
  ScratchDir dir;
  write_text(dir.file("cases.yaml"), "cases:\n  - {scene: missing.scene.yaml}\n");
  auto r = run_cli("sweep " + dir.file("cases.yaml") + " --out " + dir.file("out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cases[0].scene"), std::string::npos) << r.err;
}

// `mpirun -np 2 wavetank sweep` (issue 7): the launcher's OMPI_COMM_WORLD_RANK/SIZE give the
// ranks and its PMIX_NAMESPACE names the launch, so the ranks claim the cases as they come free;
// every case runs exactly once, whichever rank finds every case file written assembles the
// table (and removes the claims), and a second mpirun skips everything. `--mca plm isolated`
// launches the two local ranks without an ssh/rsh agent (containers, CI); as root OpenMPI needs
// --allow-run-as-root. Each rank writes its own summary (--json summary_<rank>.json).
TEST(SweepCli, MpirunTwoRanksRunEachCaseOnceAndOneTableIsAssembled) {
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "mpirun not installed (openmpi-bin, scripts/install-deps.sh)";
  }
  ScratchDir dir;
  write_cases(dir);
  const std::string out = dir.file("out");
  write_text(dir.file("rank.sh"), "exec '" + std::string(WAVETANK_EXE) + "' sweep -q '" +
                                      dir.file("cases.yaml") + "' --out '" + out + "' --json '" +
                                      dir.file("pass") +
                                      "'\"$1\"_\"$OMPI_COMM_WORLD_RANK\".json\n");
  auto mpirun = [&](const std::string& pass) {
    const std::string command =
        "mpirun --mca plm isolated -np 2 --oversubscribe --allow-run-as-root sh '" +
        dir.file("rank.sh") + "' " + pass + " > '" + dir.file("mpi.log") + "' 2>&1";
    return std::system(command.c_str());
  };
  auto summary = [&](const std::string& pass, int rank) {
    return nlohmann::json::parse(
        read_text(dir.file("pass" + pass + "_" + std::to_string(rank) + ".json")));
  };

  ASSERT_EQ(mpirun("1"), 0) << read_text(dir.file("mpi.log"));
  const nlohmann::json r0 = summary("1", 0), r1 = summary("1", 1);
  for (const auto* s : {&r0, &r1}) {
    EXPECT_EQ((*s)["ranks"], 2);
    EXPECT_EQ((*s)["rank_source"], "OMPI_COMM_WORLD_RANK");
    EXPECT_EQ((*s)["failed"], 0);
    // A rank that saw every case finished wrote the table, and says so.
    EXPECT_EQ((*s)["complete"].get<bool>(), s->contains("results_csv")) << s->dump();
  }
  EXPECT_EQ(r0["rank"], 0);
  EXPECT_EQ(r1["rank"], 1);
  // Exactly once: each case is in one rank's ran_cases, and its file names that rank.
  std::map<std::string, int> ran_by;
  for (int rank : {0, 1}) {
    const nlohmann::json& s = rank == 0 ? r0 : r1;
    EXPECT_EQ(s["distribution"], "claims") << s.dump();
    EXPECT_NE(s["launch"], "") << s.dump();
    // Each case was run here, claimed by the other rank, or found finished by it already.
    EXPECT_EQ(
        s["ran"].get<int>() + s["on_other_ranks"].get<int>() + s["skipped_finished"].get<int>(), 3)
        << s.dump();
    for (const auto& name : s["ran_cases"]) {
      EXPECT_TRUE(ran_by.emplace(name.get<std::string>(), rank).second) << name << " ran twice";
    }
  }
  EXPECT_EQ(r0["launch"], r1["launch"]);
  ASSERT_EQ(ran_by.size(), 3u);
  for (const auto& [name, rank] : ran_by) {
    EXPECT_EQ(nlohmann::json::parse(read_text(out + "/cases/" + name + ".json"))["rank"], rank);
  }
  // The rank finishing last sees every case file (each rank writes its cases before it
  // looks), so at least one rank assembled the table.
  EXPECT_TRUE(r0["complete"].get<bool>() || r1["complete"].get<bool>());
  EXPECT_FALSE(std::filesystem::exists(out + "/claims"));
  const std::string csv = read_text(out + "/results.csv");
  ASSERT_EQ(count_lines(csv), 4) << csv;  // header + 3 cases, in case order
  EXPECT_EQ(csv.find("\na,small,"), csv.find('\n')) << csv;
  EXPECT_NE(csv.find("\nb,small,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nc,large,"), std::string::npos) << csv;
  const auto results = nlohmann::json::parse(read_text(out + "/results.json"));
  ASSERT_EQ(results["cases"].size(), 3u);
  EXPECT_EQ(results["cases"][1]["name"], "b");

  // Again under mpirun: nothing runs, and both ranks now find every case finished and write
  // the same table at the same time (atomic renames of per-process temporaries): same bytes,
  // no temporaries left behind.
  ASSERT_EQ(mpirun("2"), 0) << read_text(dir.file("mpi.log"));
  for (int rank : {0, 1}) {
    const nlohmann::json s = summary("2", rank);
    EXPECT_EQ(s["ran"], 0) << s.dump();
    EXPECT_EQ(s["skipped_finished"], 3) << s.dump();  // every rank looks at every case
    EXPECT_TRUE(s["complete"]) << s.dump();
  }
  EXPECT_EQ(read_text(out + "/results.csv"), csv);
  for (const auto& e : std::filesystem::directory_iterator(out)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}
