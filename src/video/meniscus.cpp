#include "video/meniscus.hpp"

#include <cmath>
#include <cstddef>

#include "core/error.hpp"

namespace wavetank::video {

void validate(const MeniscusOptions& o) {
  if (!(o.density_ratio > 0 && o.density_ratio < 1)) {
    throw InputError("", "floes.density_kg_m3",
                     "expected a floe density below the water's (a floating pile)");
  }
  if (!(o.band_m >= 0 && o.margin_m >= 0)) throw InputError("", "meniscus", "expected >= 0");
}

int correct_meniscus(std::vector<float>& top, const std::vector<float>& bottom,
                     const std::vector<float>& waterline, const MeniscusOptions& o) {
  int corrected = 0;
  for (std::size_t j = 0; j < top.size(); ++j) {
    const double zt = top[j], zb = bottom[j], zw = waterline[j];
    if (!std::isfinite(zt) || !std::isfinite(zb) || !std::isfinite(zw)) continue;
    if (!(zw > zb && zw < zt) || zt - zw >= o.band_m) continue;
    const double floating = (zw - zb) / o.density_ratio;
    if ((zt - zb) - floating <= o.margin_m) continue;
    top[j] = static_cast<float>(zb + floating);
    ++corrected;
  }
  return corrected;
}

}  // namespace wavetank::video
