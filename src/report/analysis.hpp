#pragma once
// The campaign's comparison with the theory (PHYSICS.md section 3 and beyond): per run the
// regression variables with propagated uncertainties and the predictions of each form of the
// theory; across runs the regressions (lab, twin, field groups), K_c/K_r' from each, twin vs
// lab errors and which form fits best. Works on the pipelines' JSON results only, so it is
// tested without running them.

#include <nlohmann/json.hpp>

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
