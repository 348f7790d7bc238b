#pragma once
// The regressions Dai, Shen, Hopkins & Ackley (2004) state (PHYSICS.md section 3), side by
// side with ours: the tank's 8 runs against our lab and twin fits, the 16 frictionless and 11
// frictional DEM cases against our field groups (from a `wavetank sweep` results table).

#include <nlohmann/json.hpp>

namespace wavetank::report {

/// One row per comparison: {data, paper_source, paper{...}, ours{...} or ours_missing,
/// slope_ci_overlap, paper_slope_in_our_ci}. `regressions` is the analysis' "regressions"
/// object (lab, twin, field{groups{frictionless, frictional}}).
nlohmann::json paper_comparison(const nlohmann::json& regressions);

}  // namespace wavetank::report
