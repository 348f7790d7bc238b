#pragma once
// The video part (src/video and the command bodies that need OpenCV) is a module,
// wavetank_video_plugin.so, loaded with dlopen by the first command that needs video: OpenCV
// pulls in some 240 shared libraries (FFmpeg, GStreamer, GDAL, ...) whose loading and
// relocation cost every process 0.25 s, so the executable links none of it and `wavetank
// waves` never pays for it (docs/video.md, "The video plugin").
//
// The interface is a table of plain function pointers filled by the plugin's one extern "C"
// entry. The types crossing it are the video headers' value types, whose OpenCV members
// (cv::Scalar, cv::Vec3d, cv::Matx33d) are header-only: the executable includes OpenCV's
// headers but links no OpenCV symbol (tests/apps checks its NEEDED entries).

#include <nlohmann/json.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/run_file.hpp"
#include "video/pipeline.hpp"
#include "video/synth.hpp"
#include "video/synth_floes.hpp"

namespace wavetank::app {

/// `wavetank calibrate camera` arguments (its body runs in the plugin).
struct CameraArgs {
  std::vector<std::string> images;
  std::string board = "9x6";
  double square_m = 0.025;
  bool k3 = false;
  std::string out;
};

/// `wavetank calibrate window` arguments (its body runs in the plugin).
struct WindowArgs {
  std::string camera;
  std::string out;
  std::string image;
  std::string board = "9x6";
  double square_m = 0.025;
  std::optional<double> origin_x_m, origin_z_m;
  std::string points_csv;
};

/// synth run's renderer: video::FloeVideo behind an interface, so that its destructor (and
/// its cv::Mat members) stay in the plugin.
class FloeVideoWriter {
 public:
  virtual ~FloeVideoWriter() = default;
  virtual void add(const video::FloeFrame& frame) = 0;
  virtual int frames() const = 0;
  virtual nlohmann::json finish(const std::string& camera_path) = 0;
};

/// Raised by `kVideoPluginAbi` whenever the table below changes: an old plugin next to a new
/// executable is refused by name instead of crashing.
inline constexpr int kVideoPluginAbi = 1;

struct VideoPlugin {
  int abi = 0;
  // wavetank thickness, study thickness, the campaign's video stage (video/pipeline.hpp).
  nlohmann::json (*measure_run)(const RunSpec& run, const video::ThicknessOptions& options);
  nlohmann::json (*measure_video)(const video::VideoInputs& inputs,
                                  const video::ThicknessOptions& options);
  // synth video, study thickness (video/synth.hpp).
  void (*validate_synth_video)(const video::SynthVideoSpec& spec);
  nlohmann::json (*render_synthetic_video)(const video::SynthVideoSpec& spec,
                                           const std::string& video_path,
                                           const std::string& camera_path);
  // synth run (video/synth_floes.hpp, video/synth_appearance.hpp).
  void (*validate_floe_video)(const video::FloeVideoSpec& spec);
  std::unique_ptr<FloeVideoWriter> (*open_floe_video)(const video::FloeVideoSpec& spec,
                                                      const std::string& video_path);
  double (*glass_thickness_m)(const video::FloeVideoSpec& spec,
                              const std::vector<video::FloeBody>& floes, double x_m);
  nlohmann::json (*view_and_look_truth)(const video::SynthView& view, const video::SynthLook& look);
  // calibrate camera / window: the whole body (images are cv::Mat).
  nlohmann::json (*calibrate_camera)(const CameraArgs& args);
  nlohmann::json (*calibrate_window)(const WindowArgs& args);
};

/// The entry the plugin exports: fills `out` (abi included) and returns kVideoPluginAbi.
extern "C" int wavetank_video_plugin_entry(VideoPlugin* out);

/// The plugin, loaded on first call from WAVETANK_VIDEO_PLUGIN if set, else next to the
/// executable (/proc/self/exe's directory), else ../lib/wavetank/ from it (the install
/// layout). InputError naming the path tried (exit 2) when it is missing or unloadable.
const VideoPlugin& video_plugin();

}  // namespace wavetank::app
