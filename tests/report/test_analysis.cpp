#include <gtest/gtest.h>

#include <cmath>

#include "report/analysis.hpp"
#include "report/cache.hpp"
#include "report/campaign.hpp"
#include "report/paper.hpp"
#include "theory/equilibrium.hpp"

namespace r = wavetank::report;

namespace {

// Runs whose "measured" thickness follows the exact root with K_c/K_r' = kc: the truth the
// analysis must recover.
std::vector<r::RunRecord> exact_root_runs(double kc, double twin_factor) {
  std::vector<r::RunRecord> runs;
  const double amplitudes[] = {0.010, 0.015, 0.020, 0.025, 0.030, 0.035};
  const double ks[] = {2.75, 3.2, 3.45, 4.29, 5.19, 2.97};
  for (int i = 0; i < 6; ++i) {
    r::RunRecord run;
    run.id = "run" + std::to_string(i + 1);
    run.floe_size_m = 0.05;
    run.floe_thickness_m = 0.006;
    run.incoming_concentration = 0.8;
    const double a = amplitudes[i], k = ks[i];
    const double beta = kc * std::pow(a * k * k * 0.05, 2);
    const double h = wavetank::theory::exact_thickness(beta) / k;
    run.waves = {{"amplitude_m", a},
                 {"wave_number_rad_per_m", k},
                 {"frequency_hz", 0.9},
                 {"amplitude_uncertainty_m", 0.01 * a},
                 {"wave_number_uncertainty_rad_per_m", 0.005 * k}};
    run.thickness = {{"equilibrium_thickness_m", h}, {"equilibrium_thickness_sd_m", 0.05 * h}};
    run.twin = {{"equilibrium_thickness_m", twin_factor * h},
                {"drift_speed_m_per_s", 0.01},
                {"equilibrium_reached", true}};
    runs.push_back(run);
  }
  return runs;
}

}  // namespace

TEST(Analysis, RecoversTheConstantAndPicksAFormThatFits) {
  // Large K so that beta is not small and the forms differ (beta up to ~1).
  const double kc = 40.0;
  auto runs = exact_root_runs(kc, 1.1);
  auto out = r::compare_with_theory(runs, {});
  ASSERT_EQ(out["runs"].size(), 6u);
  // The exact form fitted with one constant reproduces the data: K back, zero residual.
  const auto& exact = out["form_fits_lab"]["exact"];
  EXPECT_NEAR(exact["kc_over_kr"].get<double>(), kc, 1e-6 * kc);
  EXPECT_LT(exact["rms_log10_residual"].get<double>(), 1e-9);
  EXPECT_EQ(out["best_form_lab"], "exact");
  EXPECT_GT(out["form_fits_lab"]["small_amplitude"]["rms_log10_residual"].get<double>(), 1e-3);
  // Twin is 10 % high on every run.
  EXPECT_NEAR(out["twin_vs_lab"]["mean_relative_error"].get<double>(), 0.1, 1e-12);
  EXPECT_EQ(out["twin_vs_lab"]["n"], 6);
  // Regression variables per run.
  const auto& row = out["runs"][2];
  EXPECT_NEAR(row["sd_prime"].get<double>(), 0.02 * 3.45 * 3.45 * 0.05, 1e-15);
  EXPECT_NEAR(row["lab"]["x"].get<double>(), std::log10(0.02 * 3.45 * 3.45 * 0.05), 1e-15);
}

TEST(Analysis, SmallBetaGivesSlopeTwoAndEq16Constant) {
  // beta ~ 1e-4: the exact root is the small-amplitude law to 1e-4, so the regression has
  // slope 2 (within 1e-3) and the slope-2 intercept gives K_c/K_r'.
  auto runs = exact_root_runs(0.0076, 1.0);
  auto out = r::compare_with_theory(runs, {});
  const auto& lab = out["regressions"]["lab"];
  EXPECT_NEAR(lab["slope"].get<double>(), 2.0, 1e-3);
  EXPECT_NEAR(lab["kc_over_kr"].get<double>(), 0.0076, 0.0076 * 2e-3);
  EXPECT_EQ(out["kc_over_kr"]["lab_source"], "lab slope-2 fit");
  // Eq 19 from the twin's drift: V d C0 / (h - C0 d) is positive here only if h > C0 d; the
  // tiny h of this table makes it undefined, reported as null, not a number.
  EXPECT_TRUE(out["runs"][0]["boundary_speed_eq19_m_per_s"].is_null());
}

TEST(Analysis, RunsWithoutWavesAreListedButNotFitted) {
  auto runs = exact_root_runs(0.0076, 1.0);
  runs[0].waves = nullptr;
  runs[1].thickness = nullptr;
  auto out = r::compare_with_theory(runs, {});
  EXPECT_TRUE(out["runs"][0].contains("note"));
  EXPECT_EQ(out["regressions"]["lab"]["n"], 4);
  EXPECT_EQ(out["regressions"]["twin"]["n"], 5);
}

TEST(Analysis, TooFewRunsFallBackToThePaperConstant) {
  auto runs = exact_root_runs(0.0076, 1.0);
  runs.resize(2);
  auto out = r::compare_with_theory(runs, {});
  EXPECT_TRUE(out["regressions"]["lab"].contains("error"));
  EXPECT_NEAR(out["kc_over_kr"]["lab"].get<double>(), std::pow(10.0, 2.64), 1e-9);
}

TEST(Analysis, UncertaintyPropagation) {
  // sigma_x = sqrt((sA/A)^2 + (2 sk/k)^2)/ln10; sigma_y = sqrt((sk/k)^2 + (sh/h)^2)/ln10.
  auto p = r::regression_point(0.02, 0.0002, 3.0, 0.03, 0.05, 0.01, 0.0005);
  EXPECT_NEAR(p.sigma_x, std::sqrt(1e-4 + 4e-4) / std::log(10.0), 1e-15);
  EXPECT_NEAR(p.sigma_y, std::sqrt(1e-4 + 25e-4) / std::log(10.0), 1e-15);
}

TEST(Cache, HashDependsOnEveryByteAndOnBoundaries) {
  EXPECT_NE(r::ContentHash().add("ab").add("c").hex(), r::ContentHash().add("a").add("bc").hex());
  EXPECT_EQ(r::ContentHash().add("x").hex(), r::ContentHash().add("x").hex());
  EXPECT_NE(r::ContentHash().add("x").hex(), r::ContentHash().add("y").hex());
  // FNV-1a of the empty string is the offset basis; with our length suffix "|0|" it is not.
  EXPECT_EQ(r::ContentHash().hex(), "cbf29ce484222325");
}

TEST(PaperComparison, PairsOurFitsWithThePapersStatedOnes) {
  // Hand-made fits: the lab slope CI (2.2, 2.5) overlaps the paper's (1.2, 2.94) but does not
  // hold its 2.07; the frictionless CI (2.1, 2.3) misses the paper's (1.46, 2.04).
  const nlohmann::json fit_lab = {{"n", 8},
                                  {"slope", 2.35},
                                  {"slope_ci95", {2.2, 2.5}},
                                  {"intercept", -2.0},
                                  {"intercept_ci95", {-2.3, -1.7}},
                                  {"f_statistic", 40.0},
                                  {"f_critical_99", 13.75}};
  nlohmann::json fit_free = fit_lab;
  fit_free["slope_ci95"] = {2.1, 2.3};
  const nlohmann::json regressions = {{"lab", fit_lab},
                                      {"twin", {{"n", 2}, {"error", "fewer than 3 points"}}},
                                      {"field", {{"groups", {{"frictionless", fit_free}}}}}};
  const auto rows = wavetank::report::paper_comparison(regressions);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0]["paper"]["slope"].get<double>(), 2.07);
  EXPECT_TRUE(rows[0]["slope_ci_overlap"].get<bool>());
  EXPECT_FALSE(rows[0]["paper_slope_in_our_ci"].get<bool>());
  EXPECT_EQ(rows[1]["ours_missing"].get<std::string>(), "fewer than 3 points");
  EXPECT_FALSE(rows[2]["slope_ci_overlap"].get<bool>());
  EXPECT_TRUE(rows[2]["paper"]["slope"].is_null());  // the paper states only the interval
  EXPECT_EQ(rows[2]["paper"]["f_statistic"].get<double>(), 171.0);
  EXPECT_NE(rows[3]["ours_missing"].get<std::string>().find("wavetank sweep"), std::string::npos);
}

TEST(Analysis, TwinRunsWithoutAPlateauAreShownButNotFitted) {
  auto runs = exact_root_runs(40.0, 1.1);
  runs[1].twin["equilibrium_reached"] = false;
  const auto out = r::compare_with_theory(runs, {});
  EXPECT_EQ(out["regressions"]["twin"]["n"], 5);
  EXPECT_FALSE(out["runs"][1]["twin"]["in_regression"].get<bool>());
  EXPECT_TRUE(out["runs"][0]["twin"]["in_regression"].get<bool>());
  EXPECT_EQ(out["twin_vs_lab"]["n"], 6);  // the comparison with the lab still covers it
}

namespace {

// A run with a measured wave, a lab (video) h_eq +- sd and a twin seed ensemble summary.
r::RunRecord ensemble_run(const std::string& id, double h_lab, double sd_lab, double mean,
                          nlohmann::json se, int plateau_count) {
  r::RunRecord run;
  run.id = id;
  run.floe_size_m = 0.05;
  run.floe_thickness_m = 0.006;
  run.waves = {{"amplitude_m", 0.02},
               {"wave_number_rad_per_m", 3.0},
               {"frequency_hz", 0.86},
               {"amplitude_uncertainty_m", 0.0002},
               {"wave_number_uncertainty_rad_per_m", 0.015}};
  run.thickness = {{"equilibrium_thickness_m", h_lab}, {"equilibrium_thickness_sd_m", sd_lab}};
  // The first seed's own values differ from the mean: the analysis must use the mean.
  run.twin = {{"equilibrium_thickness_m", 0.5 * mean},
              {"equilibrium_thickness_sd_m", 0.1 * mean},
              {"equilibrium_reached", plateau_count == 0},
              {"ensemble",
               {{"seeds", 3},
                {"usable_seeds", 3},
                {"mean_m", mean},
                {"sd_m", se.is_number() ? nlohmann::json(se.get<double>() * std::sqrt(3.0))
                                        : nlohmann::json()},
                {"standard_error_m", se},
                {"plateau_count", plateau_count}}}};
  return run;
}

}  // namespace

TEST(Analysis, TwinVsLabZOfKnownNumbers) {
  // 3-4-5 triangles: sqrt(0.6^2 + 0.8^2) mm = 1 mm, sqrt(0.3^2 + 0.4^2) mm = 0.5 mm.
  EXPECT_NEAR(r::twin_vs_lab_z(0.011, 0.0008, 0.010, 0.0006), 1.0, 1e-12);
  EXPECT_NEAR(r::twin_vs_lab_z(0.0080, 0.0004, 0.0092, 0.0003), -2.4, 1e-12);
  // A missing spread, or none at all, gives no z.
  EXPECT_TRUE(std::isnan(r::twin_vs_lab_z(0.011, std::nan(""), 0.010, 0.0006)));
  EXPECT_TRUE(std::isnan(r::twin_vs_lab_z(0.011, 0.0008, 0.010, std::nan(""))));
  EXPECT_TRUE(std::isnan(r::twin_vs_lab_z(0.011, 0.0, 0.010, 0.0)));
  EXPECT_TRUE(std::isnan(r::twin_vs_lab_z(0.011, -0.001, 0.010, 0.0006)));
}

TEST(Analysis, TwinEnsembleMeanDrivesTheTwinPointAndZ) {
  std::vector<r::RunRecord> runs;
  runs.push_back(ensemble_run("e1", 0.010, 0.0006, 0.011, 0.0008, 2));    // z = 1
  runs.push_back(ensemble_run("e2", 0.008, 0.0003, 0.0092, 0.0004, 1));   // z = 2.4
  runs.push_back(ensemble_run("e3", 0.009, 0.0003, 0.0090, nullptr, 3));  // one usable seed
  r::RunRecord single = ensemble_run("s", 0.010, 0.0006, 0.012, 0.0008, 0);
  single.twin.erase("ensemble");  // a single twin run: h 6 mm, plateau, as before
  runs.push_back(single);
  auto out = r::compare_with_theory(runs, {});
  const auto& rows = out["runs"];
  // e1: the mean, its standard error in sigma_y, the majority plateau rule (2 of 3).
  const auto& t1 = rows[0]["twin"];
  EXPECT_EQ(t1["h_eq_source"], "ensemble_mean");
  EXPECT_DOUBLE_EQ(t1["thickness_m"].get<double>(), 0.011);
  EXPECT_DOUBLE_EQ(t1["h_prime"].get<double>(), 3.0 * 0.011);
  EXPECT_DOUBLE_EQ(t1["standard_error_m"].get<double>(), 0.0008);
  const double rk = 0.015 / 3.0, rh = 0.0008 / 0.011;
  EXPECT_NEAR(t1["sigma_y"].get<double>(), std::sqrt(rk * rk + rh * rh) / std::log(10.0), 1e-15);
  EXPECT_TRUE(t1["in_regression"].get<bool>());
  EXPECT_NEAR(rows[0]["twin_vs_lab_relative_error"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(rows[0]["twin_vs_lab_z"].get<double>(), 1.0, 1e-12);
  // e2: 1 of 3 at the plateau: not fitted; z from the numbers above.
  EXPECT_FALSE(rows[1]["twin"]["in_regression"].get<bool>());
  EXPECT_NEAR(rows[1]["twin_vs_lab_z"].get<double>(), 2.4, 1e-12);
  // e3: no standard error, no z (the key says the ensemble ran: null).
  EXPECT_TRUE(rows[2]["twin_vs_lab_z"].is_null());
  EXPECT_NEAR(rows[2]["twin_vs_lab_relative_error"].get<double>(), 0.0, 1e-12);
  // s: the single run's own h_eq and keys of before (no source, no z).
  EXPECT_FALSE(rows[3]["twin"].contains("h_eq_source"));
  EXPECT_FALSE(rows[3].contains("twin_vs_lab_z"));
  EXPECT_DOUBLE_EQ(rows[3]["twin"]["thickness_m"].get<double>(), 0.006);
  EXPECT_NEAR(rows[3]["twin_vs_lab_relative_error"].get<double>(), -0.4, 1e-12);
  // Summary: z on 2 runs, 1 of them beyond 2; the relative error over all 4.
  EXPECT_EQ(out["twin_vs_lab"]["n"], 4);
  EXPECT_EQ(out["twin_vs_lab"]["n_z"], 2);
  EXPECT_EQ(out["twin_vs_lab"]["n_abs_z_above_2"], 1);
  EXPECT_NEAR(out["twin_vs_lab"]["mean_relative_error"].get<double>(),
              (0.1 + 0.15 + 0.0 - 0.4) / 4.0, 1e-12);
  // Without any ensemble the summary has only its keys of before.
  auto plain = r::compare_with_theory(exact_root_runs(40.0, 1.1), {});
  EXPECT_FALSE(plain["twin_vs_lab"].contains("n_z"));
  EXPECT_FALSE(plain["runs"][0].contains("twin_vs_lab_z"));
}

TEST(Analysis, TwinEnsembleJsonSkipsUnusableSeeds) {
  const std::vector<unsigned> seeds{7, 8, 9};
  std::vector<nlohmann::json> results = {
      {{"equilibrium_thickness_m", 0.010}, {"equilibrium_reached", true}},
      {{"equilibrium_thickness_m", nullptr}, {"equilibrium_reached", false}},
      {{"equilibrium_thickness_m", 0.012}, {"equilibrium_reached", true}}};
  const auto e = r::twin_ensemble_json(seeds, results);
  EXPECT_EQ(e["seeds"], 3);
  EXPECT_EQ(e["usable_seeds"], 2);
  EXPECT_EQ(e["plateau_count"], 2);
  ASSERT_EQ(e["per_seed"].size(), 3u);
  EXPECT_EQ(e["per_seed"][1]["seed"], 8);
  EXPECT_TRUE(e["per_seed"][1]["equilibrium_thickness_m"].is_null());
  // Over 10 and 12 mm: mean 11, sample sd sqrt(2) mm, standard error sd / sqrt(2) = 1 mm.
  EXPECT_NEAR(e["mean_m"].get<double>(), 0.011, 1e-15);
  EXPECT_NEAR(e["sd_m"].get<double>(), std::sqrt(2.0) * 1e-3, 1e-15);
  EXPECT_NEAR(e["standard_error_m"].get<double>(), 1e-3, 1e-15);
  // One usable seed: a mean, no spread; none: nothing.
  results[2]["equilibrium_thickness_m"] = 0.0;
  const auto one = r::twin_ensemble_json(seeds, results);
  EXPECT_NEAR(one["mean_m"].get<double>(), 0.010, 1e-15);
  EXPECT_TRUE(nlohmann::json::parse(one.dump())["sd_m"].is_null());
  EXPECT_TRUE(nlohmann::json::parse(one.dump())["standard_error_m"].is_null());
  results[0]["equilibrium_thickness_m"] = std::nan("");
  const auto none = nlohmann::json::parse(r::twin_ensemble_json(seeds, results).dump());
  EXPECT_EQ(none["usable_seeds"], 0);
  EXPECT_TRUE(none["mean_m"].is_null());
}
