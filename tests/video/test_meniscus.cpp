// The meniscus correction (src/video/meniscus.hpp): a thin floating pile's top hides in the
// bright meniscus line on the glass; the waterline across the pile and its draft give the
// thickness back. Unit: the rule on hand-made columns. End to end: floe-rendered closed covers
// of 6 mm floes (one layer, two layers) floating on a wave with meniscus, noise, blur and MJPG,
// measured by measure_video against the window cut (glass_thickness_m, the same frames).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "support/cli.hpp"
#include "video/meniscus.hpp"
#include "video/pipeline.hpp"
#include "video/synth_floes.hpp"

namespace wavetank::video {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;
constexpr double kD = 0.006;  // floe thickness

TEST(Meniscus, DraftReplacesATopHiddenInTheBand) {
  MeniscusOptions o;  // ratio 0.9, band 3.8 mm, margin 0.4 mm, line tolerance 0.8 mm
  // Columns 0-5: 6 mm piles, waterline at 0, bottom -5.4 mm, top read at the line (+2 mm):
  // the line's height is 2 mm, the top becomes bottom + 5.4 / 0.9 = +0.6 mm.
  // Column 6: 30 mm pile floating true (top 3 mm above the waterline, draft 27 mm): kept.
  // Column 7: a floe riding high, top 3 mm above the waterline, over 1 mm above the line: ice.
  // Column 8: top 5 mm above the waterline (beyond any meniscus). Column 9: no waterline
  // seen. Column 10: no ice.
  std::vector<float> top{0.002f, 0.002f, 0.002f, 0.002f, 0.002f, 0.002f,
                         0.003f, 0.003f, 0.005f, 0.002f, kNaN};
  const std::vector<float> bottom{-0.0054f, -0.0054f, -0.0054f, -0.0054f, -0.0054f, -0.0054f,
                                  -0.027f,  -0.0054f, -0.0054f, -0.0054f, kNaN};
  const std::vector<float> water{0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, kNaN, kNaN};
  std::vector<float> corrected = top;
  EXPECT_EQ(correct_meniscus(corrected, bottom, water, o), 6);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(corrected[j], -0.0054 + 0.0054 / 0.9, 1e-7) << j;
  for (int j = 6; j < 10; ++j) EXPECT_FLOAT_EQ(corrected[j], top[j]) << j;
  EXPECT_TRUE(std::isnan(corrected[10]));
  // Too few candidate columns cannot tell the line's height: nothing is replaced.
  std::vector<float> few(top.begin() + 5, top.end());
  const std::vector<float> few_bottom(bottom.begin() + 5, bottom.end());
  const std::vector<float> few_water(water.begin() + 5, water.end());
  EXPECT_EQ(correct_meniscus(few, few_bottom, few_water, o), 0);
  o.density_ratio = 1.0;  // a pile as dense as water does not float
  EXPECT_THROW(validate(o), InputError);
}

// A closed cover of `layers` layers of 6 mm square floes (5 cm) from x = 14.0 m to the barrier
// at 15.0 m, floating with 10 % freeboard on a 1 cm, 0.86 Hz wave, each floe at the local
// surface height and slope; layer n is offset by n x 0.37 floe so the joints do not line up.
struct CoverResult {
  double video_h_eq_m, video_mean_m, glass_mean_m, corrected_fraction;
  double uncorrected_h_eq_m, uncorrected_mean_m;  // the same video, top - bottom everywhere
};

// Mean of the reported profile over the standing cover.
double profile_mean(const nlohmann::json& j) {
  double sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < j["profile"]["x_m"].size(); ++i) {
    const double x = j["profile"]["x_m"][i];
    const auto& v = j["profile"]["thickness_m"][i];
    if (x < 14.2 || x > 14.9 || v.is_null()) continue;
    sum += v.get<double>();
    ++n;
  }
  EXPECT_GT(n, 150);
  return n > 0 ? sum / n : 0.0;
}

CoverResult measure_cover(int layers) {
  wavetank::testing::ScratchDir dir;
  FloeVideoSpec s;
  s.width_px = 640;
  s.height_px = 280;
  s.view_width_m = 1.0;
  s.view_centre_x_m = 14.6;
  s.view_centre_z_m = -0.06;
  s.barrier_x_m = 15.0;
  s.floe_size_m = 0.05;
  s.floe_thickness_m = kD;
  s.wave_amplitude_m = 0.01;
  s.omega_rad_per_s = 2 * kPi * 0.86;
  s.wave_number_rad_per_m = 3.2;
  s.seed = 7;  // meniscus, noise 3, blur 0.7, bubbles, lighting: the SynthLook defaults
  const double h = layers * kD, top_above_eta = 0.1 * h;
  const double duration_s = 6.0;
  FloeVideo video(s, dir.file("v.avi"));
  const int frames = static_cast<int>(duration_s * s.fps);
  double glass_sum = 0;
  long glass_n = 0;
  const double t_last = (frames - 1) / s.fps, period = 1 / 0.86;
  for (int f = 0; f < frames; ++f) {
    FloeFrame fr;
    fr.t_s = f / s.fps;
    for (int layer = 0; layer < layers; ++layer) {
      // Centre of layer `layer` (0 = top) below the pile top.
      const double dz = top_above_eta - (layer + 0.5) * kD;
      const double offset = std::fmod(0.37 * layer, 1.0) * s.floe_size_m;
      for (double x = 14.0 + offset; x + 0.5 * s.floe_size_m <= 15.0; x += s.floe_size_m) {
        const double ph = s.wave_number_rad_per_m * x - s.omega_rad_per_s * fr.t_s;
        const double eta = s.wave_amplitude_m * std::cos(ph);
        const double th = std::atan(s.wave_amplitude_m * s.wave_number_rad_per_m * std::sin(ph));
        const cv::Matx33d r(std::cos(th), 0, std::sin(th), 0, 1, 0, -std::sin(th), 0, std::cos(th));
        fr.floes.push_back({{x, 0.0, eta + dz}, r});
      }
    }
    video.add(fr);
    // Truth: the window cut over the standing cover (away from the ends), last 3 periods
    // (the reported profile's frames).
    if (fr.t_s >= t_last - 3 * period - 1e-9) {
      for (double x = 14.2; x <= 14.9; x += 0.002) {
        const double g = glass_thickness_m(s, fr.floes, x);
        if (g > 0) {
          glass_sum += g;
          ++glass_n;
        }
      }
    }
  }
  video.finish(dir.file("camera.yaml"));
  VideoInputs in;
  in.video_path = dir.file("v.avi");
  in.camera_path = dir.file("camera.yaml");
  in.floe_thickness_m = kD;
  in.concentration = 1.0;
  in.barrier_x_m = 15.0;
  in.frequency_hz = 0.86;
  const auto j = measure_video(in, ThicknessOptions{});
  in.meniscus_correction = false;
  const auto j0 = measure_video(in, ThicknessOptions{});
  return {j["equilibrium_thickness_m"],  profile_mean(j),
          glass_sum / glass_n,           j["meniscus"]["corrected_column_fraction"],
          j0["equilibrium_thickness_m"], profile_mean(j0)};
}

// Without the correction these covers read +1.2 to +1.7 mm above their cut (the top at the
// meniscus, 2 mm above the waterline; docs/video.md "Thin piles"). With it: one layer within
// 0.5 mm (a third of a pixel, 1.56 mm); two layers within 0.8 mm: their 1.2 mm of ice above
// the water is drier than the meniscus in colour and is partly counted wet, and where the
// remaining excess (2 mm - 1.2 mm) is below the margin the top stands (measured +0.72 mm).
TEST(Meniscus, ThinClosedCoversReadTheirWindowCut) {
  for (int layers : {1, 2}) {
    const double tolerance = layers == 1 ? 0.5e-3 : 0.8e-3;
    const auto r = measure_cover(layers);
    std::printf(
        "[ %d layer(s) ] video h_eq %.2f mm, profile mean %.2f mm (uncorrected %.2f, "
        "%.2f), cut %.2f mm, corrected %.0f %% of columns\n",
        layers, 1e3 * r.video_h_eq_m, 1e3 * r.video_mean_m, 1e3 * r.uncorrected_h_eq_m,
        1e3 * r.uncorrected_mean_m, 1e3 * r.glass_mean_m, 100 * r.corrected_fraction);
    // The cut's mean where present is n d less the floes' rounded rims (radius d / 2 at both
    // ends of each 5 cm section: (1 - pi / 4) d x d / 5 cm = 0.15 mm per 6 mm layer at most).
    EXPECT_LE(r.glass_mean_m, layers * kD + 1e-9);
    EXPECT_GE(r.glass_mean_m, layers * kD - 0.2e-3);
    // The bias the correction removes is there without it.
    EXPECT_GT(r.uncorrected_mean_m - r.glass_mean_m, 0.5e-3) << layers;
    EXPECT_NEAR(r.video_mean_m, r.glass_mean_m, tolerance) << layers;
    EXPECT_NEAR(r.video_h_eq_m, layers * kD, tolerance) << layers;
    EXPECT_LT(r.video_mean_m, r.uncorrected_mean_m - 0.3e-3) << layers;
    EXPECT_GT(r.corrected_fraction, 0.5) << layers;  // the draft did the work
  }
}

}  // namespace
}  // namespace wavetank::video
