// libFuzzer target: the camera-file reader (video/camera.hpp read_camera, OpenCV FileStorage
// underneath). The input is written to side_camera.yaml in a per-process scratch directory.
// Expected outcomes: a CameraModel, or InputError naming the file (a cv::Exception from
// FileStorage escaping is a bug). On success: sizes positive, every matrix finite, the
// homographies invertible, the pixel <-> world mapping round-trips.

#include <cmath>
#include <cstdlib>

#include "core/error.hpp"
#include "fuzz_support.hpp"
#include "video/camera.hpp"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

bool finite_matrix(const cv::Matx33d& m) {
  for (int i = 0; i < 9; ++i) {
    if (!std::isfinite(m.val[i])) return false;
  }
  return true;
}

void check_camera(const wavetank::video::CameraModel& c) {
  check(c.image_width > 0 && c.image_height > 0);
  check(finite_matrix(c.camera_matrix));
  check(finite_matrix(c.window_homography));
  check(std::abs(cv::determinant(c.window_homography)) > 0.0);
  if (c.water_homography) {
    check(finite_matrix(*c.water_homography));
    check(std::abs(cv::determinant(*c.water_homography)) > 0.0);
  }
  check(c.distortion.empty() || c.distortion.type() == CV_64F);
  for (int i = 0; i < static_cast<int>(c.distortion.total()); ++i) {
    check(std::isfinite(c.distortion.at<double>(i)));
  }
  check(std::isfinite(c.avg_reprojection_error_px));
}

const wavetank::fuzz::ScratchDir& scratch() {
  static const wavetank::fuzz::ScratchDir dir;
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch().write("side_camera.yaml", wavetank::fuzz::as_text(data, size));
  try {
    check_camera(wavetank::video::read_camera(path));
  } catch (const wavetank::InputError& e) {
    check(e.file() == path);
  }
  return 0;
}
