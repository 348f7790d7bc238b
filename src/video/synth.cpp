#include "video/synth.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/output.hpp"

namespace wavetank::video {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kGravity = 9.81;       // m/s^2, as in src/waves
constexpr double kSeamDarkening = 0.8;  // layer and floe seams inside the pile, visible texture

void require(bool ok, const std::string& field, const std::string& problem) {
  if (!ok) throw InputError("", field, problem);
}

double fmod_positive(double a, double b) {
  const double r = std::fmod(a, b);
  return r < 0 ? r + b : r;
}

}  // namespace

void validate(const SynthVideoSpec& s) {
  validate_view(s);
  validate_look(s);
  require(s.fps > 0 && s.fps <= 240, "--fps", "expected (0, 240]");
  require(s.duration_s > 0 && s.duration_s <= 3600, "--duration-s", "expected (0, 3600] s");
  require(s.floe_size_m > 0 && s.floe_thickness_m > 0 && s.floe_thickness_m < s.floe_size_m,
          "floes", "expected 0 < thickness < size");
  require(s.concentration > 0 && s.concentration <= 1, "--concentration", "expected (0, 1]");
  require(s.equilibrium_thickness_m > s.floe_thickness_m, "--h-eq-m",
          "expected a rafted thickness above one floe thickness");
  require(s.transition_length_m > 0, "--transition-length-m", "expected > 0");
  require(s.frequency_hz > 0, "--frequency-hz", "expected > 0");
  require(s.heave_amplitude_m >= 0, "--heave-m", "expected >= 0");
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

nlohmann::json render_synthetic_video(const SynthVideoSpec& s, const std::string& video_path,
                                      const std::string& camera_path) {
  validate(s);
  const CameraModel cam = synth_camera(s);
  const int w = s.width_px, hgt = s.height_px;
  WindowRaster raster(s, s.lighting_gradient);
  const double k = s.wave_number_rad_per_m > 0 ? s.wave_number_rad_per_m
                                               : std::pow(2 * kPi * s.frequency_hz, 2) / kGravity;
  raster.set_wave_number(k);
  const double omega = 2 * kPi * s.frequency_hz;
  const auto frames = static_cast<int>(std::floor(s.duration_s * s.fps + 1e-9));
  MjpgFile file(video_path, s.fps, w, hgt, s.jpeg_quality);
  const Backdrop backdrop(s);
  cv::RNG rng(s.seed);
  cv::Mat frame(hgt, w, CV_8UC3), noise(hgt, w, CV_32FC3);
  cv::Mat img(hgt, w, CV_32FC3);
  const double d = s.floe_thickness_m, fb = s.freeboard_fraction;
  for (int f = 0; f < frames; ++f) {
    const double t = s.t0_s + f / s.fps;
    const double co = std::cos(omega * t), so = std::sin(omega * t);
    for (int v = 0; v < hgt; ++v) {
      cv::Vec3f* row = img.ptr<cv::Vec3f>(v);
      for (int u = 0; u < w; ++u) {
        const int i = v * w + u;
        const double x = raster.x_m[i], z = raster.z_m[i], p = raster.pixel_z_m[i];
        const double eta = raster.surface_m(i, s.heave_amplitude_m, co, so);
        double wet = 0.0;
        const cv::Vec3f bg = backdrop.behind(x, z, p, eta, s.barrier_x_m, wet);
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
            c = bg * static_cast<float>(1 - cover) +
                backdrop.ice(shade, wet) * static_cast<float>(cover);
          }
        }
        row[u] = c * raster.light[i];
      }
    }
    degrade_frame(s, rng, img, noise, frame);
    file.write(frame);
  }
  file.finish();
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
  truth.update(view_and_look_truth(s, s));
  truth["seed"] = s.seed;
  return truth;
}

}  // namespace wavetank::video
