#include <gtest/gtest.h>

#include <cmath>

#include "report/analysis.hpp"
#include "report/cache.hpp"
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
