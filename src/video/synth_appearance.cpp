#include "video/synth_appearance.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.hpp"

namespace wavetank::video {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
constexpr double kFocalPerWidth = 1.0;  // f = image width: a ~53 degree lens
constexpr double kMeniscusM = 0.002;    // bright meniscus line height on the glass (2 mm)
constexpr double kMeniscusBrightness = 1.25;
constexpr double kBubbleRadiusPx = 1.5;
constexpr double kBarrierToothM = 0.01;  // comb tooth width
constexpr double kBarrierPitchM = 0.03;  // comb tooth spacing
constexpr double kBarrierShade = 0.3;    // teeth are dark steel

void require(bool ok, const std::string& field, const std::string& problem) {
  if (!ok) throw InputError("", field, problem);
}

double fmod_positive(double a, double b) {
  const double r = std::fmod(a, b);
  return r < 0 ? r + b : r;
}

cv::Matx33d world_to_undistorted(const SynthView& s) {
  const double scale = s.width_px / s.view_width_m;
  const double cx = 0.5 * (s.width_px - 1), cy = 0.5 * (s.height_px - 1);
  const double th = s.roll_deg * kPi / 180.0;
  const cv::Matx33d shift(1, 0, -s.view_centre_x_m, 0, 1, -s.view_centre_z_m, 0, 0, 1);
  const cv::Matx33d scale_flip(scale, 0, 0, 0, -scale, 0, 0, 0, 1);
  const cv::Matx33d roll(std::cos(th), -std::sin(th), 0, std::sin(th), std::cos(th), 0, 0, 0, 1);
  const cv::Matx33d keystone(1, 0, 0, 0, 1, 0, s.keystone_per_px, 0, 1);
  const cv::Matx33d centre(1, 0, cx, 0, 1, cy, 0, 0, 1);
  return centre * keystone * roll * scale_flip * shift;
}

cv::Vec3f vec(const cv::Scalar& s) {
  return {static_cast<float>(s[0]), static_cast<float>(s[1]), static_cast<float>(s[2])};
}

}  // namespace

void validate_view(const SynthView& s) {
  require(s.width_px >= 64 && s.width_px <= 4096, "--width-px", "expected 64..4096");
  require(s.height_px >= 48 && s.height_px <= 4096, "--height-px", "expected 48..4096");
  require(s.view_width_m > 0, "--view-width-m", "expected > 0");
  require(std::abs(s.roll_deg) <= 20, "--roll-deg", "expected |roll| <= 20 degrees");
  require(std::abs(s.radial_k1) <= 0.5, "--k1", "expected |k1| <= 0.5");
}

void validate_look(const SynthLook& s) {
  require(s.noise_sd >= 0 && s.blur_px >= 0, "--noise/--blur", "expected >= 0");
  require(s.bubbles_per_frame >= 0, "--bubbles", "expected >= 0");
  require(s.jpeg_quality >= 10 && s.jpeg_quality <= 100, "--quality", "expected 10..100");
}

nlohmann::json view_and_look_truth(const SynthView& view, const SynthLook& look) {
  return {{"image", {{"width_px", view.width_px}, {"height_px", view.height_px}}},
          {"roll_deg", view.roll_deg},
          {"keystone_per_px", view.keystone_per_px},
          {"radial_k1", view.radial_k1},
          {"noise_sd", look.noise_sd},
          {"blur_px", look.blur_px},
          {"floe_bgr", {look.floe_bgr[0], look.floe_bgr[1], look.floe_bgr[2]}}};
}

CameraModel synth_camera(const SynthView& s) {
  CameraModel c;
  c.image_width = s.width_px;
  c.image_height = s.height_px;
  const double f = kFocalPerWidth * s.width_px;
  c.camera_matrix =
      cv::Matx33d(f, 0, 0.5 * (s.width_px - 1), 0, f, 0.5 * (s.height_px - 1), 0, 0, 1);
  c.distortion = cv::Mat::zeros(1, 5, CV_64F);
  c.distortion.at<double>(0) = s.radial_k1;
  cv::Matx33d h = world_to_undistorted(s).inv();
  h *= 1.0 / h(2, 2);
  c.window_homography = h;
  return c;
}

WindowRaster::WindowRaster(const SynthView& s, double lighting_gradient)
    : width_px(s.width_px), height_px(s.height_px) {
  const CameraModel cam = synth_camera(s);
  const int w = s.width_px, hgt = s.height_px, n = w * hgt;
  std::vector<cv::Point2d> raw(n), und;
  for (int v = 0; v < hgt; ++v) {
    for (int u = 0; u < w; ++u) raw[v * w + u] = {static_cast<double>(u), static_cast<double>(v)};
  }
  if (cam.has_distortion()) {
    cv::undistortPoints(raw, und, cv::Mat(cam.camera_matrix), cam.distortion, cv::noArray(),
                        cv::Mat(cam.camera_matrix));
  } else {
    und = raw;
  }
  x_m.resize(n);
  z_m.resize(n);
  pixel_z_m.resize(n);
  light.resize(n);
  for (int i = 0; i < n; ++i) {
    const auto p = apply_homography(cam.window_homography, und[i]);
    const auto q = apply_homography(cam.window_homography, und[i] + cv::Point2d(0, 1));
    x_m[i] = static_cast<float>(p.x);
    z_m[i] = static_cast<float>(p.y);
    pixel_z_m[i] = static_cast<float>(std::max(1e-6, std::abs(p.y - q.y)));
    const double fu = raw[i].x / w - 0.5, fv = raw[i].y / hgt - 0.5;
    light[i] = static_cast<float>(1.0 + lighting_gradient * (fu + 0.6 * fv));
  }
}

void WindowRaster::set_wave_number(double k) {
  const std::size_t n = x_m.size();
  cos_kx.resize(n);
  sin_kx.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    cos_kx[i] = static_cast<float>(std::cos(k * x_m[i]));
    sin_kx[i] = static_cast<float>(std::sin(k * x_m[i]));
  }
}

Backdrop::Backdrop(const SynthLook& look)
    : look_(look),
      wall_(vec(look.wall_bgr)),
      floe_(vec(look.floe_bgr)),
      trans_(vec(look.water_transmission)),
      haze_(vec(look.water_haze_bgr)),
      haze_fraction_(static_cast<float>(look.water_haze_fraction)) {
  water_ = under_water(wall_);
}

cv::Vec3f Backdrop::under_water(const cv::Vec3f& c) const {
  return cv::Vec3f(c[0] * trans_[0], c[1] * trans_[1], c[2] * trans_[2]) * (1 - haze_fraction_) +
         haze_ * haze_fraction_;
}

cv::Vec3f Backdrop::behind(double x, double z, double p, double eta, double barrier_x,
                           double& wet) const {
  wet = std::clamp((eta - z) / p + 0.5, 0.0, 1.0);
  cv::Vec3f bg = wall_ * static_cast<float>(1 - wet) + water_ * static_cast<float>(wet);
  if (look_.meniscus && z > eta && z - eta < kMeniscusM) bg *= kMeniscusBrightness;
  if (barrier_x > 0 && x > barrier_x &&
      fmod_positive(x - barrier_x, kBarrierPitchM) < kBarrierToothM)
    bg *= kBarrierShade;
  return bg;
}

cv::Vec3f Backdrop::ice(float shade, double wet) const {
  const cv::Vec3f ice_air = floe_ * shade;
  return ice_air * static_cast<float>(1 - wet) + under_water(ice_air) * static_cast<float>(wet);
}

void degrade_frame(const SynthLook& s, cv::RNG& rng, cv::Mat& img, cv::Mat& noise, cv::Mat& frame) {
  const int w = img.cols, hgt = img.rows;
  for (int b = 0; b < s.bubbles_per_frame; ++b) {
    const int u = rng.uniform(0, w), v = rng.uniform(hgt / 2, hgt);
    cv::circle(img, {u, v}, static_cast<int>(std::ceil(kBubbleRadiusPx)), cv::Scalar(220, 225, 230),
               cv::FILLED, cv::LINE_AA);
  }
  if (s.blur_px > 0) cv::GaussianBlur(img, img, {0, 0}, s.blur_px);
  if (s.noise_sd > 0) {
    noise.create(hgt, w, CV_32FC3);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, s.noise_sd);
    img += noise;
  }
  img.convertTo(frame, CV_8UC3);
}

MjpgFile::MjpgFile(const std::string& path, double fps, int w, int h, int quality) : path_(path) {
  const fs::path target(path);
  temp_ = (target.parent_path() /
           (target.stem().string() + ".tmp" + std::to_string(::getpid()) + ".avi"))
              .string();
  writer_.open(temp_, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, {w, h}, true);
  if (!writer_.isOpened()) throw InputError(path, "", "cannot write the video (MJPG AVI)");
  writer_.set(cv::VIDEOWRITER_PROP_QUALITY, quality);
}

MjpgFile::~MjpgFile() {
  if (done_) return;
  writer_.release();
  std::error_code ec;
  fs::remove(temp_, ec);  // an unfinished video never reaches its name
}

void MjpgFile::finish() {
  writer_.release();
  done_ = true;
  std::error_code ec;
  fs::rename(temp_, path_, ec);
  if (ec) {
    fs::remove(temp_, ec);
    throw InputError(path_, "", "cannot move the video into place: " + ec.message());
  }
}

}  // namespace wavetank::video
