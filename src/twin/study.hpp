#pragma once
// `wavetank study twin`: error against run time (work-precision) for the time-step choices,
// and what the fidelity presets and the linear-damping reading do to the tank results.
// Writes study_twin.csv and study_twin.png (gnuplot) to the output directory.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace wavetank::twin {

struct StudyOptions {
  std::string out_dir;
  std::vector<double> dt_safety = {0.8, 0.4, 0.2, 0.1, 0.05};
  bool tank = true;            // also run the tank scene at low and default fidelity
  bool full_fidelity = false;  // add the (slow) full-fidelity tank run
  double tank_amplitude_m = 0.025;
  int repeats = 3;  // timing repeats: the median wall time is reported
};

/// Runs the study; returns its rows as JSON (also written as CSV, plus a PNG when gnuplot
/// is available).
nlohmann::json run_twin_study(const StudyOptions& options);

}  // namespace wavetank::twin
