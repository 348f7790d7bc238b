// End to end: `wavetank campaign` on a reduced sample (2 runs, low fidelity), checked against
// the runs' truth.json (the shipped runs are rendered from the twin: `wavetank synth run`,
// sample_data/README.md); broken runs; the stage cache.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "support/cli.hpp"
#include "support/profile.hpp"

namespace fs = std::filesystem;
using wavetank::testing::profile_at;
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

// The video budget's physical term (TwoRunsLowFidelityRecoverTheTruth).
constexpr double kWindowVsProbes = 0.1;  // one plane of the strip against the 4-line mean

nlohmann::json run_entry(const nlohmann::json& results, const std::string& id) {
  for (const auto& r : results["runs"]) {
    if (r["id"] == id) return r;
  }
  return nullptr;
}

}  // namespace

TEST(CampaignE2E, TwoRunsLowFidelityRecoverTheTruth) {
  // Runs 6 and 5: the video check below needs a standing pile in the window (> 5 cm of it);
  // since session 15's render (the join face law) run 1's window has 3 cm (run 6: 36 cm).
  ScratchDir dir;
  copy_run("run6", dir);
  copy_run("run5", dir);
  const std::string out = dir.file("out");
  auto r = run_cli("campaign " + dir.path().string() + " --out " + out + " --fidelity low -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f :
       {"report.md", "report.html", "results.json", "results.csv", "figures/regression.png",
        "figures/twin_vs_lab.png", "figures/run_run6.png", "figures/run_run5.png"}) {
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  }
  auto results = nlohmann::json::parse(read_text(out + "/results.json"));
  for (const char* id : {"run6", "run5"}) {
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
    // Video, against the twin's truth (the shipped runs are rendered from the twin, synth run).
    // The budget, each part from an independent bound, not from this output:
    //  - issue 4's pipeline accuracy on what the camera sees: max(1 mm, 5 %);
    //    (the renderer's 2 mm meniscus line hides the top of these thin piles; the pipeline
    //    reads their thickness from the draft there, docs/video.md "Thin piles", so no
    //    one-sided meniscus term is left in the budget);
    //  - the camera sees one plane of the strip (y = W/8), the truth is the twin's 4-line probe
    //    mean: the two differed by ~10 % on the twin's piles (docs/video.md): +-0.1 h.
    const auto& tt = truth["thickness"];
    const double h = tt["equilibrium_thickness_m"], d = tt["floe_thickness_m"];
    const double accuracy = std::max(1e-3, 0.05 * h);
    const double hv = run["thickness"]["equilibrium_thickness_m"];
    EXPECT_GE(hv, h - accuracy - kWindowVsProbes * h) << id;
    EXPECT_LE(hv, h + accuracy + kWindowVsProbes * h) << id;
    // Against the window's own truth (the pile's cut by the window plane, truth.json
    // glass_profile, same frames): the video's reported profile over the standing pile (ice in
    // every frame, >= 1.5 floes) within the accuracy, with no window-vs-probe term.
    const auto& g = tt["glass_profile"];
    const auto& vp = run["thickness"]["profile"];
    double sum_video = 0, sum_glass = 0;
    int n = 0;
    for (std::size_t i = 0; i < g["x_m"].size(); ++i) {
      if (g["thickness_m"][i].is_null() || g["present_fraction"][i].get<double>() < 1.0) continue;
      const double x = g["x_m"][i], hg = g["thickness_m"][i];
      if (hg < 1.5 * d) continue;
      const double v = profile_at(vp["x_m"], vp["thickness_m"], x);
      if (!std::isfinite(v)) continue;
      sum_video += v;
      sum_glass += hg;
      ++n;
    }
    ASSERT_GT(n, 20) << id << ": no standing pile in the window's truth";  // > 5 cm of pile
    const double mean_glass = sum_glass / n, mean_video = sum_video / n;
    EXPECT_GE(mean_video, mean_glass - std::max(1e-3, 0.05 * mean_glass)) << id;
    EXPECT_LE(mean_video, mean_glass + std::max(1e-3, 0.05 * mean_glass)) << id;
    // Waves: no reflection in the twin's wave; issue 3's reflection accuracy (0.02).
    EXPECT_NEAR(run["waves"]["reflection_coefficient"].get<double>(),
                truth["waves"]["reflection_coefficient"].get<double>(), 0.02)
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

namespace {

// A `wavetank sweep` results table (its columns, names included) with h chosen so that
// log10(k h) = intercept + slope * log10(A k^2 D) + residual in each group.
std::string sweep_table(double free_slope, double fric_slope) {
  std::string csv =
      "name,group,wave_height_m,wavelength_m,floe_diameter_m,thickness_m,case_wall_s,steps,floes,"
      "equilibrium_reached\n";
  const double heights[] = {2.0, 3.0, 4.0, 5.0};
  const double residual[] = {0.01, -0.02, 0.015, -0.005};
  for (int g = 0; g < 2; ++g) {
    for (int i = 0; i < 4; ++i) {
      const double k = 2.0 * M_PI / 80.0;
      const double x = std::log10(0.5 * heights[i] * k * k * 1.0);
      const double y = (g == 0 ? 2.6 + free_slope * x : 3.4 + fric_slope * x) + residual[i];
      const double h = std::pow(10.0, y) / k;
      char row[256];
      std::snprintf(row, sizeof row, "c%d%d,%s,%g,80,1,%.12g,1,10,5,%d\n", g, i,
                    g == 0 ? "frictionless" : "frictional", heights[i], h, i % 2);
      csv += row;
    }
  }
  return csv;
}

// Ordinary least-squares slope of y on x: the independent check of the field fit.
double ols_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += x[i] / x.size(), my += y[i] / y.size();
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return sxy / sxx;
}

}  // namespace

TEST(CampaignE2E, ShippedFieldTableIsPickedUpByDefaultAndLabelled) {
  ScratchDir dir;
  copy_run("run5", dir);
  fs::create_directories(dir.path() / "field_reduced");
  write_text((dir.path() / "field_reduced" / "results.csv").string(), sweep_table(1.8, 2.1));
  const std::string out = dir.file("out");
  auto r =
      run_cli("campaign " + dir.path().string() + " --out " + out + " --no-twin --no-video -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto results = nlohmann::json::parse(read_text(out + "/results.json"));
  EXPECT_EQ(results["settings"]["field_table_source"], "default");
  EXPECT_EQ(results["settings"]["field_label"], "reduced field preset");
  const auto& field = results["analysis"]["regressions"]["field"];
  ASSERT_TRUE(field.contains("groups")) << field;
  // The slopes against an independent least-squares fit of the same points.
  const double heights[] = {2.0, 3.0, 4.0, 5.0};
  const double residual[] = {0.01, -0.02, 0.015, -0.005};
  std::vector<double> x, y_free, y_fric;
  for (int i = 0; i < 4; ++i) {
    const double k = 2.0 * M_PI / 80.0;
    x.push_back(std::log10(0.5 * heights[i] * k * k));
    y_free.push_back(2.6 + 1.8 * x.back() + residual[i]);
    y_fric.push_back(3.4 + 2.1 * x.back() + residual[i]);
  }
  EXPECT_NEAR(field["groups"]["frictionless"]["slope"].get<double>(), ols_slope(x, y_free), 1e-9);
  EXPECT_NEAR(field["groups"]["frictional"]["slope"].get<double>(), ols_slope(x, y_fric), 1e-9);
  EXPECT_EQ(field["points"].size(), 8u);
  EXPECT_EQ(field["cases_at_plateau"], 4);
  // Side by side with the paper, labelled.
  const auto& rows = results["analysis"]["paper_comparison"];
  EXPECT_EQ(rows[2]["data"], "field frictionless (reduced field preset)");
  EXPECT_NEAR(rows[2]["ours"]["slope"].get<double>(), ols_slope(x, y_free), 1e-9);
  EXPECT_TRUE(rows[3]["ours"].contains("kc_over_kr"));
  const std::string md = read_text(out + "/report.md");
  EXPECT_NE(md.find("**Reduced field preset**"), std::string::npos);
  EXPECT_NE(md.find("4 of 8 cases reached the twin's plateau"), std::string::npos);

  // --field overrides the shipped table (here: a frictionless-only copy at slope 2.0).
  fs::create_directories(dir.path() / "other");
  std::string other = sweep_table(2.0, 2.0);
  other = other.substr(0, other.find("c10,"));
  write_text((dir.path() / "other" / "table.csv").string(), other);
  auto o = run_cli("campaign " + dir.path().string() + " --out " + out + " --no-twin --no-video " +
                   "--field " + (dir.path() / "other" / "table.csv").string() + " -q");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  results = nlohmann::json::parse(read_text(out + "/results.json"));
  EXPECT_EQ(results["settings"]["field_table_source"], "option");
  EXPECT_EQ(results["settings"]["field_label"], "field table");
  const auto& groups = results["analysis"]["regressions"]["field"]["groups"];
  EXPECT_FALSE(groups.contains("frictional"));
  std::vector<double> y2;
  for (int i = 0; i < 4; ++i) y2.push_back(2.6 + 2.0 * x[i] + residual[i]);
  EXPECT_NEAR(groups["frictionless"]["slope"].get<double>(), ols_slope(x, y2), 1e-9);

  // A damaged shipped table is reported (warning, the paper rows name the error), not fatal.
  write_text((dir.path() / "field_reduced" / "results.csv").string(),
             "name,group,wave_height_m,wavelength_m,floe_diameter_m,thickness_m\n");
  auto d =
      run_cli("campaign " + dir.path().string() + " --out " + out + " --no-twin --no-video -q");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  results = nlohmann::json::parse(read_text(out + "/results.json"));
  EXPECT_NE(results["analysis"]["paper_comparison"][2]["ours_missing"].get<std::string>().find(
                "at least 3 rows"),
            std::string::npos)
      << results["analysis"]["paper_comparison"][2];
  EXPECT_NE(results["warnings"].dump().find("field table not fitted"), std::string::npos);

  // Without a shipped table and without --field: no field regression, nothing else changes.
  fs::remove_all(dir.path() / "field_reduced");
  auto n =
      run_cli("campaign " + dir.path().string() + " --out " + out + " --no-twin --no-video -q");
  ASSERT_EQ(n.exit_code, 0) << n.err;
  results = nlohmann::json::parse(read_text(out + "/results.json"));
  EXPECT_EQ(results["settings"]["field_table_source"], "none");
  EXPECT_FALSE(results["analysis"]["regressions"].contains("field"));
  EXPECT_NE(results["analysis"]["paper_comparison"][2]["ours_missing"].get<std::string>().find(
                "wavetank sweep"),
            std::string::npos);
}
