// wavetank calibrate camera IMAGES...: intrinsics and lens distortion from checkerboard views
// (findChessboardCorners, cornerSubPix, calibrateCamera), RMS reprojection error per view.

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <sstream>

#include "commands.hpp"
#include "core/error.hpp"
#include "video/calibration.hpp"
#include "video/camera.hpp"

namespace wavetank::app {
namespace {

struct CameraArgs {
  std::vector<std::string> images;
  std::string board = "9x6";
  double square_m = 0.025;
  bool k3 = false;
  std::string out;
};

cv::Size parse_board(const std::string& text) {
  int w = 0, h = 0;
  char x = 0;
  std::istringstream in(text);
  if (!(in >> w >> x >> h) || x != 'x' || w < 2 || h < 2) {
    throw InputError("", "--board",
                     "expected inner corners as COLSxROWS, e.g. 9x6, got '" + text + "'");
  }
  return {w, h};
}

nlohmann::json run(const CameraArgs& a) {
  const cv::Size board = parse_board(a.board);
  std::vector<cv::Mat> images;
  for (const auto& path : a.images) {
    cv::Mat m = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (m.empty()) throw InputError(path, "", "cannot read the image");
    images.push_back(m);
  }
  auto cal = video::calibrate_camera(images, board, a.square_m, a.k3);
  nlohmann::json warnings = nlohmann::json::array();
  // Keep an existing file's window/water homographies: recalibrating the lens must not lose them.
  if (std::filesystem::exists(a.out)) {
    try {
      const auto old = video::read_camera(a.out);
      cal.camera.window_homography = old.window_homography;
      cal.camera.water_homography = old.water_homography;
    } catch (const InputError&) {
      warnings.push_back("existing " + a.out + " unreadable: its homographies were not kept");
    }
  } else {
    warnings.push_back("window_homography is the identity: run 'wavetank calibrate window' next");
  }
  video::write_camera(a.out, cal.camera);
  nlohmann::json j;
  j["camera_file"] = a.out;
  j["image_width"] = cal.camera.image_width;
  j["image_height"] = cal.camera.image_height;
  j["fx_px"] = cal.camera.camera_matrix(0, 0);
  j["fy_px"] = cal.camera.camera_matrix(1, 1);
  j["cx_px"] = cal.camera.camera_matrix(0, 2);
  j["cy_px"] = cal.camera.camera_matrix(1, 2);
  std::vector<double> dist(cal.camera.distortion.begin<double>(),
                           cal.camera.distortion.end<double>());
  j["distortion_coefficients"] = dist;
  j["rms_px"] = cal.rms_px;
  j["avg_reprojection_error_px"] = cal.camera.avg_reprojection_error_px;
  nlohmann::json views = nlohmann::json::array();
  for (std::size_t i = 0; i < cal.used_views.size(); ++i) {
    views.push_back({{"image", a.images[cal.used_views[i]]}, {"rms_px", cal.view_rms_px[i]}});
  }
  j["views"] = views;
  j["views_used"] = cal.used_views.size();
  j["views_given"] = a.images.size();
  j["warnings"] = warnings;
  return j;
}

}  // namespace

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
    emit_result(*common, run(*args));
  });
}

}  // namespace wavetank::app
