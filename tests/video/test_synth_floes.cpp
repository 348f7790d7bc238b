// The floe renderer of `wavetank synth run` (src/video/synth_floes.hpp) on hand-built floe
// states: a floe at a known place appears at the right pixels, a tilted floe's section has the
// analytic extent, and only floes crossing the window plane of the periodic strip are drawn.

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "video/synth_floes.hpp"

namespace wavetank::video {
namespace {

constexpr double kSize = 0.05, kThick = 0.006;
// Pixel scale of the spec below: 640 px across 1 m of window.
constexpr double kPxPerM = 640.0;

FloeVideoSpec clean_spec() {
  FloeVideoSpec s;
  s.width_px = 640;
  s.height_px = 280;
  s.view_width_m = 1.0;
  s.view_centre_x_m = 14.6;
  s.view_centre_z_m = -0.06;
  s.noise_sd = 0;
  s.blur_px = 0;
  s.bubbles_per_frame = 0;
  s.lighting_gradient = 0;
  s.meniscus = false;
  s.floe_size_m = kSize;
  s.floe_thickness_m = kThick;
  s.strip_width_m = 0.2;
  s.glass_y_m = 0.025;
  s.wave_amplitude_m = 0.0;  // calm water: the waterline is z = 0
  s.omega_rad_per_s = 2 * 3.14159265358979 * 0.86;
  s.wave_number_rad_per_m = 3.2;
  return s;
}

// Image position of a window point for clean_spec (level camera, no lens distortion).
double u_of(double x) { return 0.5 * (640 - 1) + (x - 14.6) * kPxPerM; }
double v_of(double z) { return 0.5 * (280 - 1) - (z + 0.06) * kPxPerM; }

double difference(const cv::Mat& img, const cv::Mat& empty, int v, int u) {
  const cv::Vec3b a = img.at<cv::Vec3b>(v, u), b = empty.at<cv::Vec3b>(v, u);
  return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

// First and last rows of column u that differ from the empty frame by more than `threshold`
// (summed over channels); -1 when none.
std::pair<int, int> ice_rows(const cv::Mat& img, const cv::Mat& empty, int u,
                             double threshold = 60.0) {
  int first = -1, last = -1;
  for (int v = 0; v < img.rows; ++v) {
    if (difference(img, empty, v, u) > threshold) {
      if (first < 0) first = v;
      last = v;
    }
  }
  return {first, last};
}

TEST(SynthFloes, FlatFloeAppearsAtItsPixels) {
  const FloeVideoSpec s = clean_spec();
  FloeFrame empty_frame, frame;
  // Centre on calm water: top 3 mm (in air), bottom -3 mm (under water).
  frame.floes.push_back({{14.55, 0.03, 0.0}, cv::Matx33d::eye()});
  const cv::Mat empty = render_floe_frame(s, empty_frame);
  const cv::Mat img = render_floe_frame(s, frame);
  // Columns over the flat core (|x - 14.55| < L/2 - d/2): a pixel more than half covered
  // differs from the empty frame by more than half the full contrast (in air for the top,
  // through water for the bottom); the first and last such rows are the pixels whose centres
  // lie inside [bottom, top], within one pixel (8-bit rounding at a half-covered pixel).
  for (double x : {14.535, 14.55, 14.565}) {
    const int u = static_cast<int>(std::lround(u_of(x)));
    const double air = difference(img, empty, static_cast<int>(std::lround(v_of(0.0015))), u);
    const double water = difference(img, empty, static_cast<int>(std::lround(v_of(-0.0015))), u);
    ASSERT_GT(water, 60.0);  // the floe stays visible through the tinted water
    const int top = ice_rows(img, empty, u, 0.5 * air).first;
    const int bottom = ice_rows(img, empty, u, 0.5 * water).second;
    EXPECT_NEAR(top, std::ceil(v_of(0.003)), 1.0) << "x " << x;
    EXPECT_NEAR(bottom, std::floor(v_of(-0.003)), 1.0) << "x " << x;
  }
  // The floe's ends along x: the first and last ice columns within a pixel of x = 14.55 -+ L/2
  // (the rounded rim is thinner than a pixel only in its last 0.1 mm).
  int first = -1, last = -1;
  for (int u = 0; u < img.cols; ++u) {
    if (ice_rows(img, empty, u).first >= 0) {
      if (first < 0) first = u;
      last = u;
    }
  }
  EXPECT_NEAR(first, u_of(14.55 - 0.5 * kSize), 1.0);
  EXPECT_NEAR(last, u_of(14.55 + 0.5 * kSize), 1.0);
  // In air the floe shows its colour (245 per channel, +-5 % per-floe shade).
  const cv::Vec3b c = img.at<cv::Vec3b>(static_cast<int>(std::lround(v_of(0.0015))),
                                        static_cast<int>(std::lround(u_of(14.55))));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], 245.0, 0.05 * 245 + 1);
  // Below the waterline the same floe is seen through the tinted water: darker in red
  // (transmission 0.45 + haze), not the floe colour.
  const cv::Vec3b under = img.at<cv::Vec3b>(static_cast<int>(std::lround(v_of(-0.002))),
                                            static_cast<int>(std::lround(u_of(14.55))));
  EXPECT_LT(under[2], 0.8 * c[2]);
}

TEST(SynthFloes, TiltedFloeSectionIsTheRotatedRectangle) {
  const FloeVideoSpec s = clean_spec();
  const double th = 20.0 * 3.14159265358979 / 180.0;
  // Rotation about the world y axis: body z (the normal) = (sin th, 0, cos th).
  const cv::Matx33d r(std::cos(th), 0, std::sin(th), 0, 1, 0, -std::sin(th), 0, std::cos(th));
  const FloeBody f{{14.6, 0.025, 0.05}, r};
  // Analytic: at dx from the centre (inside the core) the plate's mid-plane is at
  // z = -tan(th) dx and it spans d / cos(th).
  for (double dx : {-0.015, 0.0, 0.01}) {
    double b = 0, t = 0;
    ASSERT_TRUE(floe_vertical_extent(s, f, 14.6 + dx, s.glass_y_m, b, t));
    EXPECT_NEAR(0.5 * (b + t), 0.05 - std::tan(th) * dx, 1e-12);
    EXPECT_NEAR(t - b, kThick / std::cos(th), 1e-12);
  }
  // In the image, the top edge moves by tan(th) x 20 mm = 7.3 mm = 4.7 px between two columns.
  FloeFrame empty_frame, frame;
  frame.floes.push_back(f);
  const cv::Mat empty = render_floe_frame(s, empty_frame);
  const cv::Mat img = render_floe_frame(s, frame);
  const int u0 = static_cast<int>(std::lround(u_of(14.59))),
            u1 = static_cast<int>(std::lround(u_of(14.61)));
  const auto [t0, b0] = ice_rows(img, empty, u0);
  const auto [t1, b1] = ice_rows(img, empty, u1);
  const double x0 = 14.6 + (u0 - u_of(14.6)) / kPxPerM, x1 = 14.6 + (u1 - u_of(14.6)) / kPxPerM;
  const double half = 0.5 * kThick / std::cos(th);
  EXPECT_NEAR(t0, v_of(0.05 - std::tan(th) * (x0 - 14.6) + half), 1.0);
  EXPECT_NEAR(t1, v_of(0.05 - std::tan(th) * (x1 - 14.6) + half), 1.0);
  EXPECT_NEAR(b1, v_of(0.05 - std::tan(th) * (x1 - 14.6) - half), 1.0);
  EXPECT_GT(t1 - t0, 3);  // the section slopes down to the right (rows grow downwards)
}

TEST(SynthFloes, OnlyFloesCrossingTheWindowPlaneAreDrawnAcrossThePeriodicWidth) {
  FloeVideoSpec s = clean_spec();
  s.glass_y_m = 0.005;
  FloeFrame frame, empty_frame;
  // Centre at y = 0.19: its periodic image at -0.01 is 15 mm from the plane, inside the half
  // side 25 mm: drawn. The second floe's centre is 95 mm away (bounding radius 36 mm): not.
  frame.floes.push_back({{14.5, 0.19, 0.002}, cv::Matx33d::eye()});
  frame.floes.push_back({{14.7, 0.10, 0.002}, cv::Matx33d::eye()});
  const cv::Mat empty = render_floe_frame(s, empty_frame);
  const cv::Mat img = render_floe_frame(s, frame);
  EXPECT_GE(ice_rows(img, empty, static_cast<int>(std::lround(u_of(14.5)))).first, 0);
  EXPECT_LT(ice_rows(img, empty, static_cast<int>(std::lround(u_of(14.7)))).first, 0);
  // glass_thickness_m agrees: one floe thickness at 14.5, nothing at 14.7.
  EXPECT_NEAR(glass_thickness_m(s, frame.floes, 14.5), kThick, 1e-12);
  EXPECT_EQ(glass_thickness_m(s, frame.floes, 14.7), 0.0);
}

TEST(SynthFloes, BadSpecIsInputError) {
  FloeVideoSpec s = clean_spec();
  s.floe_thickness_m = 0.06;  // thicker than its size
  EXPECT_THROW(validate(s), InputError);
}

}  // namespace
}  // namespace wavetank::video
