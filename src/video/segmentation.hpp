#pragma once
// Ice segmentation on a rectified frame (rows = z, columns = x; see grid.hpp) and the
// per-column interface search.
//
// Background model: two smooth colour fields, air (above the water) and water (the back wall
// seen through tinted water), each a quadratic polynomial in (x, z) per channel, fitted
// robustly to the frame itself (start from the top and bottom bands of the grid, then refit on
// every sample that one field explains). Lighting gradients and tint are smooth, so they are
// absorbed by the fields. A sample is ice when its colour is farther than `threshold` from
// the segment joining the two local background colours: blurred or compressed mixtures of air
// and water at the waterline (and the meniscus line, shorter than `min_run` rows) are not ice.
//
// Interfaces: per column, the top of the topmost floe is the first run of at least `min_run`
// ice samples from the top; the pile then continues downwards until more than `max_gap`
// background samples in a row (floes in a pile touch; a bubble or a floe drifting below it
// does not), and its last ice sample is the bottom of the bottommost floe. Each edge is refined to
// sub-sample precision where the contrast crosses half way between its background and ice levels
// (OpenLIF-style); the top's ice level is the largest contrast of the whole first ice run, not
// just of its first samples (blur across a floe end lends a column next to it a faint shelf of
// the higher floe, which starts the run but is not the column's ice). Columns without ice give NaN.
// Inside the pile, the waterline is where the ice turns from seen in air to seen through the water
// (meniscus.hpp uses it).

#include <opencv2/core.hpp>

#include <vector>

namespace wavetank::video {

struct BackgroundModel {
  // All images are in the transposed grid layout (one row per grid column, see grid.hpp).
  cv::Mat air;             // CV_32FC3, predicted background colour above water at every node
  cv::Mat water;           // CV_32FC3, predicted background colour below water
  cv::Mat segment;         // CV_32FC3, water - air
  cv::Mat inv_length2;     // CV_32F, 1 / |water - air|^2 (0 where the two agree)
  double threshold = 0.0;  // colour distance (L2, 8-bit units) over which a sample is ice
  double noise_l2 = 0.0;   // median distance of background samples to their field
  int air_samples = 0, water_samples = 0, ice_samples = 0;
};

struct SegmentationOptions {
  // Ice must stand out from the background by at least this much (8-bit L2): below it, JPEG
  // ringing and the meniscus line would pass for ice.
  double min_contrast = 18.0;
  // Threshold = max(min_contrast, noise_factor x median background distance): 4 x the median
  // keeps Gaussian noise false alarms below 1e-3 per sample.
  double noise_factor = 4.0;
  // Shortest run of ice samples accepted as a floe edge (rows); shorter runs are meniscus,
  // bubbles or noise.
  int min_run = 3;
  // Longest run of background samples inside the pile (seams between floes, dark joints).
  int max_gap = 4;
  // Columns in the running median that removes one- or two-column spikes (a bubble or a
  // droplet under the pile); edges of the pile itself span many columns and survive it.
  int median_columns = 7;
};

/// Fits the background fields to `rectified` (CV_8UC3). Throws NumericalError when the frame
/// has no usable air or water background.
BackgroundModel fit_background(const cv::Mat& rectified, const SegmentationOptions& options);
/// The same, refitting `model` in place (its buffers are reused: no allocation per refit).
void fit_background(const cv::Mat& rectified, const SegmentationOptions& options,
                    BackgroundModel& model);

/// Per-column ice distance image (CV_32F): distance of each sample to the air-water segment.
void ice_distance(const cv::Mat& rectified, const BackgroundModel& model, cv::Mat& distance);

struct ColumnEdges {
  std::vector<float> top_row;     // sub-sample row of the top of the topmost floe, NaN: no ice
  std::vector<float> bottom_row;  // sub-sample row of the bottom of the bottommost floe
  // Sub-sample row of the waterline across the pile: where the ice turns from seen in air to
  // seen through the tinted water (the largest step towards the water colour inside the pile,
  // if it exceeds the threshold); NaN where no such step is seen. See meniscus.hpp.
  std::vector<float> waterline_row;
};

/// Finds top and bottom in every column of `rectified`. When `bottom_source` is non-empty
/// (the frame rectified with the water map, same grid), bottoms are searched there instead.
void find_edges(const cv::Mat& rectified, const BackgroundModel& model,
                const SegmentationOptions& options, ColumnEdges& edges,
                const cv::Mat& bottom_source = {}, const BackgroundModel* bottom_model = nullptr);

/// Row of the waterline per column (NaN where it cannot be seen): in ice-free columns the
/// crossing from air to water colour; used for overlays.
std::vector<float> find_waterline(const cv::Mat& rectified, const BackgroundModel& model,
                                  const ColumnEdges& edges);

}  // namespace wavetank::video
