// wavetank calibrate window: the window homography (undistorted pixel -> (x_m, z_m) on the
// window plane) from an image of a checkerboard target of known position, or from a CSV of
// known points; points below the waterline (medium = water) give the water homography.
// The body, in the video plugin; the options are in apps/calibrate_window.cpp.

#include <opencv2/imgcodecs.hpp>

#include <optional>
#include <sstream>

#include "bodies.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "video/calibration.hpp"
#include "video/camera.hpp"

namespace wavetank::app {
namespace {

nlohmann::json fit_json(const video::HomographyFit& f) {
  return {{"points", f.residual_m.size()}, {"rms_m", f.rms_m}, {"max_m", f.max_m}};
}

}  // namespace

nlohmann::json calibrate_window_body(const WindowArgs& a) {
  video::CameraModel cam = video::read_camera(a.camera);
  const std::string out = a.out.empty() ? a.camera : a.out;
  nlohmann::json j;
  if (!a.points_csv.empty() == !a.image.empty()) {
    throw InputError("", "--points/--image", "give exactly one of them");
  }
  std::vector<cv::Point2d> air_px, air_m, water_px, water_m;
  if (!a.points_csv.empty()) {
    CsvOptions o;
    o.required_columns = {"u_px", "v_px", "x_m", "z_m"};
    o.text_columns = {"medium"};
    const auto t = read_csv(a.points_csv, o);
    const bool has_medium = t.has("medium");
    for (std::size_t r = 0; r < t.rows(); ++r) {
      const cv::Point2d px(t.column("u_px")[r], t.column("v_px")[r]);
      const cv::Point2d w(t.column("x_m")[r], t.column("z_m")[r]);
      const std::string medium = has_medium ? t.text_column("medium")[r] : "air";
      if (medium == "water") {
        water_px.push_back(px);
        water_m.push_back(w);
      } else if (medium == "air") {
        air_px.push_back(px);
        air_m.push_back(w);
      } else {
        throw InputError(a.points_csv,
                         "line " + std::to_string(t.line_of_row(r)) + ", column 'medium'",
                         "expected air or water, got '" + medium + "'");
      }
    }
  } else {
    if (!a.origin_x_m || !a.origin_z_m) {
      throw InputError("", "--origin-x-m/--origin-z-m",
                       "needed with --image: the target's top-left inner corner");
    }
    int w = 0, h = 0;
    char x = 0;
    std::istringstream in(a.board);
    if (!(in >> w >> x >> h) || x != 'x' || w < 2 || h < 2)
      throw InputError("", "--board", "expected COLSxROWS");
    const cv::Mat img = cv::imread(a.image, cv::IMREAD_GRAYSCALE);
    if (img.empty()) throw InputError(a.image, "", "cannot read the image");
    if (img.cols != cam.image_width || img.rows != cam.image_height) {
      throw InputError(a.image, "image size", "does not match the camera file");
    }
    const auto corners = video::find_board(img, {w, h});
    if (!corners) throw InputError(a.image, "", "the checkerboard target was not found");
    air_px.assign(corners->begin(), corners->end());
    air_m = video::board_points({w, h}, a.square_m, {*a.origin_x_m, *a.origin_z_m});
  }
  const auto fit = video::fit_homography(cam, air_px, air_m);
  cam.window_homography = fit.homography;
  j["window"] = fit_json(fit);
  if (!water_px.empty()) {
    const auto wfit = video::fit_homography(cam, water_px, water_m);
    cam.water_homography = wfit.homography;
    j["water"] = fit_json(wfit);
  }
  video::write_camera(out, cam);
  j["camera_file"] = out;
  j["warnings"] = nlohmann::json::array();
  return j;
}

}  // namespace wavetank::app
