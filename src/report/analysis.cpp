#include "report/analysis.hpp"

#include <cmath>
#include <limits>

#include "core/output.hpp"
#include "report/paper.hpp"
#include "theory/equilibrium.hpp"
#include "theory/fit_table.hpp"
#include "theory/regression.hpp"

namespace wavetank::report {
namespace {

constexpr double kLn10 = 2.302585092994046;
constexpr const char* kForms[] = {"small_amplitude", "truncated", "exact", "as_published"};
// Golden-section search on log10(K_c/K_r'): the interval spans every plausible constant
// (the paper's are 1e-2.1 to 1e3.4) and 100 iterations shrink it below 1e-15.
constexpr double kLogKMin = -8.0, kLogKMax = 4.0;
constexpr int kGoldenIterations = 100;

bool usable(double v) { return std::isfinite(v) && v > 0.0; }

double form_cost(const std::string& form, double log_k, const std::vector<double>& sd,
                 const std::vector<double>& hp, double c, std::size_t* used = nullptr) {
  const double kc = std::pow(10.0, log_k);
  double cost = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < sd.size(); ++i) {
    auto pred = predicted_h_prime(form, kc * c * sd[i] * sd[i]);
    if (!pred || !(*pred > 0)) {
      cost += 1e6;  // a form that cannot produce the point is penalised, not skipped
      continue;
    }
    const double r = std::log10(hp[i]) - std::log10(*pred);
    cost += r * r;
    ++n;
  }
  if (used) *used = n;
  return cost;
}

nlohmann::json fit_or_error(const std::vector<double>& x, const std::vector<double>& y) {
  try {
    return theory::to_json(theory::fit_line(x, y));
  } catch (const std::exception& e) {
    return {{"n", x.size()}, {"error", e.what()}};
  }
}

}  // namespace

TwinEquilibrium twin_equilibrium(const nlohmann::json& twin) {
  TwinEquilibrium t;
  if (!twin.is_object()) return t;
  if (twin.contains("ensemble") && twin["ensemble"].is_object()) {
    const nlohmann::json& e = twin["ensemble"];
    t.ensemble = true;
    t.thickness_m = number_or_nan(e, "mean_m");
    t.sigma_m = number_or_nan(e, "standard_error_m");
    t.seeds = e.value("seeds", 0);
    t.plateau_count = e.value("plateau_count", 0);
    t.plateau = 2 * t.plateau_count > t.seeds;
    return t;
  }
  t.thickness_m = number_or_nan(twin, "equilibrium_thickness_m");
  t.sigma_m = number_or_nan(twin, "equilibrium_thickness_sd_m");
  t.plateau = twin.value("equilibrium_reached", false);
  return t;
}

bool ensemble_without_spread(const nlohmann::json& ensemble) {
  if (!ensemble.is_object() || !ensemble.contains("per_seed")) return false;
  const nlohmann::json& per_seed = ensemble["per_seed"];
  if (!per_seed.is_array() || per_seed.size() < 2) return false;
  const auto h_of = [](const nlohmann::json& seed) {
    return seed.is_object() && seed.contains("equilibrium_thickness_m")
               ? seed["equilibrium_thickness_m"]
               : nlohmann::json();
  };
  const nlohmann::json first = h_of(per_seed[0]);
  for (const auto& seed : per_seed) {
    const nlohmann::json h = h_of(seed);
    if (!h.is_number() || h != first) return false;
  }
  return true;
}

double twin_vs_lab_z(double h_twin_m, double se_twin_m, double h_lab_m, double sd_lab_m) {
  if (!std::isfinite(h_twin_m) || !std::isfinite(h_lab_m) || !std::isfinite(se_twin_m) ||
      !std::isfinite(sd_lab_m) || se_twin_m < 0.0 || sd_lab_m < 0.0) {
    return std::nan("");
  }
  const double spread = std::sqrt(se_twin_m * se_twin_m + sd_lab_m * sd_lab_m);
  if (!(spread > 0.0)) return std::nan("");
  return (h_twin_m - h_lab_m) / spread;
}

std::optional<double> predicted_h_prime(const std::string& form, double beta) {
  if (!(beta > 0.0)) return std::nullopt;
  if (form == "small_amplitude") return theory::small_amplitude_thickness(beta);
  if (form == "truncated") return theory::truncated_thickness(beta);
  if (form == "exact") return theory::exact_thickness(beta);
  if (form == "as_published") return theory::as_published_thickness(beta);
  return std::nullopt;
}

RegressionPoint regression_point(double a, double sa, double k, double sk, double d, double h,
                                 double sh) {
  RegressionPoint p;
  p.x = std::log10(a * k * k * d);
  p.y = std::log10(k * h);
  const double ra = std::isfinite(sa) ? sa / a : 0.0;
  const double rk = std::isfinite(sk) ? sk / k : 0.0;
  const double rh = std::isfinite(sh) ? sh / h : 0.0;
  // x = log10(A k^2 D): d x = (dA/A + 2 dk/k) / ln 10;  y = log10(k h): (dk/k + dh/h) / ln 10.
  // The k error enters both; it is reported per axis (the figure draws independent bars).
  p.sigma_x = std::sqrt(ra * ra + 4.0 * rk * rk) / kLn10;
  p.sigma_y = std::sqrt(rk * rk + rh * rh) / kLn10;
  return p;
}

FormFit fit_form(const std::string& form, const std::vector<double>& sd,
                 const std::vector<double>& hp, double c) {
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = kLogKMin, b = kLogKMax;
  double x1 = b - phi * (b - a), x2 = a + phi * (b - a);
  double f1 = form_cost(form, x1, sd, hp, c), f2 = form_cost(form, x2, sd, hp, c);
  for (int i = 0; i < kGoldenIterations; ++i) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - phi * (b - a);
      f1 = form_cost(form, x1, sd, hp, c);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + phi * (b - a);
      f2 = form_cost(form, x2, sd, hp, c);
    }
  }
  FormFit fit;
  fit.form = form;
  const double best = 0.5 * (a + b);
  fit.kc_over_kr = std::pow(10.0, best);
  std::size_t used = 0;
  const double cost = form_cost(form, best, sd, hp, c, &used);
  fit.rms_log10_residual = used == sd.size() && !sd.empty()
                               ? std::sqrt(cost / sd.size())
                               : std::numeric_limits<double>::infinity();
  return fit;
}

nlohmann::json compare_with_theory(const std::vector<RunRecord>& runs, const AnalysisSettings& s,
                                   const nlohmann::json& field_fit) {
  nlohmann::json out;
  nlohmann::json per_run = nlohmann::json::array();
  std::vector<double> lab_x, lab_y, twin_x, twin_y, lab_sd, lab_hp, twin_sd, twin_hp;
  struct Pending {
    double sd, k;
  };
  std::vector<Pending> pending(runs.size(), {std::nan(""), std::nan("")});
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    nlohmann::json row = {{"id", r.id}, {"errors", r.errors}};
    const double a = number_or_nan(r.waves, "amplitude_m");
    const double k = number_or_nan(r.waves, "wave_number_rad_per_m");
    if (!usable(a) || !usable(k) || !usable(r.floe_size_m)) {
      row["note"] = "no measured wave: not in the regressions";
      per_run.push_back(row);
      continue;
    }
    const double sa = number_or_nan(r.waves, "amplitude_uncertainty_m");
    const double sk = number_or_nan(r.waves, "wave_number_uncertainty_rad_per_m");
    const double sd_prime = a * k * k * r.floe_size_m;  // S D' = (A k)(k D)
    pending[i] = {sd_prime, k};
    row["amplitude_m"] = a;
    row["wave_number_rad_per_m"] = k;
    row["steepness_ak"] = a * k;
    row["kd"] = k * r.floe_size_m;
    row["sd_prime"] = sd_prime;
    const double h_lab = number_or_nan(r.thickness, "equilibrium_thickness_m");
    if (usable(h_lab)) {
      auto p = regression_point(a, sa, k, sk, r.floe_size_m, h_lab,
                                number_or_nan(r.thickness, "equilibrium_thickness_sd_m"));
      row["lab"] = {{"x", p.x},
                    {"y", p.y},
                    {"sigma_x", p.sigma_x},
                    {"sigma_y", p.sigma_y},
                    {"thickness_m", h_lab},
                    {"h_prime", k * h_lab}};
      lab_x.push_back(p.x);
      lab_y.push_back(p.y);
      lab_sd.push_back(sd_prime);
      lab_hp.push_back(k * h_lab);
    }
    const TwinEquilibrium te = twin_equilibrium(r.twin);
    const double h_twin = te.thickness_m;
    if (usable(h_twin)) {
      auto p = regression_point(a, sa, k, sk, r.floe_size_m, h_twin, te.sigma_m);
      row["twin"] = {{"x", p.x},
                     {"y", p.y},
                     {"sigma_x", p.sigma_x},
                     {"sigma_y", p.sigma_y},
                     {"thickness_m", h_twin},
                     {"h_prime", k * h_twin}};
      // A twin run without a plateau has not reached its equilibrium (at default fidelity
      // some tank strips do not raft within the budget): reported, not fitted.
      const bool plateau = te.plateau;
      row["twin"]["in_regression"] = plateau;
      if (te.ensemble) {
        row["twin"]["h_eq_source"] = "ensemble_mean";
        row["twin"]["seeds"] = te.seeds;
        row["twin"]["standard_error_m"] = te.sigma_m;
        row["twin"]["plateau_count"] = te.plateau_count;
      }
      if (plateau) {
        twin_x.push_back(p.x);
        twin_y.push_back(p.y);
        twin_sd.push_back(sd_prime);
        twin_hp.push_back(k * h_twin);
      } else {
        row["twin"]["excluded_because"] = "no plateau: equilibrium not reached";
      }
      if (usable(h_lab)) {
        row["twin_vs_lab_relative_error"] = (h_twin - h_lab) / h_lab;
        if (te.ensemble) {
          const double z = twin_vs_lab_z(h_twin, te.sigma_m, h_lab,
                                         number_or_nan(r.thickness, "equilibrium_thickness_sd_m"));
          row["twin_vs_lab_z"] = std::isfinite(z) ? nlohmann::json(z) : nlohmann::json();
        }
      }
    }
    per_run.push_back(row);
  }

  nlohmann::json regressions;
  regressions["lab"] = fit_or_error(lab_x, lab_y);
  regressions["twin"] = fit_or_error(twin_x, twin_y);
  if (!field_fit.is_null()) regressions["field"] = field_fit;
  out["regressions"] = regressions;
  out["paper_comparison"] = paper_comparison(regressions);

  // K_c/K_r' for the predictions: the slope-2 fit of the lab runs, else the fallback.
  auto kc_from = [&](const nlohmann::json& fit) {
    return fit.contains("kc_over_kr") ? fit["kc_over_kr"].get<double>() : s.fallback_kc_over_kr;
  };
  const double kc_lab = kc_from(regressions["lab"]);
  const double kc_twin = kc_from(regressions["twin"]);
  out["kc_over_kr"] = {
      {"lab", kc_lab},
      {"lab_source",
       regressions["lab"].contains("kc_over_kr") ? "lab slope-2 fit" : "fallback 10^2.64"},
      {"twin", kc_twin},
      {"twin_source",
       regressions["twin"].contains("kc_over_kr") ? "twin slope-2 fit" : "fallback 10^2.64"}};

  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!std::isfinite(pending[i].sd)) continue;
    auto& row = per_run[i];
    const double k = pending[i].k;
    for (auto [label, kc] : {std::pair{"predicted_with_lab_kc", kc_lab},
                             std::pair{"predicted_with_twin_kc", kc_twin}}) {
      const double b = kc * s.rafted_concentration * pending[i].sd * pending[i].sd;
      nlohmann::json pred = {{"beta", b}};
      for (const char* form : kForms) {
        auto u = predicted_h_prime(form, b);
        pred[std::string(form) + "_thickness_m"] =
            u ? nlohmann::json(*u / k) : nlohmann::json(nullptr);
      }
      row[label] = pred;
    }
    // Eq 19 with the twin's free drift speed (the lab has no drift measurement).
    const double v = number_or_nan(runs[i].twin, "drift_speed_m_per_s");
    const double h = row["predicted_with_lab_kc"]["exact_thickness_m"].get<double>();
    if (std::isfinite(v)) {
      auto speed = theory::boundary_speed_m_per_s(v, runs[i].floe_thickness_m,
                                                  runs[i].incoming_concentration, h);
      row["boundary_speed_eq19_m_per_s"] =
          speed ? nlohmann::json(-*speed) : nlohmann::json(nullptr);
      row["boundary_speed_eq19_note"] =
          "eq 19 with the twin's drift speed, the exact h_eq and C0 of run.yaml; negative = upwave";
    }
  }
  out["runs"] = per_run;

  nlohmann::json forms = nlohmann::json::object();
  if (lab_sd.size() >= 2) {
    std::string best;
    double best_rms = std::numeric_limits<double>::infinity();
    for (const char* form : kForms) {
      auto f = fit_form(form, lab_sd, lab_hp, s.rafted_concentration);
      forms[form] = {{"kc_over_kr", f.kc_over_kr}, {"rms_log10_residual", f.rms_log10_residual}};
      if (f.rms_log10_residual < best_rms) {
        best_rms = f.rms_log10_residual;
        best = form;
      }
    }
    out["best_form_lab"] = best;
  }
  out["form_fits_lab"] = forms;

  // Twin vs lab over the runs that have both.
  double sum = 0.0, sum2 = 0.0;
  std::size_t n = 0, n_z = 0, z_above_2 = 0;
  bool any_ensemble = false;
  for (const auto& row : per_run) {
    if (row.contains("twin_vs_lab_relative_error")) {
      const double e = row["twin_vs_lab_relative_error"];
      sum += e;
      sum2 += e * e;
      ++n;
    }
    if (row.contains("twin_vs_lab_z")) {
      any_ensemble = true;
      if (row["twin_vs_lab_z"].is_number()) {
        ++n_z;
        if (std::fabs(row["twin_vs_lab_z"].get<double>()) > 2.0) ++z_above_2;
      }
    }
  }
  out["twin_vs_lab"] = {{"n", n},
                        {"mean_relative_error", n ? sum / n : NAN},
                        {"rms_relative_error", n ? std::sqrt(sum2 / n) : NAN}};
  // Only with a seed ensemble (N = 1 keeps the keys of before): how many runs' twin mean lies
  // more than 2 combined sigma from the lab.
  if (any_ensemble) {
    out["twin_vs_lab"]["n_z"] = n_z;
    out["twin_vs_lab"]["n_abs_z_above_2"] = z_above_2;
  }
  return out;
}

}  // namespace wavetank::report
