// wavetank calibrate window: the window (and water) homography from a target of known points.
// The options; the body (OpenCV) runs in the video plugin (video_plugin/calibrate_window.cpp).

#include "commands.hpp"
#include "video_plugin.hpp"

namespace wavetank::app {

void register_calibrate_window(CLI::App& calibrate, AppState& /*state*/) {
  auto* sub = calibrate.add_subcommand(
      "window", "window (and water) homography from a target of known points");
  auto args = std::make_shared<WindowArgs>();
  auto common = std::make_shared<CommonOptions>();
  add_common_options(*sub, *common);
  auto& a = *args;
  sub->add_option("--camera", a.camera, "camera file (intrinsics); updated in place unless --out")
      ->required();
  sub->add_option("--out", a.out, "camera file to write");
  sub->add_option("--image", a.image, "image of a checkerboard target on the window");
  sub->add_option("--board", a.board, "inner corners COLSxROWS")->capture_default_str();
  sub->add_option("--square-m", a.square_m, "square size (m)")->capture_default_str();
  sub->add_option("--origin-x-m", a.origin_x_m, "x of the target's top-left inner corner");
  sub->add_option("--origin-z-m", a.origin_z_m, "z of the target's top-left inner corner");
  sub->add_option("--points", a.points_csv,
                  "CSV u_px,v_px,x_m,z_m[,medium=air|water] of known points");
  sub->callback([args, common] {
    apply_threads(*common);
    emit_result(*common, video_plugin().calibrate_window(*args));
  });
}

}  // namespace wavetank::app
