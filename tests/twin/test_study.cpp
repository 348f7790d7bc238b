// `wavetank study twin --feeder --seeds N`: the ensemble dt check (docs/twin.md,
// docs/performance.md section 2a "Ensemble dt check"): the statistics against hand computations,
// the study's ensemble on a cheap near-feeder scene against its own per-seed runs and a direct
// simulate(), bad input.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "support/cli.hpp"
#include "twin/scene.hpp"
#include "twin/study.hpp"
#include "twin/twin.hpp"

namespace wavetank::twin {
namespace {

TEST(StudyEnsemble, SummaryIsTheSampleMeanSdAndStandardError) {
  const EnsembleSummary e = summarize_ensemble({0.5, 0.6, 0.7});
  EXPECT_EQ(e.n, 3);
  EXPECT_NEAR(e.mean_m, 0.6, 1e-15);
  EXPECT_NEAR(e.sd_m, 0.1, 1e-15);  // sqrt((0.01 + 0 + 0.01) / 2)
  EXPECT_NEAR(e.standard_error_m, 0.1 / std::sqrt(3.0), 1e-15);
  const EnsembleSummary one = summarize_ensemble({0.42});
  EXPECT_EQ(one.mean_m, 0.42);
  EXPECT_TRUE(std::isnan(one.sd_m));
  EXPECT_TRUE(std::isnan(one.standard_error_m));
  EXPECT_THROW(summarize_ensemble({}), InputError);
}

// Ensembles of 3 built so that both variance terms of d are equal: the Welch degrees of freedom
// are then exactly 2 (n - 1) = 4 and t(0.95, 4) = 2.131847 (tables). The quarter row is
// {0.49, 0.50, 0.51} (mean 0.5, se 0.01 / sqrt 3); a run of mean m with sd 0.01 m / 0.5 gives
// se(d) = sqrt(2) (0.02 m / sqrt 3) / 0.5.
TEST(StudyEnsemble, DtCheckIsTheTwoOneSidedTestOnTheDifferenceOfMeans) {
  const EnsembleSummary quarter = summarize_ensemble({0.49, 0.50, 0.51});
  struct Case {
    double mean_m;
    const char* verdict;
  };
  // d = 0.01: 0.01 + 0.0352 < 0.05; d = 0.04: 0.0038 < 0.05 < 0.0762; d = 0.1: 0.0617 > 0.05.
  for (const Case c : {Case{0.505, "pass"}, Case{0.52, "undecided"}, Case{0.55, "fail"}}) {
    const double s = 0.02 * c.mean_m;  // sd of the run's ensemble
    const EnsembleSummary run = summarize_ensemble({c.mean_m - s, c.mean_m, c.mean_m + s});
    const DtCheck k = ensemble_dt_check(run, quarter);
    const double d = c.mean_m / 0.5 - 1.0;
    const double se = std::sqrt(2.0) * (0.02 * c.mean_m / std::sqrt(3.0)) / 0.5;
    EXPECT_NEAR(k.relative_difference, d, 1e-12) << c.mean_m;
    EXPECT_NEAR(k.relative_difference_se, se, 1e-12) << c.mean_m;
    EXPECT_NEAR(k.dof, 4.0, 1e-9) << c.mean_m;
    EXPECT_NEAR(k.t_quantile, 2.131847, 2e-6) << c.mean_m;
    EXPECT_EQ(k.verdict, c.verdict) << c.mean_m << ": d " << d << " se " << se;
    // The verdict depends on |d| only: the run as much thinner than the quarter row.
    const double m2 = 1.0 - c.mean_m;  // d -> -d
    const double s2 = 0.02 * m2;
    EXPECT_EQ(ensemble_dt_check(summarize_ensemble({m2 - s2, m2, m2 + s2}), quarter).verdict,
              c.verdict);
  }
  // One run per row: no noise estimate, whatever d.
  const DtCheck single = ensemble_dt_check(summarize_ensemble({0.5}), summarize_ensemble({0.5}));
  EXPECT_EQ(single.relative_difference, 0.0);
  EXPECT_EQ(single.verdict, "no_noise_estimate");
  // Identical seeds (no scatter): d is exact, the normal quantile.
  const DtCheck exact =
      ensemble_dt_check(summarize_ensemble({0.51, 0.51}), summarize_ensemble({0.5, 0.5}));
  EXPECT_NEAR(exact.relative_difference, 0.02, 1e-12);
  EXPECT_NEAR(exact.t_quantile, 1.644854, 1e-6);
  EXPECT_EQ(exact.verdict, "pass");
}

// A near feeder cheap enough for the fast suite: 24 m x 2.5 m, V given (no pre-run), soft
// contacts (collision time 0.1 s: a long step), 100 s; the pile starts at ~80 s.
constexpr const char* kCheapNearScene =
    "{name: cheap, fidelity: full, domain: {x_min_m: 0, barrier_x_m: 24, width_m: 2.5, sides: "
    "periodic, water_depth_m: deep}, wave: {height_m: 5, wavelength_m: 80, ramp_periods: 2}, "
    "floes: {shape: disc, size_m: 1.0, thickness_m: 0.167, density_kg_m3: 900, restitution: "
    "0.25, collision_time_s: 0.1}, supply: {feeder: {concentration: 0.8, x_m: 1.0, follow: pile, "
    "gap_m: 8, drift_m_per_s: 0.3}}, hydrodynamics: {form_drag: 0.6, linear_damping: 0.4, "
    "drag_on: bottom_layer, quadrature: 1}, run: {duration_s: 100, dt_safety: 0.4}, probes: "
    "{points: 100, interval_s: 5, smoothing_m: 2.0}}\n";

const nlohmann::json& feeder_row_of(const nlohmann::json& study, const std::string& setting) {
  for (const auto& r : study["rows"]) {
    if (r["case"] == "feeder" && r["setting"] == setting) return r;
  }
  throw std::runtime_error("no feeder row " + setting);
}

TEST(StudyEnsemble, FeederStudyRunsEachDtRowAtEverySeed) {
  wavetank::testing::ScratchDir dir;
  const std::string scene_path = dir.file("cheap.scene.yaml");
  wavetank::testing::write_text(scene_path, kCheapNearScene);
  StudyOptions o;
  o.out_dir = dir.file("out");
  o.dt_safety = {};  // no lone-floe / collision rows
  o.tank = false;
  o.feeder = true;
  o.feeder_scene = scene_path;
  o.feeder_seeds = 2;
  const nlohmann::json study = run_twin_study(o);
  std::vector<double> means;
  for (const char* setting : {"near", "near_dt_quarter"}) {
    const auto& row = feeder_row_of(study, setting);
    const auto& e = row["ensemble"];
    ASSERT_EQ(e["seeds"], 2) << setting;
    const auto& per = e["per_seed"];
    ASSERT_EQ(per.size(), 2u) << setting;
    EXPECT_EQ(per[0]["seed"], 1) << setting;
    EXPECT_EQ(per[1]["seed"], 2) << setting;
    // The row itself is the scene's seed, as with one seed.
    EXPECT_EQ(per[0]["equilibrium_thickness_m"], row["equilibrium_thickness_m"]) << setting;
    const double h1 = per[0]["equilibrium_thickness_m"].get<double>();
    const double h2 = per[1]["equilibrium_thickness_m"].get<double>();
    ASSERT_GT(h1, 0.0) << setting;
    ASSERT_GT(h2, 0.0) << setting;
    EXPECT_NE(h1, h2) << setting << ": the seed must change the realization";
    EXPECT_EQ(per[0]["clock_start_s"], per[1]["clock_start_s"]) << setting;  // V given
    // Hand computation: mean, sd = |h1 - h2| / sqrt 2, se = sd / sqrt 2.
    EXPECT_NEAR(e["mean_equilibrium_thickness_m"].get<double>(), 0.5 * (h1 + h2), 1e-15);
    EXPECT_NEAR(e["sd_equilibrium_thickness_m"].get<double>(), std::fabs(h1 - h2) / std::sqrt(2.0),
                1e-15);
    EXPECT_NEAR(e["standard_error_equilibrium_thickness_m"].get<double>(), 0.5 * std::fabs(h1 - h2),
                1e-15);
    means.push_back(0.5 * (h1 + h2));
  }
  // The near row's seed 2 is the scene at seed 2 run directly.
  Scene seed2 = parse_scene(kCheapNearScene, scene_path);
  seed2.supply.seed = 2;
  SimulationOptions so;
  so.threads = 1;
  EXPECT_EQ(simulate(seed2, so)["equilibrium_thickness_m"],
            feeder_row_of(study, "near")["ensemble"]["per_seed"][1]["equilibrium_thickness_m"]);
  const auto& check = feeder_row_of(study, "near_dt_quarter")["dt_check"];
  EXPECT_EQ(check["seeds"], 2);
  EXPECT_NEAR(check["relative_difference_of_means"].get<double>(), means[0] / means[1] - 1.0,
              1e-14);
  EXPECT_EQ(check["threshold"], 0.05);
  const std::string verdict = check["verdict"];
  EXPECT_TRUE(verdict == "pass" || verdict == "fail" || verdict == "undecided") << verdict;
  // study_twin.csv carries the rows' numbers to 10 significant digits (relative rounding
  // <= 5e-10, so 1e-9 here; the stream's default 6 digits are off by up to 5e-6): the dt row's
  // error is its JSON relative difference, its value the h_eq.
  CsvOptions csv_options;
  csv_options.text_columns = {"case", "setting"};
  csv_options.allow_nan = true;
  const CsvTable csv = read_csv(study["csv"].get<std::string>(), csv_options);
  const auto& q = feeder_row_of(study, "near_dt_quarter");
  bool found = false;
  for (std::size_t i = 0; i < csv.rows(); ++i) {
    if (csv.text_column("setting")[i] != "near_dt_quarter") continue;
    found = true;
    const double dh = q["relative_difference_of_near_to_this_equilibrium_thickness_m"];
    ASSERT_NE(dh, 0.0);
    EXPECT_NEAR(csv.column("error")[i] / dh, 1.0, 1e-9);
    EXPECT_NEAR(csv.column("value")[i] / q["equilibrium_thickness_m"].get<double>(), 1.0, 1e-9);
    EXPECT_NEAR(csv.column("dt_s")[i] / q["dt_s"].get<double>(), 1.0, 1e-9);
  }
  EXPECT_TRUE(found) << "no near_dt_quarter row in " << csv.path;
}

TEST(StudyEnsemble, FewerThanOneSeedIsBadInputNamingTheOption) {
  StudyOptions o;
  o.out_dir = "unused";
  o.feeder = true;
  o.feeder_seeds = 0;
  try {
    run_twin_study(o);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--seeds");
  }
  wavetank::testing::ScratchDir dir;
  const auto r = wavetank::testing::run_cli("study twin --out '" + dir.file("out") +
                                            "' --no-tank --feeder --seeds 0");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--seeds"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace wavetank::twin
