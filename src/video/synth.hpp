#pragma once
// Synthetic side-window video with known truth: a pile of square floes seen side-on, a
// rafted zone of thickness h_eq against the barrier behind a linear transition whose midpoint
// x0(t) advances upwave at a given speed, single floes of concentration C0 drifting in, the
// whole pile heaving with a linear wave; water tint, meniscus, lighting gradient, bubbles,
// blur, noise and MJPG compression (OpenCV VideoWriter). The camera file written alongside has
// the window homography the rendering used (and its lens distortion, if any).

#include <nlohmann/json.hpp>

#include <opencv2/core.hpp>

#include <string>

#include "video/camera.hpp"
#include "video/synth_appearance.hpp"

namespace wavetank::video {

struct SynthVideoSpec : SynthView, SynthLook {
  // Image and timing (SynthView: size and view): the defaults keep a sample video near
  // 2.5 MB (issue 4: <= 3 MB).
  double fps = 10.0;
  double duration_s = 30.0;
  double t0_s = 0.0;  // run time of the first frame
  // Pile and floes.
  double barrier_x_m = 15.0;
  double floe_size_m = 0.05;
  double floe_thickness_m = 0.006;
  double concentration = 0.8;       // C0 of the incoming single floes
  double freeboard_fraction = 0.1;  // 1 - rho_i/rho_w for 900/1000 kg/m^3
  double equilibrium_thickness_m = 0.03;
  double transition_length_m = 0.2;
  double x0_start_m = 14.55;               // boundary at t = t0_s
  double boundary_speed_m_per_s = -0.002;  // negative: upwave
  double drift_speed_m_per_s = 0.01;       // single floes moving towards the barrier
  // Wave (heave of pile and waterline).
  double frequency_hz = 0.86;
  double wave_number_rad_per_m = 0.0;  // 0: deep water, omega^2 / g
  double heave_amplitude_m = 0.01;
};

/// Validates the spec (InputError naming the field on a bad value).
void validate(const SynthVideoSpec& spec);

/// Truth envelope thickness at (x, t): h_eq on the plateau, the linear transition, d where a
/// single floe is, 0 in gaps and beyond the barrier.
double synth_thickness_m(const SynthVideoSpec& spec, double x_m, double t_s);

/// Truth boundary x0(t).
double synth_boundary_m(const SynthVideoSpec& spec, double t_s);

/// Renders the video (MJPG AVI) and writes the camera file, both atomically. Returns the truth
/// ("thickness" part of truth.json): equilibrium_thickness_m, boundary_speed_m_per_s, ...
nlohmann::json render_synthetic_video(const SynthVideoSpec& spec, const std::string& video_path,
                                      const std::string& camera_path);

/// The camera model the renderer uses for `spec`: synth_camera(const SynthView&) of
/// synth_appearance.hpp.

}  // namespace wavetank::video
