#pragma once
// Camera and window calibration (`wavetank calibrate camera|window`).
// Camera: checkerboard views -> intrinsics and lens distortion (findChessboardCorners,
// cornerSubPix, calibrateCamera), with the RMS reprojection error of every view.
// Window: points of known (x_m, z_m) on the window plane seen in an image -> the window
// homography (and, from points below the waterline, the water homography: an in-water target
// folds the refraction through glass and water into that second homography).

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

#include "video/camera.hpp"

namespace wavetank::video {

/// Sub-pixel inner corners of a checkerboard with `inner_corners` (columns x rows) in a
/// BGR or grey image; nullopt when the board is not found.
std::optional<std::vector<cv::Point2f>> find_board(const cv::Mat& image, cv::Size inner_corners);

struct CameraCalibration {
  CameraModel camera;               // intrinsics, distortion, avg error; homography = identity
  std::vector<double> view_rms_px;  // per used view
  std::vector<int> used_views;      // indices into the input images where the board was found
  double rms_px = 0.0;              // overall RMS reprojection error (calibrateCamera)
};

/// Calibrates from checkerboard images. Throws InputError when fewer than `kMinViews` views
/// show the board, or the images differ in size. `k3` also fits the sixth-order radial term.
CameraCalibration calibrate_camera(const std::vector<cv::Mat>& images, cv::Size inner_corners,
                                   double square_m, bool k3 = false);

inline constexpr int kMinCalibrationViews = 3;  // calibrateCamera needs >= 3 views for K + k1,k2

struct HomographyFit {
  cv::Matx33d homography;          // undistorted pixel -> (x_m, z_m)
  std::vector<double> residual_m;  // per point, distance between mapped and known position
  double rms_m = 0.0, max_m = 0.0;
};

/// Least-squares homography from raw pixels (undistorted with `camera`) to known window points.
/// Throws InputError with fewer than 4 points or a degenerate (collinear) layout.
HomographyFit fit_homography(const CameraModel& camera, const std::vector<cv::Point2d>& raw_px,
                             const std::vector<cv::Point2d>& world_m);

/// World positions (x, z) of a board's inner corners: corner (c, r) at origin + (c s, -r s),
/// i.e. row 0 on top, columns growing along x; `origin` is the top-left inner corner.
std::vector<cv::Point2d> board_points(cv::Size inner_corners, double square_m,
                                      cv::Point2d origin_m);

}  // namespace wavetank::video
