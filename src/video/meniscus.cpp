#include "video/meniscus.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/error.hpp"

namespace wavetank::video {
namespace {

// Fewer candidate columns than this cannot tell the line's height.
constexpr std::size_t kMinLineColumns = 5;

}  // namespace

void validate(const MeniscusOptions& o) {
  if (!(o.density_ratio > 0 && o.density_ratio < 1)) {
    throw InputError("", "floes.density_kg_m3",
                     "expected a floe density below the water's (a floating pile)");
  }
  if (!(o.band_m >= 0 && o.margin_m >= 0 && o.line_tolerance_m >= 0))
    throw InputError("", "meniscus", "expected >= 0");
}

int correct_meniscus(std::vector<float>& top, const std::vector<float>& bottom,
                     const std::vector<float>& waterline, const MeniscusOptions& o) {
  auto candidate = [&](std::size_t j) {
    const double zt = top[j], zb = bottom[j], zw = waterline[j];
    return std::isfinite(zt) && std::isfinite(zb) && std::isfinite(zw) && zw > zb && zw < zt &&
           zt - zw < o.band_m;
  };
  // The line's height: the median height of the candidate tops above the waterline (a hidden
  // top is read at the line's top, so the hidden ones agree; tops clearly above it are ice).
  std::vector<float> heights;
  for (std::size_t j = 0; j < top.size(); ++j) {
    if (candidate(j)) heights.push_back(top[j] - waterline[j]);
  }
  if (heights.size() < kMinLineColumns) return 0;
  std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
  const double band = std::min(o.band_m, heights[heights.size() / 2] + o.line_tolerance_m);
  int corrected = 0;
  for (std::size_t j = 0; j < top.size(); ++j) {
    if (!candidate(j)) continue;
    const double zt = top[j], zb = bottom[j], zw = waterline[j];
    if (zt - zw > band) continue;
    const double floating = (zw - zb) / o.density_ratio;
    if ((zt - zb) - floating <= o.margin_m) continue;
    top[j] = static_cast<float>(zb + floating);
    ++corrected;
  }
  return corrected;
}

}  // namespace wavetank::video
