#pragma once
// The world sampling grid: columns at positions x along the tank, rows at heights z (row 0
// highest), on the window plane. A rectified frame is stored transposed, one image row per
// grid column (x) running down in z, so the per-column interface search reads contiguous
// memory. Each grid node's raw-image position is computed once (window
// homography inverse, then the lens model only when the camera has distortion), so a frame is
// rectified by one cv::remap onto the grid: no full-frame undistortion, and image tilt and
// perspective are taken care of by the map.

#include <opencv2/core.hpp>

#include <optional>

#include "video/camera.hpp"

namespace wavetank::video {

struct GridOptions {
  std::optional<double> x_min_m, x_max_m;  // default: the largest x range inside the image
  std::optional<double> z_min_m, z_max_m;  // default: the largest z range inside the image
  double dz_m = 0.0;          // 0: one row per image pixel (the pixel height at the centre)
  double column_step_px = 2;  // column spacing in image pixels (used when dx_m == 0)
  double dx_m = 0.0;          // explicit column spacing, overrides column_step_px
};

struct WorldGrid {
  double x0_m = 0.0, dx_m = 0.0;     // column j at x0_m + j dx_m
  double z_top_m = 0.0, dz_m = 0.0;  // row i at z_top_m - i dz_m
  int columns = 0, rows = 0;
  cv::Mat map1, map2;              // window map for cv::remap (fixed point, fast)
  cv::Mat water_map1, water_map2;  // below-water map; empty without water_homography
  cv::Mat pixel_x, pixel_y;        // CV_32F raw-image position of node (column, row) at (j, i)

  double x_m(double column) const { return x0_m + column * dx_m; }
  double z_m(double row) const { return z_top_m - row * dz_m; }
  bool has_water_map() const { return !water_map1.empty(); }
};

/// Builds the grid for `camera`. Throws InputError when the requested range is empty or lies
/// outside the image.
WorldGrid make_grid(const CameraModel& camera, const GridOptions& options);

/// Samples `frame` onto the grid (bilinear): out is columns x rows (transposed, see above);
/// `below_water` uses the water map.
/// `scratch` is a caller-kept buffer, so no frame allocates (allocation costs page faults).
void rectify(const cv::Mat& frame, const WorldGrid& grid, cv::Mat& out, cv::Mat& scratch,
             bool below_water = false);

/// Raw-image pixel of the grid point (column, row), with bilinear interpolation of the map.
cv::Point2f grid_to_pixel(const WorldGrid& grid, double column, double row);

}  // namespace wavetank::video
