// wavetank calibrate camera IMAGES...: intrinsics and lens distortion from checkerboard views.
// The options; the body (OpenCV) runs in the video plugin (video_plugin/calibrate_camera.cpp).

#include "commands.hpp"
#include "video_plugin.hpp"

namespace wavetank::app {

void register_calibrate_camera(CLI::App& calibrate, AppState& /*state*/) {
  auto* sub = calibrate.add_subcommand(
      "camera", "camera intrinsics and lens distortion from checkerboard images");
  auto args = std::make_shared<CameraArgs>();
  auto common = std::make_shared<CommonOptions>();
  add_common_options(*sub, *common);
  sub->add_option("images", args->images, "checkerboard images (PNG, JPEG, ...)")->required();
  sub->add_option("--board", args->board, "inner corners COLSxROWS")->capture_default_str();
  sub->add_option("--square-m", args->square_m, "checkerboard square size (m)")
      ->capture_default_str();
  sub->add_flag("--k3", args->k3, "also fit the sixth-order radial term k3");
  sub->add_option("--out", args->out, "camera file to write (OpenCV FileStorage YAML)")->required();
  sub->callback([args, common] {
    apply_threads(*common);
    emit_result(*common, video_plugin().calibrate_camera(*args));
  });
}

}  // namespace wavetank::app
