#include "video/segmentation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace wavetank::video {
namespace {

constexpr int kFitIterations = 4;          // labels settle after 2-3 refits on tank scenes
constexpr double kSeedBand = 0.08;         // top/bottom fraction of the rows seeding air/water
constexpr int kTargetSamplesPerSide = 48;  // fit on a ~48 x 48 subsample: ample for 6 terms
constexpr int kMinClassSamples = 24;       // fewer samples cannot pin a quadratic field
constexpr int kEdgeReach = 2;  // samples each side of an edge for its two levels (blur ~1 sample)
// An edge whose first samples reach less than this fraction of their ice run's largest
// contrast starts with a shelf lent by blur from a neighbouring column's floe: a floe's own
// contrast varies less along a column (shades +-5 %; a dark floe's darker seams stand ~1.25x
// out). Below it the edge is read at half the run's level, which is the neighbour's edge only
// where the neighbour covers more than half of the column.
constexpr float kShelfFraction = 0.75f;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

struct Sample {
  float x, z;  // normalised [-1, 1]
  std::array<float, 3> colour;
  int label;  // 0 air, 1 water, 2 ice/unknown
};

int basis_size(int level) { return level == 0 ? 3 : (level == 1 ? 4 : 6); }

void basis(float x, float z, int level, double* b) {
  b[0] = 1.0;
  b[1] = x;
  b[2] = x * x;
  if (level >= 1) b[3] = z;
  if (level >= 2) {
    b[4] = x * z;
    b[5] = z * z;
  }
}

struct Field {
  int level = 0;
  double coef[6][3] = {};  // basis term x channel
  // Coefficients of the quadratic in z along a column at x: v = q[0] + q[1] z + q[2] z^2.
  void along_column(float x, double q[3][3]) const {
    for (int c = 0; c < 3; ++c) {
      q[c][0] = coef[0][c] + coef[1][c] * x + coef[2][c] * x * x;
      q[c][1] = level >= 1 ? coef[3][c] + (level >= 2 ? coef[4][c] * x : 0.0) : 0.0;
      q[c][2] = level >= 2 ? coef[5][c] : 0.0;
    }
  }
  std::array<float, 3> at(float x, float z) const {
    double b[6];
    basis(x, z, level, b);
    std::array<float, 3> out{};
    for (int c = 0; c < 3; ++c) {
      double v = 0;
      for (int k = 0; k < basis_size(level); ++k) v += b[k] * coef[k][c];
      out[c] = static_cast<float>(v);
    }
    return out;
  }
};

bool fit_field(const std::vector<Sample>& samples, int label, bool allow_z, Field& field) {
  float z_lo = 1e9f, z_hi = -1e9f;
  int n = 0;
  for (const auto& s : samples) {
    if (s.label != label) continue;
    ++n;
    z_lo = std::min(z_lo, s.z);
    z_hi = std::max(z_hi, s.z);
  }
  if (n < kMinClassSamples) return false;
  // Only fit a z dependence the samples actually span; extrapolating a band's z curvature
  // across the frame would invent background.
  const float span = z_hi - z_lo;
  field.level = !allow_z ? 0 : (span >= 0.5f ? 2 : (span >= 0.2f ? 1 : 0));
  const int m = basis_size(field.level);
  cv::Mat a(n, m, CV_64F), y(n, 3, CV_64F);
  int r = 0;
  for (const auto& s : samples) {
    if (s.label != label) continue;
    basis(s.x, s.z, field.level, a.ptr<double>(r));
    for (int c = 0; c < 3; ++c) y.at<double>(r, c) = s.colour[c];
    ++r;
  }
  cv::Mat coef;
  if (!cv::solve(a, y, coef, cv::DECOMP_QR)) return false;
  for (int k = 0; k < m; ++k) {
    for (int c = 0; c < 3; ++c) field.coef[k][c] = coef.at<double>(k, c);
  }
  return true;
}

double distance(const std::array<float, 3>& p, const std::array<float, 3>& q) {
  double s = 0;
  for (int c = 0; c < 3; ++c) s += (p[c] - q[c]) * (p[c] - q[c]);
  return std::sqrt(s);
}

// Squared distance of colour p (8-bit) to the segment a + t v, t in [0, 1].
inline float segment_distance2(const uchar* p, const float* a, const float* v, float inv_vv) {
  const float d0 = p[0] - a[0], d1 = p[1] - a[1], d2 = p[2] - a[2];
  float t = (d0 * v[0] + d1 * v[1] + d2 * v[2]) * inv_vv;
  t = std::clamp(t, 0.0f, 1.0f);
  const float e0 = d0 - t * v[0], e1 = d1 - t * v[1], e2 = d2 - t * v[2];
  return e0 * e0 + e1 * e1 + e2 * e2;
}

struct ColumnView {
  const uchar* pixels;
  const float* air;
  const float* seg;
  const float* inv;
  float d(int i) const {
    return std::sqrt(segment_distance2(pixels + 3 * i, air + 3 * i, seg + 3 * i, inv[i]));
  }
  float d2(int i) const {
    return segment_distance2(pixels + 3 * i, air + 3 * i, seg + 3 * i, inv[i]);
  }
};

// Sub-sample position where the contrast crosses half way between the background level (the
// samples beyond the run start `i0` in direction `out`) and the ice level (from i0 inwards).
// `run_level` > 0: the largest contrast of the ice run that starts at i0, `run_length` its
// samples; where the contrast next to i0 is below kShelfFraction of it, the run began with a
// shelf (a neighbouring column's floe lent by blur, see find_edges), and the edge is where the
// contrast reaches half of the run's level, further in.
float refine_edge(const ColumnView& col, int rows, int i0, int out, float run_level = 0.0f,
                  int run_length = 0) {
  auto inside = [rows](int i) { return i >= 0 && i < rows; };
  float lo = std::numeric_limits<float>::max(), hi = 0.0f;
  int reach = 0;
  for (int k = 1; k <= kEdgeReach && inside(i0 + out * k); ++k) {
    lo = std::min(lo, col.d(i0 + out * k));
    reach = k;
  }
  if (reach == 0) return static_cast<float>(i0) + 0.5f * out;  // ice reaches the grid end
  for (int k = 0; k <= kEdgeReach && inside(i0 - out * k); ++k)
    hi = std::max(hi, col.d(i0 - out * k));
  int inner = kEdgeReach;
  if (hi < kShelfFraction * run_level) {
    hi = run_level;
    inner = std::max(inner, run_length);
  }
  const float level = 0.5f * (lo + hi);
  int prev_pos = i0 + out * reach;
  float prev = col.d(prev_pos);
  for (int k = reach - 1; k >= -inner && inside(i0 + out * k); --k) {
    const int pos = i0 + out * k;
    const float cur = col.d(pos);
    if (cur >= level && prev < level) {
      return static_cast<float>(prev_pos) - out * (level - prev) / (cur - prev);
    }
    prev = cur;
    prev_pos = pos;
  }
  return static_cast<float>(i0) + 0.5f * out;
}

// Wetness of sample i: its colour's component along the chromatic part of the air -> water
// change (that change with its grey, brightness part removed; 8-bit units). The water's tint
// is a colour change; the meniscus, a floe's shade and the seams are mostly brightness
// changes, so the meniscus above a thin pile and the ice in air below it read alike.
inline float wetness(const ColumnView& col, int i) {
  const uchar* p = col.pixels + 3 * i;
  const float* a = col.air + 3 * i;
  const float* v = col.seg + 3 * i;
  const float grey = (v[0] + v[1] + v[2]) / 3.0f;
  const float u0 = v[0] - grey, u1 = v[1] - grey, u2 = v[2] - grey;
  const float uu = u0 * u0 + u1 * u1 + u2 * u2;
  if (!(uu > 1e-6f)) return 0.0f;
  return ((p[0] - a[0]) * u0 + (p[1] - a[1]) * u1 + (p[2] - a[2]) * u2) / std::sqrt(uu);
}

// The waterline across the pile between rows top_start and bottom_start: ice above the water
// is seen in air, below it through the tinted water, whose colour change has the direction of
// the background's own air -> water change. The largest central-difference step towards water
// (the bottom edge's own kEdgeReach samples excluded: the water background below bright ice
// is also "wetter"), placed by the wet length integrated from the air down to two samples past
// the step (below). Seams and floe shades are brightness steps, mostly across that direction; a
// step below `threshold` is not a waterline (NaN).
float find_pile_waterline(const ColumnView& col, int rows, int top_start, int bottom_start,
                          float threshold) {
  if (col.inv[std::clamp(top_start, 0, rows - 1)] <= 0.0f) return kNaN;
  int best = -1;
  float best_step = threshold;
  for (int k = std::max(top_start, 1); k + 1 <= bottom_start - kEdgeReach && k + 1 < rows; ++k) {
    const float step = wetness(col, k + 1) - wetness(col, k - 1);
    if (step > best_step) {
      best_step = step;
      best = k;
    }
  }
  if (best < 0) return kNaN;
  // Wet length above the end of the step, integrated from the air above the top: the sum of
  // the samples' wet fractions is kept by blur and by the video's half-resolution chroma.
  const int hi = std::min(best + 2, bottom_start - 1);
  float wet_level = wetness(col, best + 1);
  for (int i = best + 2; i <= hi; ++i) wet_level = std::max(wet_level, wetness(col, i));
  if (!(wet_level > threshold)) return kNaN;
  float wet_rows = 0.0f;
  for (int i = std::max(0, top_start - kEdgeReach); i <= hi; ++i)
    wet_rows += std::clamp(wetness(col, i) / wet_level, 0.0f, 1.0f);
  return static_cast<float>(hi) + 0.5f - wet_rows;
}

// Running median over `width` columns of the finite values (NaN columns stay NaN).
void median_filter(std::vector<float>& v, int width) {
  if (width < 3) return;
  const int half = width / 2, n = static_cast<int>(v.size());
  const std::vector<float> in = v;
  float buf[64];
  for (int j = 0; j < n; ++j) {
    if (std::isnan(in[j])) continue;
    int c = 0;
    for (int k = std::max(0, j - half); k <= std::min(n - 1, j + half) && c < 64; ++k) {
      if (!std::isnan(in[k])) buf[c++] = in[k];
    }
    std::nth_element(buf, buf + c / 2, buf + c);
    v[j] = buf[c / 2];
  }
}

}  // namespace

BackgroundModel fit_background(const cv::Mat& rect, const SegmentationOptions& options) {
  BackgroundModel m;
  fit_background(rect, options, m);
  return m;
}

void fit_background(const cv::Mat& rect, const SegmentationOptions& options, BackgroundModel& m) {
  CV_Assert(rect.type() == CV_8UC3);
  const int columns = rect.rows, rows = rect.cols;  // transposed layout (grid.hpp)
  const int sj = std::max(1, columns / kTargetSamplesPerSide);
  const int si = std::max(1, rows / kTargetSamplesPerSide);
  std::vector<Sample> samples;
  for (int j = 0; j < columns; j += sj) {
    const uchar* p = rect.ptr<uchar>(j);
    for (int i = 0; i < rows; i += si) {
      Sample s;
      s.x = columns > 1 ? 2.0f * j / (columns - 1) - 1.0f : 0.0f;
      s.z = rows > 1 ? 1.0f - 2.0f * i / (rows - 1) : 0.0f;
      for (int c = 0; c < 3; ++c) s.colour[c] = p[3 * i + c];
      s.label = i < kSeedBand * rows ? 0 : (i > (1.0 - kSeedBand) * rows ? 1 : 2);
      samples.push_back(s);
    }
  }
  Field air, water;
  double threshold = options.min_contrast, noise = 0.0;
  for (int it = 0; it < kFitIterations; ++it) {
    if (!fit_field(samples, 0, it > 0, air) || !fit_field(samples, 1, it > 0, water)) {
      throw NumericalError("no usable air or water background in the frame",
                           "the top and bottom of the window must show background (air above, "
                           "water below the pile); check the camera file's window homography");
    }
    std::vector<float> best;
    best.reserve(samples.size());
    std::vector<std::array<double, 2>> dist(samples.size());
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const auto& s = samples[k];
      dist[k] = {distance(s.colour, air.at(s.x, s.z)), distance(s.colour, water.at(s.x, s.z))};
      if (s.label != 2) best.push_back(static_cast<float>(std::min(dist[k][0], dist[k][1])));
    }
    std::nth_element(best.begin(), best.begin() + best.size() / 2, best.end());
    noise = best[best.size() / 2];
    threshold = std::max(options.min_contrast, options.noise_factor * noise);
    for (std::size_t k = 0; k < samples.size(); ++k) {
      auto& s = samples[k];
      const double da = dist[k][0], dw = dist[k][1];
      if (std::min(da, dw) > threshold) {
        s.label = 2;
      } else {
        s.label = da <= dw ? 0 : 1;
      }
    }
  }
  m.threshold = threshold;
  m.noise_l2 = noise;
  m.air_samples = m.water_samples = m.ice_samples = 0;
  for (const auto& s : samples) {
    (s.label == 0 ? m.air_samples : (s.label == 1 ? m.water_samples : m.ice_samples))++;
  }
  m.air.create(columns, rows, CV_32FC3);
  m.water.create(columns, rows, CV_32FC3);
  m.segment.create(columns, rows, CV_32FC3);
  m.inv_length2.create(columns, rows, CV_32F);
  for (int j = 0; j < columns; ++j) {
    float* a = m.air.ptr<float>(j);
    float* w = m.water.ptr<float>(j);
    float* v = m.segment.ptr<float>(j);
    float* inv = m.inv_length2.ptr<float>(j);
    const float x = columns > 1 ? 2.0f * j / (columns - 1) - 1.0f : 0.0f;
    double qa[3][3], qw[3][3];
    air.along_column(x, qa);
    water.along_column(x, qw);
    for (int i = 0; i < rows; ++i) {
      const double z = rows > 1 ? 1.0 - 2.0 * i / (rows - 1) : 0.0;
      float vv = 0;
      for (int c = 0; c < 3; ++c) {
        const float ca = static_cast<float>(qa[c][0] + z * (qa[c][1] + z * qa[c][2]));
        const float cw = static_cast<float>(qw[c][0] + z * (qw[c][1] + z * qw[c][2]));
        a[3 * i + c] = ca;
        w[3 * i + c] = cw;
        v[3 * i + c] = cw - ca;
        vv += v[3 * i + c] * v[3 * i + c];
      }
      inv[i] = vv > 1e-6f ? 1.0f / vv : 0.0f;
    }
  }
}

void ice_distance(const cv::Mat& rect, const BackgroundModel& m, cv::Mat& out) {
  out.create(rect.rows, rect.cols, CV_32F);
  for (int j = 0; j < rect.rows; ++j) {
    ColumnView col{rect.ptr<uchar>(j), m.air.ptr<float>(j), m.segment.ptr<float>(j),
                   m.inv_length2.ptr<float>(j)};
    float* o = out.ptr<float>(j);
    for (int i = 0; i < rect.cols; ++i) o[i] = col.d(i);
  }
}

void find_edges(const cv::Mat& rect, const BackgroundModel& m, const SegmentationOptions& o,
                ColumnEdges& edges, const cv::Mat& bottom_source,
                const BackgroundModel* bottom_model) {
  const int columns = rect.rows, rows = rect.cols;
  edges.top_row.assign(columns, kNaN);
  edges.bottom_row.assign(columns, kNaN);
  edges.waterline_row.assign(columns, kNaN);
  const float t2 = static_cast<float>(m.threshold * m.threshold);
  const bool separate = !bottom_source.empty() && bottom_model != nullptr;
  const cv::Mat& bsrc = separate ? bottom_source : rect;
  const BackgroundModel& bm = separate ? *bottom_model : m;
  const float bt2 = static_cast<float>(bm.threshold * bm.threshold);
  const int min_run = std::max(1, o.min_run);
  const int max_gap = std::max(0, o.max_gap);
  for (int j = 0; j < columns; ++j) {
    ColumnView col{rect.ptr<uchar>(j), m.air.ptr<float>(j), m.segment.ptr<float>(j),
                   m.inv_length2.ptr<float>(j)};
    int run = 0, top_start = -1;
    for (int i = 0; i < rows; ++i) {
      run = col.d2(i) > t2 ? run + 1 : 0;
      if (run >= min_run) {
        top_start = i - min_run + 1;
        break;
      }
    }
    if (top_start < 0) continue;  // no ice in this column
    ColumnView bcol{bsrc.ptr<uchar>(j), bm.air.ptr<float>(j), bm.segment.ptr<float>(j),
                    bm.inv_length2.ptr<float>(j)};
    int bottom_start = -1, gap = 0;
    for (int i = top_start; i < rows; ++i) {
      if (bcol.d2(i) > bt2) {
        bottom_start = i;
        gap = 0;
      } else if (++gap > max_gap) {
        break;
      }
    }
    if (bottom_start < 0) continue;
    // The first ice run's level: blur across a floe end gives a column next to it a faint
    // shelf of the higher floe (a quarter of its contrast half a column away), which starts the
    // run; the column's own top is where its own ice reaches half the run's level, further in.
    int run_last = top_start;  // last sample of the first ice run
    float run_max2 = col.d2(top_start);
    while (run_last < bottom_start) {
      const float d2 = col.d2(run_last + 1);
      if (!(d2 > t2)) break;
      run_max2 = std::max(run_max2, d2);
      ++run_last;
    }
    const float top =
        refine_edge(col, rows, top_start, -1, std::sqrt(run_max2), run_last - top_start);
    const float bottom = refine_edge(bcol, rows, bottom_start, +1);
    if (!(bottom > top)) continue;
    edges.top_row[j] = top;
    edges.bottom_row[j] = bottom;
    edges.waterline_row[j] =
        find_pile_waterline(col, rows, top_start, bottom_start, static_cast<float>(m.threshold));
  }
  median_filter(edges.top_row, o.median_columns);
  median_filter(edges.bottom_row, o.median_columns);
  median_filter(edges.waterline_row, o.median_columns);
}

std::vector<float> find_waterline(const cv::Mat& rect, const BackgroundModel& m,
                                  const ColumnEdges& edges) {
  const int columns = rect.rows, rows = rect.cols;
  std::vector<float> line(columns, kNaN);
  for (int j = 0; j < columns; ++j) {
    if (!std::isnan(edges.top_row[j])) continue;  // hidden behind the pile
    const uchar* p = rect.ptr<uchar>(j);
    const float* a = m.air.ptr<float>(j);
    const float* v = m.segment.ptr<float>(j);
    const float* inv = m.inv_length2.ptr<float>(j);
    float prev_t = 0.0f;
    for (int i = 0; i < rows; ++i) {
      float t = 0;
      for (int c = 0; c < 3; ++c) t += (p[3 * i + c] - a[3 * i + c]) * v[3 * i + c];
      t *= inv[i];
      if (t >= 0.5f && i > 0) {
        line[j] = static_cast<float>(i - 1) + (0.5f - prev_t) / std::max(t - prev_t, 1e-6f);
        break;
      }
      prev_t = t;
    }
  }
  return line;
}

}  // namespace wavetank::video
