// Faults (issue 8): a `wavetank twin` run killed with SIGKILL resumes from its last checkpoint
// and ends with the same numbers as an uninterrupted run; damaged, truncated, foreign and
// old-format checkpoints are refused with exit 2 naming the file.
//
// The child is a real process (posix_spawn) killed at delays drawn from a fixed seed as
// fractions of the uninterrupted run's wall time measured in the same test, so the kills land
// at different points of the run on any machine load. A kill that comes after the child has
// already finished is retried with half the delay (it would test nothing).

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "battery.hpp"
#include "support/cli.hpp"

extern char** environ;

namespace {

using wavetank::testing::read_text;
using wavetank::testing::run_cli;
using wavetank::testing::ScratchDir;
using wavetank::testing::write_text;
namespace fs = std::filesystem;

// 28 floes in a 1 m tank section, 8 s at 1 Hz (34,680 steps under the join face law, 24,523
// under the centroid one): 1-4 s of wall time.
constexpr double kDurationS = 8.0;
const char* const kScene =
    "name: kill\n"
    "wave: {amplitude_m: 0.015, frequency_hz: 1.0}\n"
    "domain: {x_min_m: 0.0, barrier_x_m: 1.0, width_m: 0.3, sides: periodic, water_depth_m: "
    "0.5}\n"
    "floes: {shape: square, size_m: 0.05, thickness_m: 0.006, density_kg_m3: 900}\n"
    "supply: {initial: {concentration: 0.5, x_from_m: 0.5, x_to_m: 1.0}}\n"
    "run: {duration_s: 8.0}\n";

pid_t spawn_wavetank(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> all = {WAVETANK_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, WAVETANK_EXE, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

// The result without what legitimately differs between runs (wall time).
nlohmann::json comparable(const std::string& path) {
  nlohmann::json j = nlohmann::json::parse(read_text(path));
  j.erase("wall_s");
  return j;
}

// Simulated time stored in a checkpoint (first double of the simulation block, after the two
// text lines and the three-word header), -1 if unreadable.
double checkpoint_time_s(const std::string& path) {
  const std::string data = read_text(path);
  const auto first = data.find('\n');
  const auto second = first == std::string::npos ? first : data.find('\n', first + 1);
  if (second == std::string::npos || second + 1 + 24 + 8 > data.size()) return -1.0;
  double t = 0;
  std::memcpy(&t, data.data() + second + 1 + 24, sizeof t);
  return t;
}

struct Kill {
  bool killed = false;
  double checkpoint_t_s = -1.0;
};

// Starts the run (resuming from `ckpt` if `resume`), waits for a checkpoint to exist, then
// `delay_s` more, and SIGKILLs it. Retries with half the delay if the child finished first.
Kill start_and_kill(const ScratchDir& dir, const std::string& ckpt, bool resume, double delay_s,
                    const std::string& tag) {
  for (int attempt = 0; attempt < 6; ++attempt, delay_s *= 0.5) {
    if (!resume) fs::remove(ckpt);
    std::vector<std::string> args = {"twin",
                                     dir.file("kill.scene.yaml"),
                                     "--threads",
                                     "1",
                                     "-q",
                                     "--checkpoint",
                                     ckpt,
                                     "--every",
                                     "0.25",
                                     "--json",
                                     dir.file("killed-" + tag + ".json")};
    const auto before = fs::exists(ckpt) ? fs::last_write_time(ckpt) : fs::file_time_type::min();
    if (resume) args.insert(args.end(), {"--resume", ckpt});
    const pid_t pid = spawn_wavetank(args, dir.file("killed-" + tag + ".log"));
    if (pid < 0) return {};
    int status = 0;
    bool exited = false;
    // Wait for a (new) checkpoint: the kill must leave something to resume from.
    while (!(fs::exists(ckpt) && fs::last_write_time(ckpt) != before)) {
      if (waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (!exited) {
      std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
      ::kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
    }
    if (WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) {
      return {true, checkpoint_time_s(ckpt)};
    }
    if (resume) return {};  // the resumed run finished: cannot retry from the same state
  }
  return {};
}

class KillResume : public ::testing::Test {
 protected:
  void SetUp() override {
    write_text(dir_.file("kill.scene.yaml"), kScene);
    const auto start = std::chrono::steady_clock::now();
    auto r = run_cli("twin " + dir_.file("kill.scene.yaml") + " --threads 1 -q --json " +
                     dir_.file("whole.json"));
    wall_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_EQ(r.exit_code, 0) << r.err;
    whole_ = comparable(dir_.file("whole.json"));
    ASSERT_EQ(whole_["steps"], 34680);
  }

  // Resumes from `ckpt` to the end and compares with the uninterrupted run.
  void resume_and_compare(const std::string& ckpt, const std::string& tag) {
    const std::string out = dir_.file("resumed-" + tag + ".json");
    auto r = run_cli("twin " + dir_.file("kill.scene.yaml") + " --threads 1 -q --resume " + ckpt +
                     " --checkpoint " + ckpt + " --every 0.25 --json " + out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json resumed = comparable(out);
    EXPECT_EQ(resumed, whole_) << "trial " << tag;
    // Say which part differs if anything does (the whole dump is unreadable).
    for (auto it = whole_.begin(); it != whole_.end(); ++it) {
      EXPECT_EQ(resumed[it.key()], it.value()) << "trial " << tag << ", key " << it.key();
    }
  }

  ScratchDir dir_;
  double wall_s_ = 0.0;
  nlohmann::json whole_;
};

TEST_F(KillResume, ThreeKillsAtSeededTimesResumeToTheUninterruptedResult) {
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> fraction(0.05, 0.6);
  std::vector<double> resumed_from;
  for (int trial = 0; trial < 3; ++trial) {
    const std::string tag = std::to_string(trial);
    const std::string ckpt = dir_.file("trial" + tag + ".ckpt");
    const Kill k = start_and_kill(dir_, ckpt, false, fraction(rng) * wall_s_, tag);
    ASSERT_TRUE(k.killed) << "trial " << tag << ": the run could not be killed before it ended";
    ASSERT_GT(k.checkpoint_t_s, 0.0);
    ASSERT_LT(k.checkpoint_t_s, kDurationS);
    resumed_from.push_back(k.checkpoint_t_s);
    // A kill between the writer's temporary and its rename may leave the temporary (the
    // checkpoint itself is whole: the resume below reads it); the resumed run's first
    // checkpoint removes a dead writer's temporaries.
    resume_and_compare(ckpt, tag);
    for (const auto& e : fs::directory_iterator(dir_.path())) {
      EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos)
          << "temporary left after the resumed run: " << e.path();
    }
  }
  std::cout << "[ kills   ] resumed from t = " << resumed_from[0] << ", " << resumed_from[1] << ", "
            << resumed_from[2] << " s of " << kDurationS << " s (uninterrupted run " << wall_s_
            << " s wall)\n";
}

TEST_F(KillResume, KilledTwiceResumingFromTheSameFile) {
  const std::string ckpt = dir_.file("chain.ckpt");
  const Kill first = start_and_kill(dir_, ckpt, false, 0.2 * wall_s_, "c1");
  ASSERT_TRUE(first.killed);
  // The resumed run keeps checkpointing into the same file and is killed again.
  const Kill second = start_and_kill(dir_, ckpt, true, 0.1 * wall_s_, "c2");
  if (second.killed) {
    EXPECT_GT(second.checkpoint_t_s, first.checkpoint_t_s);
  }
  resume_and_compare(ckpt, "chain");
}

// A finished checkpoint, then damaged copies of it: each refused with exit 2 naming the file.
TEST_F(KillResume, DamagedCheckpointsAreRefusedNamingTheFile) {
  const std::string good = dir_.file("good.ckpt");
  auto r = run_cli("twin " + dir_.file("kill.scene.yaml") +
                   " --threads 1 -q --duration-s 0.5 --checkpoint " + good + " --every 0.25");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string bytes = read_text(good);
  ASSERT_GT(bytes.size(), 1000u);
  const auto header_end = bytes.find('\n', bytes.find('\n') + 1) + 1;
  const std::string magic_line = bytes.substr(0, bytes.find('\n') + 1);  // this format's

  struct Case {
    std::string name, content, expect;
  };
  std::vector<Case> cases = {
      {"empty", "", "not a twin checkpoint"},
      {"garbage", std::string(4096, '\x9c'), "not a twin checkpoint"},
      {"magic only", magic_line, "truncated"},
      {"old version", "WAVETANK-TWIN-CHECKPOINT-1" + bytes.substr(bytes.find('\n')),
       "CHECKPOINT-1"},
      {"future version", "WAVETANK-TWIN-CHECKPOINT-9" + bytes.substr(bytes.find('\n')),
       "CHECKPOINT-9"},
      {"other scene", magic_line + "other" + bytes.substr(header_end - 1), "scene 'other'"},
      {"cut in the header", bytes.substr(0, header_end + 10), "truncated"},
      {"cut in the data", bytes.substr(0, bytes.size() / 2), "truncated"},
      {"last byte lost", bytes.substr(0, bytes.size() - 1), "truncated"},
      {"bytes appended", bytes + "xx", "corrupt"},
  };
  // Single flipped bits: in the sizes, early in the floe state, in the middle, in the RNG
  // state at the end. Without a checksum most of these would resume silently with wrong data.
  for (std::size_t at :
       {header_end + 3, header_end + 24 + 40, bytes.size() / 2, bytes.size() - 3}) {
    std::string flipped = bytes;
    flipped[at] = static_cast<char>(flipped[at] ^ 0x10);
    cases.push_back({"bit flipped at byte " + std::to_string(at), flipped, ""});
  }
  std::vector<std::string> args;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string path = dir_.file("bad" + std::to_string(i) + ".ckpt");
    write_text(path, cases[i].content);
    write_text(dir_.file("out" + std::to_string(i) + ".json"), wavetank::testing::kPreviousOutput);
    args.push_back("twin " + dir_.file("kill.scene.yaml") + " --threads 1 -q --resume " + path +
                   " --json " + dir_.file("out" + std::to_string(i) + ".json"));
  }
  args.push_back("twin " + dir_.file("kill.scene.yaml") + " -q --resume " +
                 dir_.file("missing.ckpt"));
  args.push_back("twin " + dir_.file("kill.scene.yaml") + " -q --resume " + dir_.path().string());
  const auto results = wavetank::testing::run_cli_all(args);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string path = dir_.file("bad" + std::to_string(i) + ".ckpt");
    EXPECT_EQ(results[i].exit_code, 2) << cases[i].name << ": " << results[i].err;
    EXPECT_NE(results[i].err.find(path), std::string::npos)
        << cases[i].name << ": " << results[i].err;
    EXPECT_NE(results[i].err.find(cases[i].expect), std::string::npos)
        << cases[i].name << ": " << results[i].err;
    EXPECT_EQ(read_text(dir_.file("out" + std::to_string(i) + ".json")),
              wavetank::testing::kPreviousOutput)
        << cases[i].name;
  }
  for (std::size_t i = cases.size(); i < results.size(); ++i) {
    EXPECT_EQ(results[i].exit_code, 2) << results[i].err;
  }
  EXPECT_NE(results[cases.size()].err.find("missing.ckpt"), std::string::npos);
}

}  // namespace

namespace {

// A sweep of three cases killed during its second case, then started again: the first case's
// file is not rewritten, the second and third run, and the table appears only at the end.
TEST(SweepRestart, KilledDuringTheSecondCaseRedoesOnlyUnfinishedCases) {
  ScratchDir dir;
  const std::string base =
      "domain: {x_min_m: 0.0, barrier_x_m: 1.0, width_m: 0.3, sides: periodic, water_depth_m: "
      "0.5}\n"
      "floes: {shape: square, size_m: 0.05, thickness_m: 0.006, density_kg_m3: 900}\n"
      "supply: {initial: {concentration: 0.5, x_from_m: 0.5, x_to_m: 1.0}}\n"
      "run: {duration_s: 3.0}\n";
  for (const char* n : {"a", "b", "c"}) {
    write_text(
        dir.file(std::string(n) + ".scene.yaml"),
        std::string("name: ") + n + "\nwave: {amplitude_m: 0.012, frequency_hz: 1.0}\n" + base);
  }
  write_text(dir.file("cases.yaml"),
             "cases:\n  - {scene: a.scene.yaml}\n  - {scene: b.scene.yaml}\n"
             "  - {scene: c.scene.yaml}\n");
  const std::string out = dir.file("out");
  const pid_t pid = spawn_wavetank(
      {"sweep", dir.file("cases.yaml"), "--out", out, "--threads", "1", "-q"}, dir.file("s.log"));
  ASSERT_GT(pid, 0);
  int status = 0;
  bool exited = false;
  while (!fs::exists(out + "/cases/a.json")) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_FALSE(exited) << read_text(dir.file("s.log"));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // into case b (~0.6 s long)
  ::kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep ended before the kill";
  ASSERT_FALSE(fs::exists(out + "/cases/b.json")) << "killed too late: b had finished";
  EXPECT_FALSE(fs::exists(out + "/results.csv"));
  for (const auto& e : fs::directory_iterator(out + "/cases")) {
    EXPECT_EQ(e.path().filename().string(), "a.json") << "partial file left by the kill";
  }
  const std::string a_before = read_text(out + "/cases/a.json");
  const auto a_time = fs::last_write_time(out + "/cases/a.json");

  auto r = run_cli("sweep " + dir.file("cases.yaml") + " --out " + out + " --threads 1 -q --json " +
                   dir.file("restart.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(read_text(dir.file("restart.json")));
  EXPECT_EQ(summary["ran"], 2);
  EXPECT_EQ(summary["skipped_finished"], 1);
  EXPECT_TRUE(summary["complete"]);
  EXPECT_EQ(read_text(out + "/cases/a.json"), a_before);
  EXPECT_EQ(fs::last_write_time(out + "/cases/a.json"), a_time);
  EXPECT_TRUE(fs::exists(out + "/cases/b.json"));
  EXPECT_TRUE(fs::exists(out + "/cases/c.json"));
  const std::string csv = read_text(out + "/results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4) << csv;

  // b after the restart equals b run alone (the kill did not leak state into the redo).
  auto alone = run_cli("twin " + dir.file("b.scene.yaml") + " --threads 1 -q --json " +
                       dir.file("b_alone.json"));
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  auto b_alone = nlohmann::json::parse(read_text(dir.file("b_alone.json")));
  auto b_sweep = nlohmann::json::parse(read_text(out + "/cases/b.json"))["result"];
  b_alone.erase("wall_s");
  b_sweep.erase("wall_s");
  EXPECT_EQ(b_sweep, b_alone);

  // A damaged case file (e.g. a disk error after the fact) is redone, not trusted.
  write_text(out + "/cases/c.json", "{\"name\": \"c\", \"res");
  auto again = run_cli("sweep " + dir.file("cases.yaml") + " --out " + out +
                       " --threads 1 -q --json " + dir.file("again.json"));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const auto s3 = nlohmann::json::parse(read_text(dir.file("again.json")));
  EXPECT_EQ(s3["ran"], 1);
  EXPECT_EQ(s3["skipped_finished"], 2);
  EXPECT_EQ(read_text(out + "/cases/a.json"), a_before);
}

// The case's checkpoint in DIR/cases ("" while it has none).
std::string case_checkpoint(const std::string& out) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out + "/cases", ec)) {
    if (e.path().extension() == ".ckpt") return e.path().string();
  }
  return "";
}

// A sweep with --checkpoint-every SIGKILLed in the middle of its one case, then started again:
// the case continues from its last checkpoint, and ends as the case run whole alone.
TEST(SweepRestart, AKilledCaseContinuesFromItsCheckpoint) {
  ScratchDir dir;
  write_text(dir.file("a.scene.yaml"),
             "name: a\nwave: {amplitude_m: 0.012, frequency_hz: 1.0}\n"
             "domain: {x_min_m: 0.0, barrier_x_m: 1.0, width_m: 0.3, sides: periodic, "
             "water_depth_m: 0.5}\n"
             "floes: {shape: square, size_m: 0.05, thickness_m: 0.006, density_kg_m3: 900}\n"
             "supply: {initial: {concentration: 0.5, x_from_m: 0.5, x_to_m: 1.0}}\n"
             "run: {duration_s: 12.0}\n");
  write_text(dir.file("cases.yaml"), "cases:\n  - {scene: a.scene.yaml}\n");
  const std::string out = dir.file("out");
  const std::string sweep =
      "sweep " + dir.file("cases.yaml") + " --out " + out + " --threads 1 -q --checkpoint-every 1";
  const pid_t pid = spawn_wavetank({"sweep", dir.file("cases.yaml"), "--out", out, "--threads", "1",
                                    "-q", "--checkpoint-every", "1"},
                                   dir.file("s.log"));
  ASSERT_GT(pid, 0);
  int status = 0;
  bool exited = false;
  while (case_checkpoint(out).empty()) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_FALSE(exited) << read_text(dir.file("s.log"));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // past the first checkpoints
  ::kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep ended before the kill";
  ASSERT_FALSE(fs::exists(out + "/cases/a.json")) << "killed too late: the case had finished";
  const std::string checkpoint = case_checkpoint(out);
  ASSERT_FALSE(checkpoint.empty());

  auto r = run_cli(sweep + " --json " + dir.file("restart.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(read_text(dir.file("restart.json")))["ran"], 1);
  const auto done = nlohmann::json::parse(read_text(out + "/cases/a.json"));
  EXPECT_TRUE(done["resumed"]);
  EXPECT_TRUE(case_checkpoint(out).empty()) << "the finished case's checkpoint was left";
  auto alone = run_cli("twin " + dir.file("a.scene.yaml") + " --threads 1 -q --json " +
                       dir.file("a_alone.json"));
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  auto a_alone = nlohmann::json::parse(read_text(dir.file("a_alone.json")));
  auto a_sweep = done["result"];
  a_alone.erase("wall_s");
  a_sweep.erase("wall_s");
  EXPECT_EQ(a_sweep, a_alone);

  // A damaged checkpoint is not trusted: the case starts again and ends the same.
  fs::remove(out + "/cases/a.json");
  write_text(checkpoint, "not a checkpoint");
  auto again = run_cli(sweep + " --json " + dir.file("again.json"));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const auto redone = nlohmann::json::parse(read_text(out + "/cases/a.json"));
  EXPECT_FALSE(redone["resumed"]);
  auto a_redone = redone["result"];
  a_redone.erase("wall_s");
  EXPECT_EQ(a_redone, a_alone);
}

}  // namespace

namespace {

// The result without wall times and the output directory (which differ between runs).
void strip_run_specific(nlohmann::json& j) {
  if (j.is_object()) {
    j.erase("wall_s");
    j.erase("out_dir");
    j.erase("cached_stages_reused");
    for (auto& [key, value] : j.items()) strip_run_specific(value);
  } else if (j.is_array()) {
    for (auto& value : j) strip_run_specific(value);
  }
}

// A campaign over two runs SIGKILLed once its first stage is cached, then started again:
// every stage cached before the kill is reused, none is half written, and the final results
// equal an uninterrupted campaign's (wall times aside).
TEST(CampaignRestart, KilledAfterItsFirstStagesReusesThemAndEndsTheSame) {
  ScratchDir dir;
  const std::string base = "campaign '" + wavetank::testing::source_path("sample_data") +
                           "' --runs run1 run2 --fidelity low --threads 1 -q";
  auto whole = run_cli(base + " --out '" + dir.file("whole") + "'");
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const std::string out = dir.file("killed");
  const std::string cache = out + "/cache";
  const pid_t pid =
      spawn_wavetank({"campaign", wavetank::testing::source_path("sample_data"), "--runs", "run1",
                      "run2", "--fidelity", "low", "--threads", "1", "-q", "--out", out},
                     dir.file("c.log"));
  ASSERT_GT(pid, 0);
  auto cached = [&] {
    std::size_t n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(cache, ec)) {
      n += e.path().extension() == ".json" ? 1 : 0;
    }
    return n;
  };
  int status = 0;
  bool exited = false;
  while (cached() < 2) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (!exited) {
    ::kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
  }
  ASSERT_TRUE(WIFSIGNALED(status)) << "the campaign ended before the kill";
  const std::size_t before = cached();
  ASSERT_GE(before, 2u);
  ASSERT_LT(before, 6u) << "killed too late: every stage was cached";
  for (const auto& e : fs::directory_iterator(cache)) {
    EXPECT_EQ(e.path().extension(), ".json") << "partial file left: " << e.path();
    EXPECT_TRUE(nlohmann::json::accept(read_text(e.path().string()))) << e.path();
  }
  EXPECT_FALSE(fs::exists(out + "/results.json"));

  auto again = run_cli(base + " --out '" + out + "' --json '" + dir.file("again.json") + "'");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const auto summary = nlohmann::json::parse(read_text(out + "/results.json"));
  EXPECT_EQ(summary["cached_stages_reused"], before);
  EXPECT_EQ(cached(), 6u);
  EXPECT_EQ(read_text(out + "/results.csv"), read_text(dir.file("whole") + "/results.csv"));
  auto a = nlohmann::json::parse(read_text(dir.file("whole") + "/results.json"));
  auto b = summary;
  strip_run_specific(a);
  strip_run_specific(b);
  EXPECT_EQ(a, b);
}

}  // namespace
