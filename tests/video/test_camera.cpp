#include <gtest/gtest.h>

#include "core/error.hpp"
#include "support/cli.hpp"
#include "video/camera.hpp"
#include "video/grid.hpp"

using wavetank::InputError;
using wavetank::testing::ScratchDir;
using wavetank::testing::write_text;
using namespace wavetank::video;

namespace {

CameraModel example_camera() {
  CameraModel c;
  c.image_width = 640;
  c.image_height = 280;
  c.camera_matrix = cv::Matx33d(600, 0, 319.5, 0, 600, 139.5, 0, 0, 1);
  c.distortion = (cv::Mat_<double>(1, 5) << -0.05, 0.01, 0, 0, 0);
  c.avg_reprojection_error_px = 0.21;
  c.window_homography = cv::Matx33d(0.0016, 0, 14.0, 0, -0.0016, 0.15, 0, 0, 1);
  return c;
}

std::string expect_input_error(const std::string& path) {
  try {
    read_camera(path);
  } catch (const InputError& e) {
    return e.field() + ": " + e.problem();
  }
  ADD_FAILURE() << "no InputError for " << path;
  return "";
}

}  // namespace

TEST(Camera, RoundTripKeepsEveryValue) {
  ScratchDir dir;
  const auto c = example_camera();
  write_camera(dir.file("cam.yaml"), c);
  const auto r = read_camera(dir.file("cam.yaml"));
  EXPECT_EQ(r.image_width, 640);
  EXPECT_EQ(r.image_height, 280);
  // FileStorage writes doubles with 16 significant digits: round trip is exact to 1e-15.
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(r.camera_matrix.val[i], c.camera_matrix.val[i], 1e-12);
    EXPECT_NEAR(r.window_homography.val[i], c.window_homography.val[i], 1e-15);
  }
  EXPECT_NEAR(r.distortion.at<double>(0), -0.05, 1e-15);
  EXPECT_TRUE(r.has_distortion());
  EXPECT_FALSE(r.water_homography.has_value());
  EXPECT_NEAR(r.avg_reprojection_error_px, 0.21, 1e-15);
}

TEST(Camera, ReadsOldCapitalisedSpellings) {
  ScratchDir dir;
  write_text(dir.file("old.yaml"),
             "%YAML:1.0\n---\nImage_Width: 320\nImage_Height: 240\n"
             "Camera_Matrix: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
             "  data: [ 300., 0., 160., 0., 300., 120., 0., 0., 1. ]\n"
             "Distortion_Coefficients: !!opencv-matrix\n  rows: 5\n  cols: 1\n  dt: d\n"
             "  data: [ 0., 0., 0., 0., 0. ]\n"
             "Avg_Reprojection_Error: 0.3\n"
             "window_homography: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: d\n"
             "  data: [ 0.001, 0., 1., 0., -0.001, 0.1, 0., 0., 1. ]\n");
  const auto c = read_camera(dir.file("old.yaml"));
  EXPECT_EQ(c.image_width, 320);
  EXPECT_DOUBLE_EQ(c.camera_matrix(0, 0), 300.0);
  EXPECT_FALSE(c.has_distortion());
  EXPECT_DOUBLE_EQ(c.avg_reprojection_error_px, 0.3);
}

TEST(Camera, BadFilesNameTheKey) {
  ScratchDir dir;
  const std::string good = camera_yaml(example_camera());
  auto without = [&](const std::string& key) {
    // Drop the key's block: from its line to the next top-level key.
    const auto a = good.find(key + ":");
    auto b = good.find('\n', a);
    while (b != std::string::npos && b + 1 < good.size() && good[b + 1] == ' ') {
      b = good.find('\n', b + 1);
    }
    return good.substr(0, a) + good.substr(b + 1);
  };
  write_text(dir.file("no_h.yaml"), without("window_homography"));
  EXPECT_NE(expect_input_error(dir.file("no_h.yaml")).find("window_homography"), std::string::npos);
  write_text(dir.file("no_k.yaml"), without("camera_matrix"));
  EXPECT_NE(expect_input_error(dir.file("no_k.yaml")).find("camera_matrix"), std::string::npos);
  write_text(dir.file("no_w.yaml"), without("image_width"));
  EXPECT_NE(expect_input_error(dir.file("no_w.yaml")).find("image_width"), std::string::npos);
  auto singular = example_camera();
  singular.window_homography = cv::Matx33d(1, 2, 3, 2, 4, 6, 0, 0, 1);  // rank 2: a line
  write_text(dir.file("singular.yaml"), camera_yaml(singular));
  EXPECT_NE(expect_input_error(dir.file("singular.yaml")).find("singular"), std::string::npos);
  write_text(dir.file("garbage.yaml"), "this: [is, not\n");
  EXPECT_FALSE(expect_input_error(dir.file("garbage.yaml")).empty());
  EXPECT_FALSE(expect_input_error(dir.file("missing.yaml")).empty());
}

TEST(Camera, DistortRoundTripsThroughUndistort) {
  const auto c = example_camera();
  for (cv::Point2d p : {cv::Point2d(10, 12), cv::Point2d(320, 140), cv::Point2d(630, 270)}) {
    const auto back = undistort_pixel(c, distort_pixel(c, p));
    // undistortPoints iterates (5 rounds by default): 1e-3 px is well below what we measure.
    EXPECT_NEAR(back.x, p.x, 1e-3);
    EXPECT_NEAR(back.y, p.y, 1e-3);
  }
}

TEST(Grid, NodesMapBackToTheirWorldPoints) {
  const auto c = example_camera();
  GridOptions o;
  o.column_step_px = 3;
  const auto g = make_grid(c, o);
  ASSERT_GT(g.columns, 10);
  ASSERT_GT(g.rows, 10);
  for (int j : {0, g.columns / 2, g.columns - 1}) {
    for (int i : {0, g.rows / 3, g.rows - 1}) {
      const cv::Point2f px = grid_to_pixel(g, j, i);
      const auto world = apply_homography(c.window_homography, undistort_pixel(c, px));
      // float maps: 1e-4 px of 1.6 mm pixels is < 1 um.
      EXPECT_NEAR(world.x, g.x_m(j), 2e-6);
      EXPECT_NEAR(world.y, g.z_m(i), 2e-6);
    }
  }
}
