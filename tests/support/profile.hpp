#pragma once
// Profiles as the JSON outputs hold them ({x_m: [...], thickness_m: [...]}, null = no ice).

#include <cmath>
#include <nlohmann/json.hpp>

namespace wavetank::testing {

/// Linear interpolation of a profile with nulls (NaN where a neighbour is null or outside).
inline double profile_at(const nlohmann::json& xs, const nlohmann::json& hs, double x) {
  for (std::size_t i = 1; i < xs.size(); ++i) {
    if (xs[i].get<double>() >= x) {
      if (hs[i - 1].is_null() || hs[i].is_null() || xs[i - 1].get<double>() > x) return NAN;
      const double x0 = xs[i - 1], x1 = xs[i], h0 = hs[i - 1], h1 = hs[i];
      return h0 + (h1 - h0) * (x - x0) / (x1 - x0);
    }
  }
  return NAN;
}

}  // namespace wavetank::testing
