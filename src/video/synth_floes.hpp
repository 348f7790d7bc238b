#pragma once
// Side-window video rendered from floe states (`wavetank synth run`): each frame is a set of
// floes (centre and orientation) from a simulation, drawn through the camera model with the
// appearance stages of synth_appearance.hpp (water, lighting, bubbles, blur, noise, MJPG).
//
// What the window sees: the simulated strip is narrow and periodic across the flume, so it
// has no glass wall. The window plane is the vertical plane y = glass_y_m through the strip
// and the camera sees the pile's cut by that plane: every floe that crosses the plane, drawn
// by its section in it (for a vertical line in the plane, the floe spans what the twin's
// thickness probe measures on that line: the same geometry). A floe's full projected outline
// would show the envelope of the whole strip width, thicker than the strip-averaged
// thickness the twin's probes report (docs/video.md).

#include <nlohmann/json.hpp>

#include <opencv2/core.hpp>

#include <memory>
#include <string>
#include <vector>

#include "video/camera.hpp"
#include "video/synth_appearance.hpp"

namespace wavetank::video {

enum class FloeShape { kSquare, kDisc, kSphere };

/// One floe: centre (world x along the tank, y across, z up from calm water) and the rotation
/// whose columns are the body axes in world coordinates (body z = the plate's normal).
struct FloeBody {
  cv::Vec3d centre_m;
  cv::Matx33d rotation = cv::Matx33d::eye();
};

struct FloeFrame {
  double t_s = 0.0;        // time of the state (the water surface is drawn at this time)
  double wave_ramp = 1.0;  // start-up ramp factor of the wave at t_s
  std::vector<FloeBody> floes;
};

struct FloeVideoSpec : SynthView, SynthLook {
  double fps = 10.0;
  double barrier_x_m = 0.0;  // barrier comb drawn beyond it (0: none)
  FloeShape shape = FloeShape::kSquare;
  double floe_size_m = 0.05;        // side (square) or diameter (disc, sphere)
  double floe_thickness_m = 0.006;  // ignored for spheres
  double strip_width_m = 0.0;       // periodic width across the flume (0: not periodic)
  double glass_y_m = 0.0;           // the window plane
  // The imposed linear wave eta = ramp A cos(k x - omega t + phase).
  double wave_amplitude_m = 0.0;
  double wave_number_rad_per_m = 0.0;
  double omega_rad_per_s = 0.0;
  double wave_phase_rad = 0.0;
};

void validate(const FloeVideoSpec& spec);

/// Vertical extent [bottom, top] of a floe along the vertical line through (x, y); false when
/// the line misses it. The twin's probe geometry: the line meets the core plane at z_p and
/// the solid spans +- sqrt(r^2 - s^2) / |n_z| about it (s: in-plane distance to the core, r:
/// half the thickness); a floe standing on edge (|n_z| < 0.2) spans its bounding box.
bool floe_vertical_extent(const FloeVideoSpec& spec, const FloeBody& floe, double x_m, double y_m,
                          double& bottom_m, double& top_m);

/// Thickness the window sees at x: top of the topmost minus bottom of the bottommost floe
/// along the vertical line (x, glass_y_m) (0: no floe).
double glass_thickness_m(const FloeVideoSpec& spec, const std::vector<FloeBody>& floes, double x_m);

/// Renders frames one by one into an MJPG AVI (atomic) and writes the camera file.
class FloeVideo {
 public:
  FloeVideo(const FloeVideoSpec& spec, const std::string& video_path);
  ~FloeVideo();
  /// The frame as rendered before bubbles, blur, noise and compression (BGR float 0-255).
  const cv::Mat& draw(const FloeFrame& frame);
  /// Draws, degrades and appends one frame.
  void add(const FloeFrame& frame);
  int frames() const { return frames_; }
  /// Closes the video, renames it into place, writes the camera file; returns a summary.
  nlohmann::json finish(const std::string& camera_path);

 private:
  struct Interval {
    float bottom_m, top_m;
    std::uint32_t floe;
  };
  FloeVideoSpec spec_;
  WindowRaster raster_;
  Backdrop backdrop_;
  std::unique_ptr<MjpgFile> file_;
  cv::RNG rng_;
  cv::Mat image_, noise_, frame_;
  double node_x0_m_ = 0.0, node_dx_m_ = 0.0;
  std::vector<std::vector<Interval>> nodes_;  // per x node: floe sections in the window plane
  int frames_ = 0;
};

/// The frame drawn without degradation and converted to 8 bit (tests: a floe at a known
/// place appears at the right pixels).
cv::Mat render_floe_frame(const FloeVideoSpec& spec, const FloeFrame& frame);

}  // namespace wavetank::video
