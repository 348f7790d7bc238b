// `wavetank campaign --twin-seeds N`: the twin stage as a seed ensemble. Checked against the
// twin run separately at each seed (twin::simulate on the same scene), the ensemble's summary
// recomputed here, the first seed against an N = 1 campaign, the stage cache keyed by N, and
// bad N rejected by the command.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "core/run_file.hpp"
#include "report/campaign.hpp"
#include "support/cli.hpp"
#include "twin/scene.hpp"
#include "twin/twin.hpp"

namespace fs = std::filesystem;
namespace report = wavetank::report;
namespace twin = wavetank::twin;
using wavetank::testing::run_cli;
using wavetank::testing::ScratchDir;
using wavetank::testing::source_path;

namespace {

// The run's twin JSON without its wall-time keys (they differ between two runs of the same
// simulation; every other number is the same deterministic computation).
nlohmann::json without_wall_times(nlohmann::json j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      const std::string& key = it.key();
      if (key == "wall_s" || key == "cpu_s" || key.ends_with("_wall_s")) {
        it = j.erase(it);
      } else {
        it.value() = without_wall_times(it.value());
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& v : j) v = without_wall_times(v);
  }
  return j;
}

report::CampaignOptions ensemble_options(const std::string& out, int seeds) {
  report::CampaignOptions o;
  o.input_dir = source_path("sample_data");
  o.out_dir = out;
  o.fidelity = "low";   // the cheapest twin, as the campaign's e2e test
  o.run_video = false;  // the twin needs the measured wave only
  o.only_runs = {"run5"};
  o.twin_seeds = seeds;
  o.threads = 1;
  o.verbosity = wavetank::Verbosity::kQuiet;
  return o;
}

}  // namespace

TEST(CampaignEnsemble, ThreeSeedsMatchSeparateTwinRuns) {
  ScratchDir dir;
  const std::string out = dir.file("out");
  // N = 1 first: the twin object of before, and the cache entry N = 3 must not reuse.
  const auto single = report::run_campaign(ensemble_options(out, 1)).results;
  ASSERT_EQ(single["runs"].size(), 1u);
  const auto& run1 = single["runs"][0];
  ASSERT_EQ(run1["status"], "ok") << run1["errors"];
  ASSERT_TRUE(run1["twin"].is_object());
  EXPECT_FALSE(run1["twin"].contains("ensemble"));
  EXPECT_FALSE(single["settings"].contains("twin_seeds"));

  const auto three = report::run_campaign(ensemble_options(out, 3)).results;
  // Only the waves stage is reused: the N = 1 twin entry is not an N = 3 result.
  EXPECT_EQ(three["cached_stages_reused"], 1);
  EXPECT_EQ(three["settings"]["twin_seeds"], 3);
  const auto& run3 = three["runs"][0];
  ASSERT_EQ(run3["status"], "ok") << run3["errors"];
  ASSERT_TRUE(run3["twin"].contains("ensemble")) << run3["twin"].dump().substr(0, 400);
  const auto& e = run3["twin"]["ensemble"];
  EXPECT_EQ(e["seeds"], 3);
  ASSERT_EQ(e["per_seed"].size(), 3u);

  // The first seed's object is the N = 1 campaign's twin.
  nlohmann::json first = run3["twin"];
  first.erase("ensemble");
  EXPECT_EQ(without_wall_times(first), without_wall_times(run1["twin"]));

  // Each seed against the twin run on its own: the campaign's scene (run.yaml and the measured
  // wave) at supply.seed = the scene's seed + k.
  const wavetank::RunSpec spec = wavetank::read_run(source_path("sample_data/runs/run5"));
  const double a = run3["waves"]["amplitude_m"].get<double>();
  const double f = run3["waves"]["frequency_hz"].get<double>();
  const twin::Scene scene = twin::scene_from_run(spec, a, f, twin::Fidelity::kLow);
  twin::SimulationOptions sim;
  sim.threads = 1;
  sim.verbosity = wavetank::Verbosity::kQuiet;
  std::vector<double> h;
  int plateaus = 0;
  for (int k = 0; k < 3; ++k) {
    const auto& s = e["per_seed"][k];
    EXPECT_EQ(s["seed"].get<unsigned>(), scene.supply.seed + k);
    double expected_h = 0.0;
    bool expected_plateau = false;
    if (k == 0) {  // the N = 1 campaign ran this seed
      expected_h = run1["twin"]["equilibrium_thickness_m"].get<double>();
      expected_plateau = run1["twin"]["equilibrium_reached"].get<bool>();
    } else {
      twin::Scene other = scene;
      other.supply.seed = scene.supply.seed + static_cast<unsigned>(k);
      const nlohmann::json alone = twin::simulate(other, sim);
      expected_h = alone["equilibrium_thickness_m"].get<double>();
      expected_plateau = alone["equilibrium_reached"].get<bool>();
    }
    // The same deterministic computation (one thread): equal to rounding.
    EXPECT_DOUBLE_EQ(s["equilibrium_thickness_m"].get<double>(), expected_h) << "seed " << k;
    EXPECT_EQ(s["equilibrium_reached"].get<bool>(), expected_plateau) << "seed " << k;
    ASSERT_TRUE(std::isfinite(expected_h) && expected_h > 0) << "seed " << k;
    h.push_back(expected_h);
    plateaus += expected_plateau ? 1 : 0;
  }
  // Mean, sample sd (n - 1) and standard error recomputed from the separate runs (to
  // rounding of the mean: 1e-12 of it).
  const double mean = (h[0] + h[1] + h[2]) / 3.0;
  double ss = 0;
  for (double v : h) ss += (v - mean) * (v - mean);
  const double sd = std::sqrt(ss / 2.0);
  EXPECT_NEAR(e["mean_m"].get<double>(), mean, 1e-12 * mean);
  EXPECT_NEAR(e["sd_m"].get<double>(), sd, 1e-12 * mean);
  EXPECT_NEAR(e["standard_error_m"].get<double>(), sd / std::sqrt(3.0), 1e-12 * mean);
  // The low preset's closed cover (C = 1 on an exact grid) leaves the in-plane jitter no room;
  // its seeded pose perturbation (supply.heave_jitter_m, tilt_jitter_deg) makes each seed
  // another realization of the chaotic pile: the ensemble has a spread. The campaign warns
  // exactly when the seeds agree.
  EXPECT_GT(e["sd_m"].get<double>(), 0.0);
  const bool inert = h[0] == h[1] && h[1] == h[2];
  EXPECT_FALSE(inert);
  EXPECT_EQ(three["warnings"].dump().find("does not depend on supply.seed") != std::string::npos,
            inert)
      << three["warnings"];
  EXPECT_EQ(e["usable_seeds"], 3);
  EXPECT_EQ(e["plateau_count"], plateaus);
  // The analysis row uses the ensemble mean.
  const auto& row = run3["theory"]["twin"];
  EXPECT_EQ(row["h_eq_source"], "ensemble_mean");
  EXPECT_NEAR(row["thickness_m"].get<double>(), mean, 1e-12 * mean);

  // Again at N = 1 and N = 3: each reuses its own entry (waves + twin), N = 1 without ensemble.
  const auto single_again = report::run_campaign(ensemble_options(out, 1)).results;
  EXPECT_EQ(single_again["cached_stages_reused"], 2);
  EXPECT_EQ(single_again["runs"][0]["twin"], run1["twin"]);
  const auto three_again = report::run_campaign(ensemble_options(out, 3)).results;
  EXPECT_EQ(three_again["cached_stages_reused"], 2);
  EXPECT_EQ(three_again["runs"][0]["twin"], run3["twin"]);
}

TEST(CampaignEnsemble, BadSeedCountIsBadInputNamingTheOption) {
  ScratchDir dir;
  for (const char* n : {"0", "-2", "101", "three"}) {
    auto r = run_cli("campaign " + source_path("sample_data") + " --runs run5 --no-video " +
                     "--out " + dir.file("out") + " -q --twin-seeds " + n);
    EXPECT_EQ(r.exit_code, 2) << n << ": " << r.err;
    EXPECT_NE(r.err.find("--twin-seeds"), std::string::npos) << n << ": " << r.err;
  }
  // The library rejects it too (before any stage runs).
  EXPECT_THROW(report::run_campaign(ensemble_options(dir.file("out2"), 0)), wavetank::InputError);
}
