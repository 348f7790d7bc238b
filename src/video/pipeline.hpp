#pragma once
// `wavetank thickness`: the pile thickness measurement from side-window video.
// JSON contract (DESIGN.md): equilibrium_thickness_m, equilibrium_thickness_sd_m, layers,
// profile{x_m[], thickness_m[]}, boundary{t_s[], x0_m[]}, boundary_speed_m_per_s, frames,
// warnings; plus boundary_speed_ci95_m_per_s[2], thickness_history{t_s[], h_m[]} (plateau
// thickness per wave period) and diagnostics (see docs/video.md).

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "core/progress.hpp"
#include "core/run_file.hpp"

namespace wavetank::video {

struct ThicknessOptions {
  int stride = 1;                        // process every stride-th frame (others grabbed only)
  std::optional<double> start_s, end_s;  // run-time window (video.t0_s + frame / fps)
  std::string overlay_path;              // .png (last processed frame) or .avi (all processed)
  std::optional<double> frequency_hz;    // wave frequency; default run's wave.frequency_hz,
                                         // else estimated from the heave of the pile
  double column_step_px = 2.0;           // profile column spacing in image pixels
  double dz_m = 0.0;                     // vertical sample spacing, 0: one image pixel
  double fps = 0.0;                      // overrides the container's rate (image sequences)
  Verbosity verbosity = Verbosity::kQuiet;
};

/// What the measurement needs besides the video.
struct VideoInputs {
  std::string video_path;
  std::string camera_path;
  double t0_s = 0.0;
  double floe_thickness_m = 0.006;
  double concentration = 1.0;          // C0 of the incoming floes
  std::optional<double> barrier_x_m;   // columns at and beyond are masked
  std::optional<double> frequency_hz;  // nominal wave frequency
  // rho_i / rho_w of the floes, for the draft of a pile whose top hides in the meniscus
  // (meniscus.hpp); run.yaml floes.density_kg_m3 / water_density_kg_m3, default 900 / 1000.
  double density_ratio = 0.9;
  bool meniscus_correction = true;  // false: always top - bottom (tests: the bias it removes)
};

/// Measures a run directory's video (run.video is required: InputError otherwise).
nlohmann::json measure_run(const wavetank::RunSpec& run, const ThicknessOptions& options);

/// Measures a video with an explicit camera file.
nlohmann::json measure_video(const VideoInputs& inputs, const ThicknessOptions& options);

}  // namespace wavetank::video
