#pragma once
// Side-window camera model: OpenCV FileStorage YAML with the keys OpenCV's calibration sample
// writes (image_width, image_height, camera_matrix, distortion_coefficients,
// avg_reprojection_error; the older capitalised spellings Camera_Matrix,
// Distortion_Coefficients, Avg_Reprojection_Error are read too) plus
//   window_homography: 3x3, undistorted pixel (u, v, 1) -> (x_m, z_m, 1) on the window plane,
//                      x along the tank, z up from calm water;
//   water_homography:  optional 3x3, the same for points seen below the waterline (an in-water
//                      target, so refraction through glass and water is folded in).

#include <opencv2/core.hpp>

#include <optional>
#include <string>

namespace wavetank::video {

struct CameraModel {
  int image_width = 0;
  int image_height = 0;
  cv::Matx33d camera_matrix = cv::Matx33d::eye();
  cv::Mat distortion;  // 1xN CV_64F (N = 4, 5, 8, 12 or 14), all zero when the lens is ideal
  double avg_reprojection_error_px = 0.0;
  cv::Matx33d window_homography = cv::Matx33d::eye();
  std::optional<cv::Matx33d> water_homography;

  /// True when any distortion coefficient is non-zero (then pixels need undistorting).
  bool has_distortion() const;
};

/// Reads and validates a camera file. Throws InputError naming the file and the key when a
/// required key is missing or malformed, or a homography is singular or non-finite.
CameraModel read_camera(const std::string& path);

/// The camera file as FileStorage YAML text (OpenCV sample keys + homographies).
std::string camera_yaml(const CameraModel& camera);

/// Writes the camera file atomically.
void write_camera(const std::string& path, const CameraModel& camera);

/// Applies a homography to a point: (u, v) -> (x, y) with the projective division.
cv::Point2d apply_homography(const cv::Matx33d& h, cv::Point2d p);

/// Distorted (raw image) pixel of an undistorted pixel, using the camera's lens model.
cv::Point2d distort_pixel(const CameraModel& camera, cv::Point2d undistorted);

/// Undistorted pixel of a raw image pixel (identity when there is no distortion).
cv::Point2d undistort_pixel(const CameraModel& camera, cv::Point2d raw);

/// Raw image pixel of a world point (x_m, z_m) on the window plane (via the inverse of the
/// window homography, or of the water homography when `below_water` and it exists).
cv::Point2d world_to_pixel(const CameraModel& camera, cv::Point2d world_m,
                           bool below_water = false);

}  // namespace wavetank::video
