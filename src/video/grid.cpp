#include "video/grid.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"

namespace wavetank::video {
namespace {

// Grid nodes stay this many pixels inside the image so bilinear sampling never reads outside.
constexpr double kBorderPx = 2.0;
// Points sampled along each image edge to find the world rectangle inside the image.
constexpr int kEdgeSamples = 64;

std::vector<cv::Point2d> to_world(const CameraModel& camera, const std::vector<cv::Point2d>& raw) {
  std::vector<cv::Point2d> und = raw;
  if (camera.has_distortion()) {
    cv::undistortPoints(raw, und, cv::Mat(camera.camera_matrix), camera.distortion, cv::noArray(),
                        cv::Mat(camera.camera_matrix));
  }
  std::vector<cv::Point2d> world;
  world.reserve(und.size());
  for (const auto& p : und) world.push_back(apply_homography(camera.window_homography, p));
  return world;
}

// Raw pixel positions of world points through homography `h` (inverse) and the lens.
void world_to_raw(const CameraModel& camera, const cv::Matx33d& h,
                  const std::vector<cv::Point2d>& world, std::vector<cv::Point2d>& raw) {
  const cv::Matx33d inv = h.inv();
  raw.resize(world.size());
  for (std::size_t i = 0; i < world.size(); ++i) raw[i] = apply_homography(inv, world[i]);
  if (!camera.has_distortion()) return;
  const cv::Matx33d& k = camera.camera_matrix;
  std::vector<cv::Point3d> rays(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const double yn = (raw[i].y - k(1, 2)) / k(1, 1);
    const double xn = (raw[i].x - k(0, 2) - k(0, 1) * yn) / k(0, 0);
    rays[i] = {xn, yn, 1.0};
  }
  cv::projectPoints(rays, cv::Vec3d::all(0), cv::Vec3d::all(0), cv::Mat(k), camera.distortion, raw);
}

void build_maps(const CameraModel& camera, const cv::Matx33d& h, const WorldGrid& g, cv::Mat& map1,
                cv::Mat& map2, cv::Mat* fx, cv::Mat* fy) {
  std::vector<cv::Point2d> world;
  world.reserve(static_cast<std::size_t>(g.rows) * g.columns);
  for (int j = 0; j < g.columns; ++j) {
    for (int i = 0; i < g.rows; ++i) world.emplace_back(g.x_m(j), g.z_m(i));
  }
  std::vector<cv::Point2d> raw;
  world_to_raw(camera, h, world, raw);
  cv::Mat mx(g.columns, g.rows, CV_32F), my(g.columns, g.rows, CV_32F);
  for (int j = 0; j < g.columns; ++j) {
    for (int i = 0; i < g.rows; ++i) {
      const auto& p = raw[static_cast<std::size_t>(j) * g.rows + i];
      mx.at<float>(j, i) = static_cast<float>(p.x);
      my.at<float>(j, i) = static_cast<float>(p.y);
    }
  }
  // remap reads the source along each output row: a row per z keeps those reads on one image
  // line (cache friendly), and rectify() transposes the small result afterwards.
  cv::Mat mxt = mx.t(), myt = my.t();
  cv::convertMaps(mxt, myt, map1, map2, CV_16SC2);
  if (fx) *fx = mx;
  if (fy) *fy = my;
}

}  // namespace

WorldGrid make_grid(const CameraModel& camera, const GridOptions& o) {
  const double w = camera.image_width, hgt = camera.image_height;
  std::vector<cv::Point2d> left, right, top, bottom;
  for (int s = 0; s <= kEdgeSamples; ++s) {
    const double f = static_cast<double>(s) / kEdgeSamples;
    left.emplace_back(kBorderPx, kBorderPx + f * (hgt - 1 - 2 * kBorderPx));
    right.emplace_back(w - 1 - kBorderPx, kBorderPx + f * (hgt - 1 - 2 * kBorderPx));
    top.emplace_back(kBorderPx + f * (w - 1 - 2 * kBorderPx), kBorderPx);
    bottom.emplace_back(kBorderPx + f * (w - 1 - 2 * kBorderPx), hgt - 1 - kBorderPx);
  }
  auto wl = to_world(camera, left), wr = to_world(camera, right);
  auto wt = to_world(camera, top), wb = to_world(camera, bottom);
  double x_lo = -1e300, x_hi = 1e300, z_lo = -1e300, z_hi = 1e300;
  for (const auto& p : wl) x_lo = std::max(x_lo, p.x);
  for (const auto& p : wr) x_hi = std::min(x_hi, p.x);
  for (const auto& p : wt) z_hi = std::min(z_hi, p.y);
  for (const auto& p : wb) z_lo = std::max(z_lo, p.y);
  if (!(x_hi > x_lo && z_hi > z_lo)) {
    throw InputError("", "window_homography",
                     "maps the image to an empty or mirrored window rectangle (expected x to grow "
                     "to the right and z upwards)");
  }
  // Pixel size at the image centre gives the default spacings.
  auto centre = to_world(camera, {{w / 2, hgt / 2}, {w / 2 + 1, hgt / 2}, {w / 2, hgt / 2 + 1}});
  const double px_x = cv::norm(centre[1] - centre[0]);
  const double px_z = cv::norm(centre[2] - centre[0]);
  WorldGrid g;
  const double x_min = std::max(x_lo, o.x_min_m.value_or(x_lo));
  const double x_max = std::min(x_hi, o.x_max_m.value_or(x_hi));
  const double z_min = std::max(z_lo, o.z_min_m.value_or(z_lo));
  const double z_max = std::min(z_hi, o.z_max_m.value_or(z_hi));
  if (!(x_max > x_min)) {
    throw InputError("", "x range",
                     "no part of the window between x = " + std::to_string(x_min) + " and " +
                         std::to_string(x_max) + " m is in the image");
  }
  if (!(z_max > z_min))
    throw InputError("", "z range", "no part of the requested z range is in the image");
  g.dx_m = o.dx_m > 0 ? o.dx_m : std::max(o.column_step_px, 0.25) * px_x;
  g.dz_m = o.dz_m > 0 ? o.dz_m : px_z;
  g.x0_m = x_min;
  g.z_top_m = z_max;
  g.columns = static_cast<int>(std::floor((x_max - x_min) / g.dx_m)) + 1;
  g.rows = static_cast<int>(std::floor((z_max - z_min) / g.dz_m)) + 1;
  if (g.columns < 2 || g.rows < 8) {
    throw InputError("", "grid", "the window region in the image is too small to measure");
  }
  build_maps(camera, camera.window_homography, g, g.map1, g.map2, &g.pixel_x, &g.pixel_y);
  if (camera.water_homography) {
    build_maps(camera, *camera.water_homography, g, g.water_map1, g.water_map2, nullptr, nullptr);
  }
  return g;
}

void rectify(const cv::Mat& frame, const WorldGrid& grid, cv::Mat& out, cv::Mat& scratch,
             bool below_water) {
  const cv::Mat& m1 = below_water && grid.has_water_map() ? grid.water_map1 : grid.map1;
  const cv::Mat& m2 = below_water && grid.has_water_map() ? grid.water_map2 : grid.map2;
  cv::remap(frame, scratch, m1, m2, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::transpose(scratch, out);
}

cv::Point2f grid_to_pixel(const WorldGrid& g, double column, double row) {
  const double c = std::clamp(column, 0.0, g.columns - 1.0);
  const double r = std::clamp(row, 0.0, g.rows - 1.0);
  const int j = std::min(static_cast<int>(c), g.columns - 2);
  const int i = std::min(static_cast<int>(r), g.rows - 2);
  const float fc = static_cast<float>(c - j), fr = static_cast<float>(r - i);
  auto lerp = [&](const cv::Mat& m) {
    const float a = m.at<float>(j, i) * (1 - fr) + m.at<float>(j, i + 1) * fr;
    const float b = m.at<float>(j + 1, i) * (1 - fr) + m.at<float>(j + 1, i + 1) * fr;
    return a * (1 - fc) + b * fc;
  };
  return {lerp(g.pixel_x), lerp(g.pixel_y)};
}

}  // namespace wavetank::video
