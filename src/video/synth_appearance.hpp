#pragma once
// The appearance stages every synthetic side-window video shares (the profile-driven renderer
// of synth.hpp and the floe renderer of synth_floes.hpp): the camera and window geometry, the
// water (tint, haze, meniscus), the back wall, the barrier comb, the lighting gradient, ice
// seen in air or through water, bubbles, blur, noise and the MJPG writer (atomic).

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <string>
#include <vector>

#include "video/camera.hpp"

namespace wavetank::video {

/// Image size and how the camera looks at the window plane.
struct SynthView {
  int width_px = 640;
  int height_px = 280;
  double view_width_m = 1.0;       // world width across the image centre row
  double view_centre_x_m = 14.6;   // world x at the image centre
  double view_centre_z_m = -0.06;  // world z at the image centre
  double roll_deg = 0.0;           // camera roll (image tilt)
  double keystone_per_px = 0.0;    // perspective term of the homography (1/px), e.g. 5e-5
  double radial_k1 = 0.0;          // lens distortion (OpenCV k1), 0: ideal lens
};

/// Colours and image degradations (BGR, 0-255).
struct SynthLook {
  cv::Scalar floe_bgr{245, 245, 245};
  cv::Scalar wall_bgr{150, 160, 170};
  cv::Scalar water_transmission{0.85, 0.75, 0.45};  // per channel, multiplies what is behind
  cv::Scalar water_haze_bgr{120, 110, 40};          // scattered light added by the water
  double water_haze_fraction = 0.25;
  double lighting_gradient = 0.15;  // relative brightness change across the image
  double noise_sd = 3.0;            // Gaussian noise per channel (8-bit units)
  double blur_px = 0.7;             // Gaussian blur sigma (optics)
  int bubbles_per_frame = 12;
  bool meniscus = true;
  int jpeg_quality = 90;  // MJPG quality (VideoWriter property)
  unsigned seed = 1;
};

/// Validates view and look (InputError naming the option).
void validate_view(const SynthView& view);
void validate_look(const SynthLook& look);

/// The view and look a video was rendered with, as recorded in truth.json: image size, roll,
/// keystone, k1, noise, blur and floe colour.
nlohmann::json view_and_look_truth(const SynthView& view, const SynthLook& look);

/// The camera model (ideal pinhole + k1, window homography) of a view.
CameraModel synth_camera(const SynthView& view);

/// World position of every raw pixel centre on the window plane (through the lens model),
/// its vertical size and the lighting factor, computed once per video.
struct WindowRaster {
  int width_px = 0, height_px = 0;
  std::vector<float> x_m, z_m, pixel_z_m, light;
  std::vector<float> cos_kx, sin_kx;  // of the wave number given to set_wave_number
  explicit WindowRaster(const SynthView& view, double lighting_gradient);
  void set_wave_number(double k_rad_per_m);
  /// Linear surface a cos(k x - omega t + phase) at pixel i, from the precomputed cos/sin.
  double surface_m(int i, double amplitude_m, double cos_wt, double sin_wt) const {
    return amplitude_m * (cos_kx[i] * cos_wt + sin_kx[i] * sin_wt);
  }
};

/// Colour of the scene behind the ice at a pixel: the back wall in air, seen through tinted
/// water below the surface (antialiased over the pixel height), the meniscus on the glass
/// and the barrier comb beyond barrier_x_m (0: none). `wet` returns the water fraction.
class Backdrop {
 public:
  explicit Backdrop(const SynthLook& look);
  cv::Vec3f behind(double x_m, double z_m, double pixel_z_m, double eta_m, double barrier_x_m,
                   double& wet) const;
  /// Ice of brightness `shade` (1: the floe colour) seen in air or through the water.
  cv::Vec3f ice(float shade, double wet) const;
  cv::Vec3f floe() const { return floe_; }

 private:
  cv::Vec3f under_water(const cv::Vec3f& c) const;
  SynthLook look_;
  cv::Vec3f wall_, floe_, trans_, haze_, water_;
  float haze_fraction_;
};

/// Bubbles, blur and noise on a float BGR image, then 8-bit.
void degrade_frame(const SynthLook& look, cv::RNG& rng, cv::Mat& image_f32, cv::Mat& noise,
                   cv::Mat& frame_u8);

/// MJPG AVI written to a temporary next to `path` and renamed into place by finish().
class MjpgFile {
 public:
  MjpgFile(const std::string& path, double fps, int width_px, int height_px, int quality);
  ~MjpgFile();
  void write(const cv::Mat& frame_u8) { writer_.write(frame_u8); }
  void finish();

 private:
  std::string path_, temp_;
  cv::VideoWriter writer_;
  bool done_ = false;
};

}  // namespace wavetank::video
