// wavetank calibrate camera IMAGES...: intrinsics and lens distortion from checkerboard views
// (findChessboardCorners, cornerSubPix, calibrateCamera), RMS reprojection error per view.
// The body, in the video plugin; the options are in apps/calibrate_camera.cpp.

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <sstream>

#include "bodies.hpp"
#include "core/error.hpp"
#include "video/calibration.hpp"
#include "video/camera.hpp"

namespace wavetank::app {
namespace {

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

}  // namespace

nlohmann::json calibrate_camera_body(const CameraArgs& a) {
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

}  // namespace wavetank::app
