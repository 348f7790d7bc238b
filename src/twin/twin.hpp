#pragma once
// The digital twin's public entry points: read a scene (or build one from a tank run) and
// simulate it. The JSON is the `wavetank twin` contract of DESIGN.md:
//   equilibrium_thickness_m, equilibrium_thickness_sd_m, equilibrium_reached,
//   profile{x_m[], thickness_m[]}, thickness_history{t_s[], h_m[]}, boundary{t_s[], x0_m[]},
//   boundary_speed_m_per_s, drift_speed_m_per_s, floes, steps, dt_s, wall_s, warnings,
//   settings{...what was derived}, contacts{...}, energy{...}.

#include <nlohmann/json.hpp>

#include <string>

#include "core/progress.hpp"
#include "core/run_file.hpp"
#include "twin/scene.hpp"

namespace wavetank::twin {

struct SimulationOptions {
  int threads = 0;  // 0: OpenMP's default
  Verbosity verbosity = Verbosity::kQuiet;
  std::string vtk_dir;              // non-empty: write .vtp frames there
  double vtk_every_s = 0.0;         // 0: at the probe interval
  std::string checkpoint_path;      // non-empty: write checkpoints there
  double checkpoint_every_s = 0.0;  // simulated seconds between checkpoints
  std::string resume_path;          // non-empty: continue from this checkpoint
  double stop_after_s = 0.0;        // > 0: stop early at this simulated time (tests)
};

/// Runs the scene and returns the DESIGN.md JSON. Throws NumericalError on blow-up,
/// InputError on an impossible setting (e.g. a dt above the stability limit).
nlohmann::json simulate(const Scene& scene, const SimulationOptions& options);

}  // namespace wavetank::twin
