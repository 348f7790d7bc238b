// End to end: `wavetank campaign` on a reduced sample (2 runs, low fidelity), checked against
// the runs' truth.json; broken runs; the stage cache.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace fs = std::filesystem;
using wavetank::testing::read_text;
using wavetank::testing::run_cli;
using wavetank::testing::ScratchDir;
using wavetank::testing::source_path;
using wavetank::testing::write_text;

namespace {

// Copies sample runs into a scratch campaign directory, fixing the relative calibration path.
void copy_run(const std::string& id, const ScratchDir& dir) {
  const fs::path from = source_path("sample_data/runs/" + id);
  const fs::path to = dir.path() / "runs" / id;
  fs::create_directories(to);
  for (const auto& e : fs::directory_iterator(from)) fs::copy(e.path(), to / e.path().filename());
  std::string yaml = read_text((to / "run.yaml").string());
  const std::string rel = "../../../calib/transducers.yaml";
  const auto at = yaml.find(rel);
  if (at != std::string::npos) yaml.replace(at, rel.size(), source_path("calib/transducers.yaml"));
  write_text((to / "run.yaml").string(), yaml);
}

nlohmann::json run_entry(const nlohmann::json& results, const std::string& id) {
  for (const auto& r : results["runs"]) {
    if (r["id"] == id) return r;
  }
  return nullptr;
}

}  // namespace

TEST(CampaignE2E, TwoRunsLowFidelityRecoverTheTruth) {
  ScratchDir dir;
  copy_run("run1", dir);
  copy_run("run5", dir);
  const std::string out = dir.file("out");
  auto r = run_cli("campaign " + dir.path().string() + " --out " + out + " --fidelity low -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f :
       {"report.md", "report.html", "results.json", "results.csv", "figures/regression.png",
        "figures/twin_vs_lab.png", "figures/run_run1.png", "figures/run_run5.png"}) {
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  }
  auto results = nlohmann::json::parse(read_text(out + "/results.json"));
  for (const char* id : {"run1", "run5"}) {
    auto run = run_entry(results, id);
    ASSERT_FALSE(run.is_null()) << id;
    EXPECT_EQ(run["status"], "ok") << run["errors"];
    const auto& truth = run["truth"];
    // Waves: the accuracy the waves issue promises at SNR >= 20 dB (f 0.1 %, k 0.5 %, A 1 %).
    const double f = truth["waves"]["frequency_hz"], a = truth["waves"]["amplitude_m"];
    EXPECT_NEAR(run["waves"]["frequency_hz"].get<double>(), f, 1e-3 * f) << id;
    EXPECT_NEAR(run["waves"]["amplitude_m"].get<double>(), a, 0.01 * a) << id;
    const double k = truth["waves"]["wave_number_rad_per_m"];
    EXPECT_NEAR(run["waves"]["wave_number_rad_per_m"].get<double>(), k, 5e-3 * k) << id;
    // Video: h_eq within max(1 mm, 5 %) as the video issue promises.
    const double h = truth["thickness"]["equilibrium_thickness_m"];
    EXPECT_NEAR(run["thickness"]["equilibrium_thickness_m"].get<double>(), h,
                std::max(1e-3, 0.05 * h))
        << id;
    // The twin ran on the measured wave and produced a thickness.
    EXPECT_GT(run["twin"]["equilibrium_thickness_m"].get<double>(), 0.0) << id;
    // Theory row: S D' from the measured wave.
    EXPECT_NEAR(run["theory"]["sd_prime"].get<double>(), a * k * k * 0.05, 0.03 * a * k * k * 0.05)
        << id;
  }
  const std::string html = read_text(out + "/report.html");
  EXPECT_NE(html.find("data:image/png;base64,iVBOR"), std::string::npos);  // an embedded PNG
  // A second run reuses every cached stage: 2 runs x (waves, thickness, twin).
  auto again = run_cli("campaign " + dir.path().string() + " --out " + out + " --fidelity low -q");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(read_text(out + "/results.json"))["cached_stages_reused"], 6);
}

TEST(CampaignE2E, BrokenRunIsReportedAndTheOthersStillProcessed) {
  ScratchDir dir;
  copy_run("run5", dir);
  fs::create_directories(dir.path() / "runs" / "run9");
  write_text((dir.path() / "runs" / "run9" / "run.yaml").string(),
             "water_depth_m: 0.5\ncolour: red\n");
  const std::string out = dir.file("out");
  auto r =
      run_cli("campaign " + dir.path().string() + " --out " + out + " --no-twin --no-video -q");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  auto results = nlohmann::json::parse(read_text(out + "/results.json"));
  EXPECT_EQ(run_entry(results, "run5")["status"], "ok");
  ASSERT_EQ(results["broken_runs"].size(), 1u);
  EXPECT_NE(results["broken_runs"][0]["error"].get<std::string>().find("colour"),
            std::string::npos);
  EXPECT_NE(read_text(out + "/report.md").find("## Broken runs"), std::string::npos);
  // Left out: no video, no twin stage.
  EXPECT_TRUE(run_entry(results, "run5")["thickness"].is_null());
  EXPECT_TRUE(run_entry(results, "run5")["twin"].is_null());
}

TEST(CampaignE2E, NoRunsIsBadInput) {
  ScratchDir dir;
  auto r = run_cli("campaign " + dir.path().string() + " --out " + dir.file("out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no run directory"), std::string::npos) << r.err;
}
