// Calibration round trips on synthetic views with known truth: checkerboards rendered through a
// known pinhole camera (warpPerspective of a board texture) are detected and calibrated, and a
// window target rendered through a known homography is mapped back to metres.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "video/calibration.hpp"

using namespace wavetank::video;

namespace {

constexpr double kSquareM = 0.025;
const cv::Size kInner(9, 6);
constexpr int kTexPerSquare = 40;  // texture pixels per square
constexpr int kTexMargin = 40;     // white border around the board (one square)

cv::Mat board_texture() {
  const int w = (kInner.width + 1) * kTexPerSquare + 2 * kTexMargin;
  const int h = (kInner.height + 1) * kTexPerSquare + 2 * kTexMargin;
  cv::Mat t(h, w, CV_8UC1, cv::Scalar(255));
  for (int r = 0; r <= kInner.height; ++r) {
    for (int c = 0; c <= kInner.width; ++c) {
      if ((r + c) % 2 == 0) {
        cv::rectangle(t,
                      cv::Rect(kTexMargin + c * kTexPerSquare, kTexMargin + r * kTexPerSquare,
                               kTexPerSquare, kTexPerSquare),
                      cv::Scalar(0), cv::FILLED);
      }
    }
  }
  return t;
}

// Texture pixel -> board metres, origin at the first inner corner.
cv::Matx33d texture_to_board() {
  const double s = kSquareM / kTexPerSquare;
  const double off = kTexMargin + kTexPerSquare;
  return {s, 0, -off * s, 0, s, -off * s, 0, 0, 1};
}

cv::Mat render_view(const cv::Mat& tex, const cv::Matx33d& k, const cv::Vec3d& rvec,
                    const cv::Vec3d& tvec, cv::Size size) {
  cv::Matx33d r;
  cv::Rodrigues(rvec, r);
  const cv::Matx33d plane(r(0, 0), r(0, 1), tvec[0], r(1, 0), r(1, 1), tvec[1], r(2, 0), r(2, 1),
                          tvec[2]);
  const cv::Matx33d m = k * plane * texture_to_board();
  cv::Mat out;
  cv::warpPerspective(tex, out, cv::Mat(m), size, cv::INTER_AREA, cv::BORDER_CONSTANT,
                      cv::Scalar(200));
  cv::GaussianBlur(out, out, {0, 0}, 0.6);
  return out;
}

}  // namespace

TEST(Calibration, CheckerboardViewsRecoverKnownIntrinsics) {
  const cv::Size size(640, 480);
  const cv::Matx33d k(800, 0, 320, 0, 800, 240, 0, 0, 1);
  const cv::Mat tex = board_texture();
  const cv::Vec3d centre(4 * kSquareM, 2.5 * kSquareM, 0);
  std::vector<cv::Mat> views;
  const double tilts[][2] = {{0.0, 0.0},   {0.35, 0.0},  {-0.35, 0.0}, {0.0, 0.35},
                             {0.0, -0.35}, {0.25, 0.25}, {-0.25, 0.3}};
  for (const auto& t : tilts) {
    const cv::Vec3d rvec(t[0], t[1], 0.05);
    cv::Matx33d r;
    cv::Rodrigues(rvec, r);
    const cv::Vec3d tvec = -(r * centre) + cv::Vec3d(0, 0, 0.55);
    views.push_back(render_view(tex, k, rvec, tvec, size));
  }
  const auto cal = calibrate_camera(views, kInner, kSquareM);
  ASSERT_EQ(cal.used_views.size(), views.size());
  // Issue 4: focal length within 1 %.
  EXPECT_NEAR(cal.camera.camera_matrix(0, 0), 800.0, 8.0);
  EXPECT_NEAR(cal.camera.camera_matrix(1, 1), 800.0, 8.0);
  // Principal point: 1 % of the image size.
  EXPECT_NEAR(cal.camera.camera_matrix(0, 2), 320.0, 6.4);
  EXPECT_NEAR(cal.camera.camera_matrix(1, 2), 240.0, 4.8);
  // Rendered corners are exact up to resampling: sub-pixel detection gives < 0.2 px.
  EXPECT_LT(cal.rms_px, 0.2);
  ASSERT_EQ(cal.view_rms_px.size(), views.size());
  for (double v : cal.view_rms_px) EXPECT_LT(v, 0.3);
}

TEST(Calibration, TooFewViewsIsInputError) {
  cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(128));
  EXPECT_THROW(calibrate_camera({blank, blank, blank}, kInner, kSquareM), wavetank::InputError);
}

TEST(Calibration, WindowTargetMapsKnownPointsWithinHalfAMillimetre) {
  // A window target seen through a known homography (tilted, with perspective): world (x, z)
  // on the window -> image pixel.
  const cv::Size size(960, 420);
  const double scale = 1200.0;  // px per m
  const cv::Matx33d world_to_px =
      cv::Matx33d(1, 0, 480, 0, 1, 210, 2e-5, 0, 1) *
      cv::Matx33d(std::cos(0.05), -std::sin(0.05), 0, std::sin(0.05), std::cos(0.05), 0, 0, 0, 1) *
      cv::Matx33d(scale, 0, -scale * 14.6, 0, -scale, scale * -0.02, 0, 0, 1);
  // Board texture in world metres: top-left inner corner at (14.5, 0.04), rows go down in z.
  const cv::Point2d origin(14.5, 0.04);
  const cv::Mat tex = board_texture();
  const double s = kSquareM / kTexPerSquare, off = kTexMargin + kTexPerSquare;
  const cv::Matx33d tex_to_world(s, 0, origin.x - off * s, 0, -s, origin.y + off * s, 0, 0, 1);
  cv::Mat image;
  cv::warpPerspective(tex, image, cv::Mat(world_to_px * tex_to_world), size, cv::INTER_AREA,
                      cv::BORDER_CONSTANT, cv::Scalar(180));
  auto corners = find_board(image, kInner);
  ASSERT_TRUE(corners.has_value());
  CameraModel ideal;
  ideal.image_width = size.width;
  ideal.image_height = size.height;
  ideal.distortion = cv::Mat::zeros(1, 5, CV_64F);
  std::vector<cv::Point2d> px(corners->begin(), corners->end());
  const auto fit = fit_homography(ideal, px, board_points(kInner, kSquareM, origin));
  // Issue 4: known points within 0.5 mm.
  EXPECT_LT(fit.max_m, 5e-4);
  // Independent check points (not on the board's corners) through the true homography.
  const cv::Matx33d truth = world_to_px.inv();
  for (cv::Point2d p : {cv::Point2d(300, 150), cv::Point2d(500, 250), cv::Point2d(650, 200)}) {
    const auto a = apply_homography(fit.homography, p), b = apply_homography(truth, p);
    EXPECT_LT(cv::norm(a - b), 5e-4) << p;
  }
}

TEST(Calibration, CollinearPointsAreRejected) {
  CameraModel ideal;
  ideal.distortion = cv::Mat::zeros(1, 5, CV_64F);
  std::vector<cv::Point2d> px{{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}};
  std::vector<cv::Point2d> w{{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}};
  EXPECT_THROW(fit_homography(ideal, px, w), wavetank::InputError);
}
