#pragma once
// The campaign's comparison with the theory (PHYSICS.md section 3 and beyond): per run the
// regression variables with propagated uncertainties and the predictions of each form of the
// theory; across runs the regressions (lab, twin, field groups), K_c/K_r' from each, twin vs
// lab errors and which form fits best. Works on the pipelines' JSON results only, so it is
// tested without running them.

#include <nlohmann/json.hpp>

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "theory/equilibrium.hpp"

namespace wavetank::report {

/// Everything the campaign knows about one run. A stage that was skipped or failed is null.
struct RunRecord {
  std::string id;
  std::string dir;
  std::string transducer_file;      // for the record panel; empty without transducers
  std::vector<std::string> errors;  // empty when every stage that ran succeeded
  double floe_size_m = 0.0;
  double floe_thickness_m = 0.0;
  double incoming_concentration = 1.0;
  double friction = 0.0;
  double water_depth_m = 0.0;
  nlohmann::json waves;      // `wavetank waves` JSON
  nlohmann::json thickness;  // `wavetank thickness` JSON
  nlohmann::json twin;       // `wavetank twin` JSON
  nlohmann::json truth;      // truth.json if present
};

struct AnalysisSettings {
  /// K_c/K_r' used when too few lab runs exist to fit one (theory::kDefaultKcOverKr, 10^2.64).
  double fallback_kc_over_kr = theory::kDefaultKcOverKr;
  /// Areal concentration in the rafted zone (C in beta); PHYSICS.md: 1.
  double rafted_concentration = 1.0;
};

/// The twin's h_eq as the analysis uses it. With a seed ensemble (`twin.ensemble`, campaign
/// --twin-seeds N > 1): the ensemble mean, its standard error as the spread, and at the
/// plateau when more than half the seeds reached it; else the single run's h_eq, its plateau
/// sd and its equilibrium_reached.
struct TwinEquilibrium {
  bool ensemble = false;
  double thickness_m = std::numeric_limits<double>::quiet_NaN();
  double sigma_m = std::numeric_limits<double>::quiet_NaN();
  bool plateau = false;
  int seeds = 1;
  int plateau_count = 0;
};
TwinEquilibrium twin_equilibrium(const nlohmann::json& twin);

/// True for a seed ensemble (`twin.ensemble`) of two or more seeds that all gave the same
/// numeric h_eq: the scene did not depend on supply.seed (a closed cover on an exact grid
/// without supply.heave_jitter_m / tilt_jitter_deg: docs/campaign.md), so the ensemble has no
/// spread. False for anything else, null included.
bool ensemble_without_spread(const nlohmann::json& ensemble);

/// z = (h_twin - h_lab) / sqrt(se_twin^2 + sd_lab^2): the twin ensemble's mean against the lab
/// in units of their combined spread (se_twin: the ensemble's standard error; sd_lab: the
/// video's equilibrium_thickness_sd_m). NaN when a value or spread is missing or the combined
/// spread is 0.
double twin_vs_lab_z(double h_twin_m, double se_twin_m, double h_lab_m, double sd_lab_m);

/// Per-run derived values and predictions, regressions, best form. Keys are documented in
/// docs/campaign.md.
nlohmann::json compare_with_theory(const std::vector<RunRecord>& runs, const AnalysisSettings& s,
                                   const nlohmann::json& field_fit = nullptr);

/// Regression variables of one observation with 1-sigma uncertainties propagated from
/// sigma_A, sigma_k and sigma_h (independent errors, first order).
struct RegressionPoint {
  double x = 0.0, y = 0.0;  // log10(S D'), log10(h')
  double sigma_x = 0.0, sigma_y = 0.0;
};
RegressionPoint regression_point(double amplitude_m, double sigma_amplitude_m, double k,
                                 double sigma_k, double floe_size_m, double thickness_m,
                                 double sigma_thickness_m);

/// The one-parameter fit of a theory form to observations: the K_c/K_r' minimising the sum of
/// squared log10 residuals of h' (golden-section search on log10 K in [-8, 4]).
struct FormFit {
  std::string form;
  double kc_over_kr = 0.0;
  double rms_log10_residual = 0.0;
};
FormFit fit_form(const std::string& form, const std::vector<double>& sd_prime,
                 const std::vector<double>& h_prime, double concentration);

/// h' predicted by `form` ("small_amplitude", "truncated", "exact", "as_published") for
/// beta; nullopt where the form has no value (as_published beyond its pole).
std::optional<double> predicted_h_prime(const std::string& form, double beta);

}  // namespace wavetank::report
