#include "report/paper.hpp"

#include <cmath>
#include <string>

namespace wavetank::report {
namespace {

// What the paper states; a value it does not state is NaN (its DEM slopes are given only as
// 95 % intervals).
struct PaperFit {
  const char* name;
  double slope;
  double slope_lo, slope_hi;
  double intercept;
  double intercept_lo, intercept_hi;
  double f_statistic;
};

constexpr double kUnstated = NAN;
constexpr PaperFit kPaperTank{"tank, 8 runs", 2.07, 1.2, 2.94, -2.12, -2.55, -1.69, 33.76};
constexpr PaperFit kPaperFrictionless{
    "DEM, 16 frictionless cases", kUnstated, 1.46, 2.04, 2.64, 2.01, 3.26, 171.0};
constexpr PaperFit kPaperFrictional{
    "DEM, 11 cases with friction 0.35", kUnstated, 1.6, 2.07, 3.42, 2.84, 4.0, 316.0};

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

nlohmann::json paper_json(const PaperFit& p) {
  return {{"source", p.name},
          {"slope", number_or_null(p.slope)},
          {"slope_ci95", {p.slope_lo, p.slope_hi}},
          {"intercept", p.intercept},
          {"intercept_ci95", {p.intercept_lo, p.intercept_hi}},
          {"f_statistic", p.f_statistic}};
}

nlohmann::json row(const std::string& data, const PaperFit& paper, const nlohmann::json* ours,
                   const char* missing) {
  nlohmann::json r = {{"data", data}, {"paper", paper_json(paper)}};
  if (ours == nullptr || !ours->contains("slope_ci95")) {
    r["ours_missing"] = ours != nullptr && ours->contains("error")
                            ? (*ours)["error"].get<std::string>()
                            : std::string(missing);
    return r;
  }
  r["ours"] = {{"n", (*ours).value("n", 0)},
               {"slope", (*ours)["slope"]},
               {"slope_ci95", (*ours)["slope_ci95"]},
               {"intercept", (*ours)["intercept"]},
               {"intercept_ci95", (*ours)["intercept_ci95"]},
               {"f_statistic", (*ours)["f_statistic"]},
               {"f_critical_99", (*ours)["f_critical_99"]}};
  // The slope-2 fit's constant (the intercept when the slope is fixed at the theory's 2).
  for (const char* key : {"kc_over_kr", "kc_over_kr_ci95"}) {
    if (ours->contains(key)) r["ours"][key] = (*ours)[key];
  }
  const double lo = (*ours)["slope_ci95"][0].get<double>();
  const double hi = (*ours)["slope_ci95"][1].get<double>();
  r["slope_ci_overlap"] = lo <= paper.slope_hi && paper.slope_lo <= hi;
  if (std::isfinite(paper.slope))
    r["paper_slope_in_our_ci"] = lo <= paper.slope && paper.slope <= hi;
  return r;
}

const nlohmann::json* find(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_object() ? &j[key] : nullptr;
}

}  // namespace

nlohmann::json paper_comparison(const nlohmann::json& regressions) {
  constexpr const char* kNoField =
      "no field results: run `wavetank sweep sample_data/scenes/field_cases.yaml --out DIR`, "
      "then `wavetank campaign --field DIR/results.csv` (or ship it as "
      "CAMPAIGN_DIR/field_reduced/results.csv, picked up by default)";
  const nlohmann::json* field = find(regressions, "field");
  const nlohmann::json* groups = field ? find(*field, "groups") : nullptr;
  nlohmann::json rows = nlohmann::json::array();
  rows.push_back(row("lab (video h_eq)", kPaperTank, find(regressions, "lab"), "no lab fit"));
  rows.push_back(row("twin (tank scenes)", kPaperTank, find(regressions, "twin"), "no twin fit"));
  // A field table that could not be fitted gives its error in both rows.
  const nlohmann::json* unfitted = field && field->contains("error") ? field : nullptr;
  // The field rows name where the table came from (e.g. "reduced field preset": not the
  // paper's 600 m x 4000 s runs), so nobody mistakes it for paper grade.
  const std::string label = field && field->contains("label") && (*field)["label"].is_string()
                                ? " (" + (*field)["label"].get<std::string>() + ")"
                                : std::string();
  rows.push_back(row("field frictionless" + label, kPaperFrictionless,
                     groups ? find(*groups, "frictionless") : unfitted, kNoField));
  rows.push_back(row("field frictional" + label, kPaperFrictional,
                     groups ? find(*groups, "frictional") : unfitted, kNoField));
  return rows;
}

}  // namespace wavetank::report
