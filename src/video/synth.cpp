#include "video/synth.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "core/error.hpp"
#include "core/output.hpp"

namespace wavetank::video {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
constexpr double kGravity = 9.81;       // m/s^2, as in src/waves
constexpr double kFocalPerWidth = 1.0;  // f = image width: a ~53 degree lens
constexpr double kSeamDarkening = 0.8;  // layer and floe seams inside the pile, visible texture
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

cv::Matx33d world_to_undistorted(const SynthVideoSpec& s) {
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

}  // namespace

void validate(const SynthVideoSpec& s) {
  require(s.width_px >= 64 && s.width_px <= 4096, "--width-px", "expected 64..4096");
  require(s.height_px >= 48 && s.height_px <= 4096, "--height-px", "expected 48..4096");
  require(s.fps > 0 && s.fps <= 240, "--fps", "expected (0, 240]");
  require(s.duration_s > 0 && s.duration_s <= 3600, "--duration-s", "expected (0, 3600] s");
  require(s.view_width_m > 0, "--view-width-m", "expected > 0");
  require(std::abs(s.roll_deg) <= 20, "--roll-deg", "expected |roll| <= 20 degrees");
  require(std::abs(s.radial_k1) <= 0.5, "--k1", "expected |k1| <= 0.5");
  require(s.floe_size_m > 0 && s.floe_thickness_m > 0 && s.floe_thickness_m < s.floe_size_m,
          "floes", "expected 0 < thickness < size");
  require(s.concentration > 0 && s.concentration <= 1, "--concentration", "expected (0, 1]");
  require(s.equilibrium_thickness_m > s.floe_thickness_m, "--h-eq-m",
          "expected a rafted thickness above one floe thickness");
  require(s.transition_length_m > 0, "--transition-length-m", "expected > 0");
  require(s.frequency_hz > 0, "--frequency-hz", "expected > 0");
  require(s.heave_amplitude_m >= 0, "--heave-m", "expected >= 0");
  require(s.noise_sd >= 0 && s.blur_px >= 0, "--noise/--blur", "expected >= 0");
  require(s.jpeg_quality >= 10 && s.jpeg_quality <= 100, "--quality", "expected 10..100");
}

double synth_boundary_m(const SynthVideoSpec& s, double t_s) {
  return s.x0_start_m + s.boundary_speed_m_per_s * (t_s - s.t0_s);
}

double synth_thickness_m(const SynthVideoSpec& s, double x, double t) {
  if (x > s.barrier_x_m) return 0.0;
  const double x0 = synth_boundary_m(s, t);
  const double d = s.floe_thickness_m, c0d = s.concentration * d, h = s.equilibrium_thickness_m;
  const double lo = x0 - 0.5 * s.transition_length_m;
  const double lin = c0d + (h - c0d) * (x - lo) / s.transition_length_m;
  if (lin >= h) return h;
  if (lin >= d) return lin;
  // Single floes upwave of the continuous pile, drifting towards the barrier.
  const double pitch = s.floe_size_m / s.concentration;
  return fmod_positive(x - s.drift_speed_m_per_s * (t - s.t0_s), pitch) < s.floe_size_m ? d : 0.0;
}

CameraModel synth_camera(const SynthVideoSpec& s) {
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

nlohmann::json render_synthetic_video(const SynthVideoSpec& s, const std::string& video_path,
                                      const std::string& camera_path) {
  validate(s);
  const CameraModel cam = synth_camera(s);
  const int w = s.width_px, hgt = s.height_px, n = w * hgt;
  // World coordinates of every raw pixel centre (through the lens model when distorted).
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
  std::vector<float> wx(n), wz(n), pz(n), light(n), ckx(n), skx(n);
  const double k = s.wave_number_rad_per_m > 0 ? s.wave_number_rad_per_m
                                               : std::pow(2 * kPi * s.frequency_hz, 2) / kGravity;
  for (int i = 0; i < n; ++i) {
    const auto p = apply_homography(cam.window_homography, und[i]);
    const auto q = apply_homography(cam.window_homography, und[i] + cv::Point2d(0, 1));
    wx[i] = static_cast<float>(p.x);
    wz[i] = static_cast<float>(p.y);
    pz[i] = static_cast<float>(std::max(1e-6, std::abs(p.y - q.y)));
    const double fu = raw[i].x / w - 0.5, fv = raw[i].y / hgt - 0.5;
    light[i] = static_cast<float>(1.0 + s.lighting_gradient * (fu + 0.6 * fv));
    ckx[i] = static_cast<float>(std::cos(k * p.x));
    skx[i] = static_cast<float>(std::sin(k * p.x));
  }
  const double omega = 2 * kPi * s.frequency_hz;
  const auto frames = static_cast<int>(std::floor(s.duration_s * s.fps + 1e-9));
  const fs::path target(video_path);
  const fs::path temp = target.parent_path() /
                        (target.stem().string() + ".tmp" + std::to_string(::getpid()) + ".avi");
  cv::VideoWriter writer;
  writer.open(temp.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), s.fps, {w, hgt}, true);
  if (!writer.isOpened()) throw InputError(video_path, "", "cannot write the video (MJPG AVI)");
  writer.set(cv::VIDEOWRITER_PROP_QUALITY, s.jpeg_quality);
  cv::RNG rng(s.seed);
  cv::Mat frame(hgt, w, CV_8UC3), noise(hgt, w, CV_32FC3);
  cv::Mat img(hgt, w, CV_32FC3);
  const double d = s.floe_thickness_m, fb = s.freeboard_fraction;
  const cv::Vec3f wall(s.wall_bgr[0], s.wall_bgr[1], s.wall_bgr[2]);
  const cv::Vec3f floe(s.floe_bgr[0], s.floe_bgr[1], s.floe_bgr[2]);
  const cv::Vec3f trans(s.water_transmission[0], s.water_transmission[1], s.water_transmission[2]);
  const cv::Vec3f haze(s.water_haze_bgr[0], s.water_haze_bgr[1], s.water_haze_bgr[2]);
  const float hf = static_cast<float>(s.water_haze_fraction);
  auto under_water = [&](const cv::Vec3f& c) {
    return cv::Vec3f(c[0] * trans[0], c[1] * trans[1], c[2] * trans[2]) * (1 - hf) + haze * hf;
  };
  const cv::Vec3f water = under_water(wall);
  for (int f = 0; f < frames; ++f) {
    const double t = s.t0_s + f / s.fps;
    const float co = static_cast<float>(std::cos(omega * t)),
                so = static_cast<float>(std::sin(omega * t));
    const float a = static_cast<float>(s.heave_amplitude_m);
    for (int v = 0; v < hgt; ++v) {
      cv::Vec3f* row = img.ptr<cv::Vec3f>(v);
      for (int u = 0; u < w; ++u) {
        const int i = v * w + u;
        const double x = wx[i], z = wz[i], p = pz[i];
        const double eta = a * (ckx[i] * co + skx[i] * so);  // a cos(k x - omega t)
        const double wet = std::clamp((eta - z) / p + 0.5, 0.0, 1.0);
        cv::Vec3f bg = wall * (1 - wet) + water * wet;
        if (s.meniscus && z > eta && z - eta < kMeniscusM) bg *= kMeniscusBrightness;
        if (x > s.barrier_x_m &&
            fmod_positive(x - s.barrier_x_m, kBarrierPitchM) < kBarrierToothM) {
          bg *= kBarrierShade;
        }
        const double h = synth_thickness_m(s, x, t);
        cv::Vec3f c = bg;
        if (h > 0) {
          const double top = eta + fb * h, bottom = top - h;
          const double cover = std::clamp((top - z) / p + 0.5, 0.0, 1.0) *
                               std::clamp((z - bottom) / p + 0.5, 0.0, 1.0);
          if (cover > 0) {
            // Layer seams every d below the top, floe joints every floe size, offset by layer.
            const double depth = top - z;
            const int layer = static_cast<int>(depth / d);
            const double in_layer = depth - layer * d;
            const double joint = fmod_positive(x + 0.37 * layer * s.floe_size_m, s.floe_size_m);
            float shade = 1.0f;
            if (h > 1.5 * d && layer >= 1 && (in_layer < 0.6 * p || joint < 0.6 * p)) {
              shade = kSeamDarkening;
            }
            const cv::Vec3f ice_air = floe * shade;
            const cv::Vec3f ice = ice_air * (1 - wet) + under_water(ice_air) * wet;
            c = bg * (1 - cover) + ice * cover;
          }
        }
        row[u] = c * light[i];
      }
    }
    for (int b = 0; b < s.bubbles_per_frame; ++b) {
      const int u = rng.uniform(0, w), v = rng.uniform(hgt / 2, hgt);
      cv::circle(img, {u, v}, static_cast<int>(std::ceil(kBubbleRadiusPx)),
                 cv::Scalar(220, 225, 230), cv::FILLED, cv::LINE_AA);
    }
    if (s.blur_px > 0) cv::GaussianBlur(img, img, {0, 0}, s.blur_px);
    if (s.noise_sd > 0) {
      rng.fill(noise, cv::RNG::NORMAL, 0.0, s.noise_sd);
      img += noise;
    }
    img.convertTo(frame, CV_8UC3);
    writer.write(frame);
  }
  writer.release();
  std::error_code ec;
  fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp, ec);
    throw InputError(video_path, "", "cannot move the video into place: " + ec.message());
  }
  write_camera(camera_path, cam);
  const double t_end = s.t0_s + (frames - 1) / s.fps;
  nlohmann::json truth;
  truth["equilibrium_thickness_m"] = s.equilibrium_thickness_m;
  truth["layers"] = s.equilibrium_thickness_m / d;
  truth["boundary_speed_m_per_s"] = s.boundary_speed_m_per_s;
  truth["x0_start_m"] = s.x0_start_m;
  truth["x0_end_m"] = synth_boundary_m(s, t_end);
  truth["transition_length_m"] = s.transition_length_m;
  truth["floe_thickness_m"] = d;
  truth["floe_size_m"] = s.floe_size_m;
  truth["concentration"] = s.concentration;
  truth["drift_speed_m_per_s"] = s.drift_speed_m_per_s;
  truth["barrier_x_m"] = s.barrier_x_m;
  truth["frequency_hz"] = s.frequency_hz;
  truth["heave_amplitude_m"] = s.heave_amplitude_m;
  truth["wave_number_rad_per_m"] = k;
  truth["fps"] = s.fps;
  truth["frames"] = frames;
  truth["t0_s"] = s.t0_s;
  truth["image"] = {{"width_px", w}, {"height_px", hgt}};
  truth["roll_deg"] = s.roll_deg;
  truth["keystone_per_px"] = s.keystone_per_px;
  truth["radial_k1"] = s.radial_k1;
  truth["noise_sd"] = s.noise_sd;
  truth["blur_px"] = s.blur_px;
  truth["floe_bgr"] = {s.floe_bgr[0], s.floe_bgr[1], s.floe_bgr[2]};
  truth["seed"] = s.seed;
  return truth;
}

}  // namespace wavetank::video
