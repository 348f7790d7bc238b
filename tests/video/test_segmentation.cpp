// Segmentation and the per-column sub-pixel interface search on synthetic rectified frames
// with known edges (area-sampled, blurred, noisy), in the grid's transposed layout.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>

#include "video/segmentation.hpp"

using namespace wavetank::video;

namespace {

struct Scene {
  int columns = 160, rows = 200;
  double waterline = 90.0;  // row
  cv::Vec3d air{165, 160, 150}, water{120, 112, 62}, ice_air{245, 245, 245},
      ice_water{185, 165, 95};
  double gradient = 0.12;           // relative lighting change across the columns
  std::vector<double> top, bottom;  // per column, NaN = no ice
};

// Fraction of pixel i (covering [i - 0.5, i + 0.5]) inside [a, b].
double overlap(int i, double a, double b) {
  return std::clamp(std::min(b, i + 0.5) - std::max(a, i - 0.5), 0.0, 1.0);
}

// `blur_across`: the optical blur's sigma across the columns (x), in columns; the default
// blurs along z only.
cv::Mat render(const Scene& s, double noise_sd, unsigned seed, bool meniscus = false,
               int bubble_row = -1, double blur_across = 0.01) {
  cv::Mat f(s.columns, s.rows, CV_32FC3);
  for (int j = 0; j < s.columns; ++j) {
    const double light = 1.0 + s.gradient * (static_cast<double>(j) / s.columns - 0.5);
    for (int i = 0; i < s.rows; ++i) {
      const double wet = overlap(i, s.waterline, 1e9);
      cv::Vec3d c = s.air * (1 - wet) + s.water * wet;
      if (meniscus && i >= s.waterline - 2 && i < s.waterline) c = s.air * 1.3;
      if (bubble_row >= 0 && (i == bubble_row || i == bubble_row + 1)) c = cv::Vec3d(225, 228, 230);
      if (!std::isnan(s.top[j])) {
        const double cover = overlap(i, s.top[j], s.bottom[j]);
        const double wet_ice = overlap(i, s.waterline, 1e9);
        const cv::Vec3d ice = s.ice_air * (1 - wet_ice) + s.ice_water * wet_ice;
        c = c * (1 - cover) + ice * cover;
      }
      f.at<cv::Vec3f>(j, i) = cv::Vec3f(c * light);
    }
  }
  // Optical blur, 0.6 samples along z (the rows of the transposed layout are the scene's
  // columns) and `blur_across` across the columns.
  cv::GaussianBlur(f, f, {0, 0}, 0.6, blur_across);
  cv::Mat noise(f.size(), CV_32FC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, noise_sd);
  f += noise;
  cv::Mat out;
  f.convertTo(out, CV_8UC3);
  return out;
}

// `near_waterline`: tops at 0.1 h above the waterline (a floating pile); otherwise every edge
// is at least 2 rows away from the waterline's own step.
Scene pile_scene(bool near_waterline = false) {
  Scene s;
  s.top.assign(s.columns, NAN);
  s.bottom.assign(s.columns, NAN);
  for (int j = 20; j < s.columns; ++j) {
    const double ramp = std::min(1.0, (j - 20) / 80.0), wobble = 0.37 * std::sin(0.3 * j);
    const double h = near_waterline ? 4.0 + 26.0 * ramp : 6.0 + 24.0 * ramp;  // rows
    s.top[j] = s.waterline + wobble - (near_waterline ? 0.1 * h : 3.0);       // sub-pixel positions
    s.bottom[j] = s.top[j] + h;
  }
  return s;
}

}  // namespace

TEST(Segmentation, SubPixelEdgesOnSyntheticPile) {
  const Scene s = pile_scene();
  const cv::Mat frame = render(s, 3.0, 7);
  SegmentationOptions o;
  o.min_run = 3;
  o.median_columns = 1;  // judge the raw per-column search
  const auto model = fit_background(frame, o);
  ColumnEdges e;
  find_edges(frame, model, o, e);
  double sum_top = 0, sum_bottom = 0;
  int n = 0;
  for (int j = 0; j < s.columns; ++j) {
    if (std::isnan(s.top[j])) {
      EXPECT_TRUE(std::isnan(e.top_row[j])) << "column " << j << " has no ice";
      continue;
    }
    ASSERT_FALSE(std::isnan(e.top_row[j])) << j;
    // Per column: noise 3 against a contrast of 60-100 over a 1.5-sample edge gives ~0.08
    // samples of scatter on each level and the crossing, and linear interpolation of an
    // area-sampled step up to 0.1 of bias: 0.4 samples is beyond 3 sigma of both together.
    EXPECT_NEAR(e.top_row[j], s.top[j], 0.4) << j;
    EXPECT_NEAR(e.bottom_row[j], s.bottom[j], 0.4) << j;
    sum_top += e.top_row[j] - s.top[j];
    sum_bottom += e.bottom_row[j] - s.bottom[j];
    ++n;
  }
  // Averaged over 140 columns the bias must be a small fraction of a sample.
  EXPECT_LT(std::abs(sum_top / n), 0.1);
  EXPECT_LT(std::abs(sum_bottom / n), 0.1);
  EXPECT_GT(model.air_samples, 0);
  EXPECT_GT(model.water_samples, 0);
}

// A rafted pile's top steps by a floe thickness at every floe end. The optics blur across
// the step too: a column next to it sees a faint shelf of the higher floe (a quarter of its
// contrast half a column away at sigma 0.7), which passes the ice threshold and starts the
// column's ice run at the higher floe's top. The top edge is where the contrast reaches half
// the column's own ice level, wherever the run began: measured on synth run's seed-3 pile,
// reading it from the shelf's level put the top +0.3 mm high on average (docs/video.md,
// "Edges under blur").
TEST(Segmentation, TopNextToAFloeEndIsTheColumnsOwnUnderBlur) {
  Scene s;
  s.top.assign(s.columns, NAN);
  s.bottom.assign(s.columns, NAN);
  for (int j = 8; j < s.columns - 8; ++j) {
    // Floes 8 columns long, alternately 5 rows higher (steps at column boundaries), every top
    // at least 3 rows above the waterline's own step.
    s.top[j] = s.waterline - ((j / 8) % 2 ? 8.3 : 3.3);
    s.bottom[j] = s.waterline + 20.0;
  }
  const cv::Mat frame = render(s, 3.0, 13, false, -1, 0.7);
  SegmentationOptions o;
  o.min_run = 3;
  o.max_gap = 4;
  o.median_columns = 1;  // judge the raw per-column search
  const auto model = fit_background(frame, o);
  ColumnEdges e;
  find_edges(frame, model, o, e);
  double sum = 0;
  int n = 0;
  for (int j = 9; j < s.columns - 9; ++j) {
    ASSERT_FALSE(std::isnan(e.top_row[j])) << j;
    // Next to a step the column's own coverage is 0.76 (its edge's half level moves by 0.4 of
    // the 0.6-sample z blur, 0.25 samples, down on the high side and up on the low one); with
    // noise 3 (0.1 samples) that is within 0.5. The shelf's top is 5 samples off.
    EXPECT_NEAR(e.top_row[j], s.top[j], 0.5) << j;
    sum += e.top_row[j] - s.top[j];
    ++n;
  }
  // The two sides of each step cancel: the mean bias is a small fraction of a sample (with
  // the shelf's level it was 0.65 samples high: 5 samples on every low-side column).
  EXPECT_LT(std::abs(sum / n), 0.1);
}

TEST(Segmentation, TopJustAboveTheWaterlineIsWithinASample) {
  // Freeboard of 0.1 h only: the ice changes colour at the waterline inside the top edge's
  // blur footprint, so the half-way level is ambiguous: within one sample, not a tenth.
  const Scene s = pile_scene(true);
  const cv::Mat frame = render(s, 3.0, 9);
  SegmentationOptions o;
  o.median_columns = 1;
  const auto model = fit_background(frame, o);
  ColumnEdges e;
  find_edges(frame, model, o, e);
  for (int j = 20; j < s.columns; ++j) {
    EXPECT_NEAR(e.top_row[j], s.top[j], 1.0) << j;
    EXPECT_NEAR(e.bottom_row[j], s.bottom[j], 1.0) << j;
  }
}

TEST(Segmentation, MeniscusAloneIsNotIce) {
  Scene s;
  s.top.assign(s.columns, NAN);
  s.bottom.assign(s.columns, NAN);
  for (int j = 100; j < s.columns; ++j) {  // ice in some columns so the model has a pile
    s.top[j] = s.waterline - 2;
    s.bottom[j] = s.waterline + 20;
  }
  const cv::Mat frame = render(s, 2.0, 11, true);
  SegmentationOptions o;
  o.min_run = 4;  // the meniscus is 2 rows, blurred to 3
  const auto model = fit_background(frame, o);
  ColumnEdges e;
  find_edges(frame, model, o, e);
  for (int j = 5; j < 95; ++j) EXPECT_TRUE(std::isnan(e.top_row[j])) << j;
  for (int j = 105; j < s.columns - 5; ++j)
    EXPECT_NEAR(e.bottom_row[j] - e.top_row[j], 22.0, 0.5) << j;
}

TEST(Segmentation, BubbleBelowThePileIsNotPartOfIt) {
  Scene s = pile_scene();
  const cv::Mat frame = render(s, 2.0, 5, false, 180);  // bubble line far below every pile
  SegmentationOptions o;
  o.min_run = 3;
  o.max_gap = 5;
  o.median_columns = 1;
  const auto model = fit_background(frame, o);
  ColumnEdges e;
  find_edges(frame, model, o, e);
  // Same per-column tolerance as SubPixelEdgesOnSyntheticPile: the bubble must not move it.
  for (int j = 30; j < s.columns; ++j) EXPECT_NEAR(e.bottom_row[j], s.bottom[j], 0.4) << j;
}

TEST(Segmentation, WaterlineFoundInIceFreeColumns) {
  Scene s = pile_scene();
  const cv::Mat frame = render(s, 2.0, 3);
  SegmentationOptions o;
  const auto model = fit_background(frame, o);
  ColumnEdges e;
  find_edges(frame, model, o, e);
  const auto line = find_waterline(frame, model, e);
  for (int j = 2; j < 18; ++j) {
    ASSERT_FALSE(std::isnan(line[j])) << j;
    // Pixel 90 is half wet after area sampling: the half-way crossing is at row 90 (noise 2
    // against a contrast of ~110 moves it by < 0.1 of a row; 0.35 leaves room for the blur).
    EXPECT_NEAR(line[j], s.waterline, 0.35) << j;
  }
}
