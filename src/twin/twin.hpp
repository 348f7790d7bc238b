#pragma once
// The digital twin's public entry points: read a scene (or build one from a tank run) and
// simulate it. The JSON is the `wavetank twin` contract of DESIGN.md:
//   equilibrium_thickness_m, equilibrium_thickness_sd_m, equilibrium_reached,
//   profile{x_m[], thickness_m[]}, thickness_history{t_s[], h_m[]}, boundary{t_s[], x0_m[]},
//   boundary_speed_m_per_s, drift_speed_m_per_s, floes, steps, dt_s, wall_s, warnings,
//   settings{...what was derived}, contacts{...}, energy{...}.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <functional>
#include <span>
#include <string>

#include "core/progress.hpp"
#include "core/run_file.hpp"
#include "twin/scene.hpp"

namespace wavetank::twin {

/// What an observer sees of the floes at a frame time: views into the simulation's arrays,
/// valid only during the call (nothing is copied or stored).
struct FrameState {
  double time_s = 0.0;     // simulation time of the state (within half a step of the frame)
  double wave_ramp = 1.0;  // start-up ramp factor of the imposed wave at time_s
  std::span<const Eigen::Vector3d> x;     // floe centres (world, m)
  std::span<const Eigen::Quaterniond> q;  // floe orientations (body z = plate normal)
  ShapeKind shape = ShapeKind::kSquare;
  double size_m = 0.0;       // side (square) or diameter (disc, sphere)
  double thickness_m = 0.0;  // plate thickness (sphere: its diameter)
};

/// Called at each frame time t = frame_from_s + k frame_every_s (k = 0, 1, ...) with the first
/// state at or after it (within half a step).
using FrameObserver = std::function<void(double frame_t_s, const FrameState& state)>;

struct SimulationOptions {
  int threads = 0;  // 0: OpenMP's default
  Verbosity verbosity = Verbosity::kQuiet;
  std::string vtk_dir;              // non-empty: write .vtp frames there
  double vtk_every_s = 0.0;         // 0: at the probe interval
  std::string checkpoint_path;      // non-empty: write checkpoints there
  double checkpoint_every_s = 0.0;  // simulated seconds between checkpoints
  std::string resume_path;          // non-empty: continue from this checkpoint
  double stop_after_s = 0.0;        // > 0: stop early at this simulated time (tests)
  FrameObserver on_frame;           // empty: no frames are produced (nothing is stored)
  double frame_every_s = 0.0;       // frame interval (> 0 when on_frame is set)
  double frame_from_s = 0.0;        // time of the first frame
};

/// Runs the scene and returns the DESIGN.md JSON. Throws NumericalError on blow-up,
/// InputError on an impossible setting (e.g. a dt above the stability limit).
nlohmann::json simulate(const Scene& scene, const SimulationOptions& options);

}  // namespace wavetank::twin
