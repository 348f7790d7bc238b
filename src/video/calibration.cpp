#include "video/calibration.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "core/error.hpp"

namespace wavetank::video {
namespace {

// cornerSubPix: an 11x11 window (half size 5) is OpenCV's sample default; stop at 30
// iterations or 0.001 px.
constexpr int kSubPixHalfWindow = 5;
const cv::TermCriteria kSubPixCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-3);

// Point sets whose spread across their main direction is below 1e-9 of the spread along it
// are collinear for any practical purpose.
constexpr double kCollinearRatio = 1e-9;

}  // namespace

std::optional<std::vector<cv::Point2f>> find_board(const cv::Mat& image, cv::Size inner) {
  cv::Mat grey;
  if (image.channels() == 3)
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else
    grey = image;
  std::vector<cv::Point2f> corners;
  const int flags = cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE;
  if (!cv::findChessboardCorners(grey, inner, corners, flags)) return std::nullopt;
  cv::cornerSubPix(grey, corners, {kSubPixHalfWindow, kSubPixHalfWindow}, {-1, -1},
                   kSubPixCriteria);
  return corners;
}

CameraCalibration calibrate_camera(const std::vector<cv::Mat>& images, cv::Size inner,
                                   double square_m, bool k3) {
  if (images.empty()) throw InputError("", "images", "no calibration images given");
  if (!(square_m > 0)) throw InputError("", "--square-m", "expected a positive square size");
  const cv::Size size = images.front().size();
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image_points;
  CameraCalibration out;
  std::vector<cv::Point3f> board;
  for (int r = 0; r < inner.height; ++r) {
    for (int c = 0; c < inner.width; ++c) {
      board.emplace_back(static_cast<float>(c * square_m), static_cast<float>(r * square_m), 0.0f);
    }
  }
  for (std::size_t i = 0; i < images.size(); ++i) {
    if (images[i].size() != size) {
      throw InputError("", "image " + std::to_string(i), "size differs from the first image");
    }
    if (auto corners = find_board(images[i], inner)) {
      image_points.push_back(*corners);
      object.push_back(board);
      out.used_views.push_back(static_cast<int>(i));
    }
  }
  if (static_cast<int>(image_points.size()) < kMinCalibrationViews) {
    throw InputError("", "images",
                     "the board was found in " + std::to_string(image_points.size()) + " of " +
                         std::to_string(images.size()) + " images; at least " +
                         std::to_string(kMinCalibrationViews) + " views are needed");
  }
  cv::Mat k, dist;
  std::vector<cv::Mat> rvecs, tvecs;
  const int flags = k3 ? 0 : cv::CALIB_FIX_K3;
  out.rms_px = cv::calibrateCamera(object, image_points, size, k, dist, rvecs, tvecs, flags);
  double total = 0;
  std::size_t count = 0;
  for (std::size_t v = 0; v < object.size(); ++v) {
    std::vector<cv::Point2f> proj;
    cv::projectPoints(object[v], rvecs[v], tvecs[v], k, dist, proj);
    double ss = 0;
    for (std::size_t p = 0; p < proj.size(); ++p) {
      const cv::Point2f e = proj[p] - image_points[v][p];
      ss += e.dot(e);
    }
    out.view_rms_px.push_back(std::sqrt(ss / proj.size()));
    total += ss;
    count += proj.size();
  }
  out.camera.image_width = size.width;
  out.camera.image_height = size.height;
  out.camera.camera_matrix = cv::Matx33d(k);
  out.camera.distortion = dist.reshape(1, 1).clone();
  out.camera.avg_reprojection_error_px = std::sqrt(total / count);
  return out;
}

HomographyFit fit_homography(const CameraModel& camera, const std::vector<cv::Point2d>& raw,
                             const std::vector<cv::Point2d>& world) {
  if (raw.size() != world.size())
    throw InputError("", "points", "pixel and world lists differ in length");
  if (raw.size() < 4) throw InputError("", "points", "a homography needs at least 4 points");
  std::vector<cv::Point2d> und(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) und[i] = undistort_pixel(camera, raw[i]);
  // Collinear pixels (or world points) leave the homography undetermined.
  auto require_spread = [](const std::vector<cv::Point2d>& pts) {
    cv::Mat m(static_cast<int>(pts.size()), 2, CV_64F);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      m.at<double>(static_cast<int>(i), 0) = pts[i].x;
      m.at<double>(static_cast<int>(i), 1) = pts[i].y;
    }
    cv::Mat cov, mean, ev;
    cv::calcCovarMatrix(m, cov, mean, cv::COVAR_NORMAL | cv::COVAR_ROWS);
    cv::eigen(cov, ev);
    if (!(ev.at<double>(1) > kCollinearRatio * ev.at<double>(0))) {
      throw InputError("", "points", "the points are collinear: a homography needs a 2-D layout");
    }
  };
  require_spread(und);
  require_spread(world);
  cv::Mat h = cv::findHomography(und, world, 0);
  if (h.empty()) throw InputError("", "points", "degenerate point layout (collinear points?)");
  HomographyFit fit;
  fit.homography = cv::Matx33d(h);
  fit.homography *= 1.0 / fit.homography(2, 2);
  cv::Vec3d sv;
  cv::SVD::compute(fit.homography, sv, cv::SVD::NO_UV);
  if (!(sv[2] > 1e-12 * sv[0])) throw InputError("", "points", "the fitted homography is singular");
  double ss = 0;
  for (std::size_t i = 0; i < und.size(); ++i) {
    const double r = cv::norm(apply_homography(fit.homography, und[i]) - world[i]);
    fit.residual_m.push_back(r);
    ss += r * r;
    fit.max_m = std::max(fit.max_m, r);
  }
  fit.rms_m = std::sqrt(ss / und.size());
  return fit;
}

std::vector<cv::Point2d> board_points(cv::Size inner, double square_m, cv::Point2d origin) {
  std::vector<cv::Point2d> p;
  for (int r = 0; r < inner.height; ++r) {
    for (int c = 0; c < inner.width; ++c)
      p.emplace_back(origin.x + c * square_m, origin.y - r * square_m);
  }
  return p;
}

}  // namespace wavetank::video
