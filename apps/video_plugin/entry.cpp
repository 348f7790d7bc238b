// The video plugin's one entry (apps/video_plugin.hpp): the table of what the executable's
// video commands call, pointing into src/video and the bodies in this folder.

#include "bodies.hpp"
#include "video/pipeline.hpp"
#include "video/synth.hpp"
#include "video/synth_appearance.hpp"
#include "video/synth_floes.hpp"

namespace wavetank::app {
namespace {

class FloeVideoFile final : public FloeVideoWriter {
 public:
  FloeVideoFile(const video::FloeVideoSpec& spec, const std::string& video_path)
      : video_(spec, video_path) {}
  void add(const video::FloeFrame& frame) override { video_.add(frame); }
  int frames() const override { return video_.frames(); }
  nlohmann::json finish(const std::string& camera_path) override {
    return video_.finish(camera_path);
  }

 private:
  video::FloeVideo video_;
};

}  // namespace

extern "C" __attribute__((visibility("default"))) int wavetank_video_plugin_entry(
    VideoPlugin* out) {
  out->abi = kVideoPluginAbi;
  out->measure_run = &video::measure_run;
  out->measure_video = &video::measure_video;
  out->validate_synth_video = static_cast<void (*)(const video::SynthVideoSpec&)>(&video::validate);
  out->render_synthetic_video = &video::render_synthetic_video;
  out->validate_floe_video = static_cast<void (*)(const video::FloeVideoSpec&)>(&video::validate);
  out->open_floe_video = [](const video::FloeVideoSpec& spec, const std::string& video_path) {
    return std::unique_ptr<FloeVideoWriter>(new FloeVideoFile(spec, video_path));
  };
  out->glass_thickness_m = &video::glass_thickness_m;
  out->view_and_look_truth = &video::view_and_look_truth;
  out->calibrate_camera = &calibrate_camera_body;
  out->calibrate_window = &calibrate_window_body;
  return kVideoPluginAbi;
}

}  // namespace wavetank::app
