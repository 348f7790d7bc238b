#include <gtest/gtest.h>

#include <cstdlib>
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

TEST(SweepCli, MpirunTwoRanksSplitTheCases) {
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun not installed";
  ScratchDir dir;
  write_cases(dir);
  const std::string out = dir.file("out");
  const std::string command = "mpirun -np 2 --oversubscribe --allow-run-as-root '" +
                              std::string(WAVETANK_EXE) + "' sweep -q " + dir.file("cases.yaml") +
                              " --out " + out + " > " + dir.file("mpi.log") + " 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_EQ(status, 0) << read_text(dir.file("mpi.log"));
  // Case i ran on rank i mod 2: cases a and c on rank 0, b on rank 1.
  EXPECT_EQ(nlohmann::json::parse(read_text(out + "/cases/a.json"))["rank"], 0);
  EXPECT_EQ(nlohmann::json::parse(read_text(out + "/cases/b.json"))["rank"], 1);
  EXPECT_EQ(nlohmann::json::parse(read_text(out + "/cases/c.json"))["rank"], 0);
  EXPECT_EQ(count_lines(read_text(out + "/results.csv")), 4);
}
