#pragma once
// `wavetank study twin`: error against run time (work-precision) for the time-step choices,
// and what the fidelity presets and the linear-damping reading do to the tank results.
// Writes study_twin.csv, study_twin.png and study_twin_tank.png (gnuplot) to the output
// directory.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "twin/scene.hpp"

namespace wavetank::twin {

struct StudyOptions {
  std::string out_dir;
  std::vector<double> dt_safety = {0.8, 0.4, 0.2, 0.1, 0.05};
  bool tank = true;            // also run the tank scene at low and default fidelity
  bool full_fidelity = false;  // add the (slow) full-fidelity tank run
  // add the default strip at the full preset's numerics (the reference of study_twin_tank.png)
  bool full_numerics = false;
  double tank_amplitude_m = 0.025;
  int repeats = 3;  // timing repeats: the median wall time is reported
  // The near-feeder error study (docs/twin.md "Field cases at speed"): a reduced field case with
  // the far feeder (the paper's setup) against the near feeder, and the near feeder at a
  // quarter of the step (the dt check: h_eq within 5 %).
  bool feeder = false;
  std::string feeder_scene;       // far-feeder scene (empty: the built-in reduced field case)
  double feeder_gap_m = 30.0;     // the near feeder's gap
  bool feeder_quarter_dt = true;  // also the near feeder at dt / 4
  // The ensemble dt check: the near row and its dt / 4 row each at this many values of
  // supply.seed (the scene's seed, seed + 1, ...); 1 is the single-run study of before.
  int feeder_seeds = 1;
};

/// Mean, sample standard deviation (n - 1) and standard error of the mean of an ensemble of
/// h_eq (one per seed); sd and standard error are NaN for n = 1 (no noise estimate).
struct EnsembleSummary {
  int n = 0;
  double mean_m = 0.0;
  double sd_m = 0.0;
  double standard_error_m = 0.0;
};
EnsembleSummary summarize_ensemble(const std::vector<double>& values_m);

/// The ensemble dt check: d = (mean(run) - mean(quarter)) / mean(quarter), its standard error
/// (delta method, the two ensembles independent), the Welch-Satterthwaite degrees of freedom
/// and the verdict of the two one-sided tests at 5 %: "pass" when the 90 % interval
/// |d| + t(0.95, dof) se lies inside the threshold, "fail" when |d| - t(0.95, dof) se lies
/// outside it, "undecided" between (the noise too large to tell), "no_noise_estimate" when
/// either ensemble has one member.
struct DtCheck {
  double relative_difference = 0.0;
  double relative_difference_se = 0.0;
  double dof = 0.0;
  double t_quantile = 0.0;  // t(0.95, dof)
  double threshold = 0.05;
  std::string verdict;
};
DtCheck ensemble_dt_check(const EnsembleSummary& run, const EnsembleSummary& quarter,
                          double threshold = 0.05);

/// The reduced field case of the feeder study: 1 m discs (Table 4's field values), H 5 m,
/// 80 m waves (deep), 150 m x 2.5 m periodic, feeder at x = 1 m at C0 = 0.8, 1000 s.
Scene reduced_field_scene();

/// The feeder study's dt check scene (row near_dt_quarter): the whole chain at a quarter of the
/// step: run.dt_s (or run.dt_safety, auto dt) and the far_flux pre-run's far_flux_dt_safety.
Scene quarter_step_scene(const Scene& scene);

/// Runs the study; returns its rows as JSON (also written as CSV, plus a PNG when gnuplot
/// is available).
nlohmann::json run_twin_study(const StudyOptions& options);

}  // namespace wavetank::twin
