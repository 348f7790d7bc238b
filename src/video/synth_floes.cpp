#include "video/synth_floes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/error.hpp"

namespace wavetank::video {
namespace {

// Below this |n_z| a plate stands on edge: the section is its bounding box (as the twin's
// probe does; such floes are rare and brief).
constexpr double kOnEdgeNormalZ = 0.2;
// x nodes per image pixel: a floe end is placed within 1/8 pixel.
constexpr int kNodesPerPixel = 4;
// Seams where two floes meet inside the pile (a pixel covered by both) are darker (visible
// texture, as the profile renderer's layer seams); the pile's outline keeps the floe colour.
constexpr float kSeamDarkening = 0.8f;
// Floe-to-floe brightness spread (+-), so single floes are told apart in the image.
constexpr double kShadeSpread = 0.05;

void require(bool ok, const std::string& field, const std::string& problem) {
  if (!ok) throw InputError("", field, problem);
}

double core_half_m(const FloeVideoSpec& s) {
  switch (s.shape) {
    case FloeShape::kSquare:
    case FloeShape::kDisc:
      return 0.5 * s.floe_size_m - 0.5 * s.floe_thickness_m;
    case FloeShape::kSphere:
      return 0.0;
  }
  return 0.0;
}

double margin_m(const FloeVideoSpec& s) {
  return s.shape == FloeShape::kSphere ? 0.5 * s.floe_size_m : 0.5 * s.floe_thickness_m;
}

double bounding_radius_m(const FloeVideoSpec& s) {
  const double a = core_half_m(s);
  return (s.shape == FloeShape::kSquare ? std::sqrt(2.0) * a : a) + margin_m(s);
}

// Centre moved to the periodic image nearest y.
cv::Vec3d nearest_image(const FloeVideoSpec& s, const FloeBody& f, double y) {
  cv::Vec3d c = f.centre_m;
  if (s.strip_width_m > 0) c[1] -= s.strip_width_m * std::round((c[1] - y) / s.strip_width_m);
  return c;
}

float floe_shade(std::uint32_t i) {
  // A fixed pseudo-random brightness per floe index (Knuth's multiplicative hash).
  const std::uint32_t h = i * 2654435761u;
  return static_cast<float>(1.0 - kShadeSpread + 2.0 * kShadeSpread * (h >> 8) / 16777216.0);
}

}  // namespace

void validate(const FloeVideoSpec& s) {
  validate_view(s);
  validate_look(s);
  require(s.fps > 0 && s.fps <= 240, "--fps", "expected (0, 240]");
  require(s.floe_size_m > 0, "floes.size_m", "expected > 0");
  if (s.shape != FloeShape::kSphere) {
    require(s.floe_thickness_m > 0 && s.floe_thickness_m < s.floe_size_m, "floes.thickness_m",
            "expected 0 < thickness < size");
  }
  require(s.strip_width_m >= 0, "strip_width_m", "expected >= 0");
  require(s.wave_amplitude_m >= 0 && s.omega_rad_per_s >= 0, "wave", "expected A, omega >= 0");
}

bool floe_vertical_extent(const FloeVideoSpec& s, const FloeBody& f, double x, double y,
                          double& bottom, double& top) {
  const cv::Vec3d c = nearest_image(s, f, y);
  const double rb = bounding_radius_m(s), r = margin_m(s), a = core_half_m(s);
  if (std::fabs(c[0] - x) > rb || std::fabs(c[1] - y) > rb) return false;
  if (s.shape == FloeShape::kSphere) {
    const double d2 = (c[0] - x) * (c[0] - x) + (c[1] - y) * (c[1] - y);
    if (d2 > r * r) return false;
    const double h = std::sqrt(r * r - d2);
    bottom = c[2] - h;
    top = c[2] + h;
    return true;
  }
  const cv::Matx33d& R = f.rotation;
  const cv::Vec3d n(R(0, 2), R(1, 2), R(2, 2));
  if (std::fabs(n[2]) < kOnEdgeNormalZ) {
    const double e = rb * std::sqrt(1 - n[2] * n[2]) + r;
    bottom = c[2] - e;
    top = c[2] + e;
    return true;
  }
  const double zp = c[2] - (n[0] * (x - c[0]) + n[1] * (y - c[1])) / n[2];
  const cv::Vec3d local = R.t() * (cv::Vec3d(x, y, zp) - c);
  double off = 0.0;
  if (s.shape == FloeShape::kSquare) {
    off =
        std::hypot(local[0] - std::clamp(local[0], -a, a), local[1] - std::clamp(local[1], -a, a));
  } else {
    off = std::max(0.0, std::hypot(local[0], local[1]) - a);
  }
  if (off > r) return false;
  const double half = std::sqrt(r * r - off * off) / std::fabs(n[2]);
  bottom = zp - half;
  top = zp + half;
  return true;
}

double glass_thickness_m(const FloeVideoSpec& s, const std::vector<FloeBody>& floes, double x) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const FloeBody& f : floes) {
    double b, t;
    if (floe_vertical_extent(s, f, x, s.glass_y_m, b, t)) {
      lo = std::min(lo, b);
      hi = std::max(hi, t);
    }
  }
  return hi > lo ? hi - lo : 0.0;
}

FloeVideo::FloeVideo(const FloeVideoSpec& spec, const std::string& video_path)
    : spec_(spec),
      raster_((validate(spec), spec), spec.lighting_gradient),
      backdrop_(spec),
      rng_(spec.seed) {
  raster_.set_wave_number(spec.wave_number_rad_per_m);
  const auto [lo, hi] = std::minmax_element(raster_.x_m.begin(), raster_.x_m.end());
  node_dx_m_ = spec.view_width_m / (kNodesPerPixel * spec.width_px);
  node_x0_m_ = *lo;
  nodes_.resize(static_cast<std::size_t>((*hi - *lo) / node_dx_m_) + 2);
  image_.create(spec.height_px, spec.width_px, CV_32FC3);
  if (!video_path.empty()) {
    file_ = std::make_unique<MjpgFile>(video_path, spec.fps, spec.width_px, spec.height_px,
                                       spec.jpeg_quality);
  }
}

FloeVideo::~FloeVideo() = default;

const cv::Mat& FloeVideo::draw(const FloeFrame& frame) {
  const FloeVideoSpec& s = spec_;
  for (auto& n : nodes_) n.clear();
  const double rb = bounding_radius_m(s);
  const int count = static_cast<int>(nodes_.size());
  for (std::size_t i = 0; i < frame.floes.size(); ++i) {
    const FloeBody& f = frame.floes[i];
    const cv::Vec3d c = nearest_image(s, f, s.glass_y_m);
    if (std::fabs(c[1] - s.glass_y_m) > rb) continue;  // does not cross the window plane
    const int j0 = std::max(0, static_cast<int>(std::floor((c[0] - rb - node_x0_m_) / node_dx_m_)));
    const int j1 =
        std::min(count - 1, static_cast<int>(std::ceil((c[0] + rb - node_x0_m_) / node_dx_m_)));
    for (int j = j0; j <= j1; ++j) {
      double b, t;
      if (floe_vertical_extent(s, f, node_x0_m_ + j * node_dx_m_, s.glass_y_m, b, t)) {
        nodes_[j].push_back(
            {static_cast<float>(b), static_cast<float>(t), static_cast<std::uint32_t>(i)});
      }
    }
  }
  const double amplitude = frame.wave_ramp * s.wave_amplitude_m;
  const double wt = s.omega_rad_per_s * frame.t_s - s.wave_phase_rad;
  const double cw = std::cos(wt), sw = std::sin(wt);
  const int w = s.width_px, hgt = s.height_px;
  for (int v = 0; v < hgt; ++v) {
    cv::Vec3f* row = image_.ptr<cv::Vec3f>(v);
    for (int u = 0; u < w; ++u) {
      const int i = v * w + u;
      const double x = raster_.x_m[i], z = raster_.z_m[i], p = raster_.pixel_z_m[i];
      const double eta = raster_.surface_m(i, amplitude, cw, sw);
      double wet = 0.0;
      const cv::Vec3f bg = backdrop_.behind(x, z, p, eta, s.barrier_x_m, wet);
      cv::Vec3f c = bg;
      const int j = static_cast<int>(std::lround((x - node_x0_m_) / node_dx_m_));
      if (j >= 0 && j < count && !nodes_[j].empty()) {
        double cover = 0.0, best = 0.0;
        int touching = 0;
        std::uint32_t floe = 0;
        for (const Interval& in : nodes_[j]) {
          const double k = std::clamp((in.top_m - z) / p + 0.5, 0.0, 1.0) *
                           std::clamp((z - in.bottom_m) / p + 0.5, 0.0, 1.0);
          if (k <= 0) continue;
          ++touching;
          cover += k;
          if (k > best) {
            best = k;
            floe = in.floe;
          }
        }
        if (cover > 0) {
          cover = std::min(1.0, cover);
          float shade = floe_shade(floe);
          if (touching > 1) shade *= kSeamDarkening;  // a pixel shared by two floes: a seam
          c = bg * static_cast<float>(1 - cover) +
              backdrop_.ice(shade, wet) * static_cast<float>(cover);
        }
      }
      row[u] = c * raster_.light[i];
    }
  }
  return image_;
}

void FloeVideo::add(const FloeFrame& frame) {
  if (!file_) throw InputError("", "video", "FloeVideo without a file cannot add frames");
  draw(frame);
  degrade_frame(spec_, rng_, image_, noise_, frame_);
  file_->write(frame_);
  ++frames_;
}

nlohmann::json FloeVideo::finish(const std::string& camera_path) {
  if (!file_) throw InputError("", "video", "FloeVideo without a file has nothing to finish");
  file_->finish();
  write_camera(camera_path, synth_camera(spec_));
  return {{"frames", frames_},
          {"fps", spec_.fps},
          {"image", {{"width_px", spec_.width_px}, {"height_px", spec_.height_px}}},
          {"glass_y_m", spec_.glass_y_m}};
}

cv::Mat render_floe_frame(const FloeVideoSpec& spec, const FloeFrame& frame) {
  FloeVideo video(spec, "");
  cv::Mat out;
  video.draw(frame).convertTo(out, CV_8UC3);
  return out;
}

}  // namespace wavetank::video
