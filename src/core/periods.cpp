#include "core/periods.hpp"

namespace wavetank {

std::vector<std::pair<std::size_t, std::size_t>> whole_periods(const std::vector<double>& t,
                                                               double frequency_hz) {
  std::vector<std::pair<std::size_t, std::size_t>> windows;
  if (!(frequency_hz > 0) || t.empty()) return windows;
  const double dt = t.size() > 1 ? (t.back() - t.front()) / (t.size() - 1) : 1.0;
  const double period = 1.0 / frequency_hz;
  const double start = t.front() - 0.5 * dt;
  std::size_t i = 0;
  for (int k = 0;; ++k) {
    const double end = start + (k + 1) * period;
    if (end > t.back() + 0.5 * dt + 1e-9) break;
    const std::size_t first = i;
    while (i < t.size() && t[i] < end) ++i;
    if (i > first) windows.emplace_back(first, i);
  }
  return windows;
}

std::pair<std::size_t, std::size_t> profile_samples(const std::vector<double>& t,
                                                    double frequency_hz) {
  const auto windows = whole_periods(t, frequency_hz);
  if (windows.empty()) return {0, t.size()};
  return {windows[first_profile_period(windows.size())].first, windows.back().second};
}

}  // namespace wavetank
