#include "twin/floe_order.hpp"

#include <algorithm>
#include <cmath>

namespace wavetank::twin {

void spatial_order(const std::vector<Eigen::Vector3d>& x, double cell_m, double width_m,
                   bool periodic, std::vector<std::uint32_t>& order) {
  const std::size_t n = x.size();
  order.resize(n);
  if (n == 0) return;
  double x_lo = x[0].x(), x_hi = x[0].x();
  for (const Eigen::Vector3d& p : x) {
    x_lo = std::min(x_lo, p.x());
    x_hi = std::max(x_hi, p.x());
  }
  const int nx = std::max(1, static_cast<int>((x_hi - x_lo) / cell_m) + 1);
  const int ny = std::max(1, static_cast<int>(width_m / cell_m));
  const double cell_y = width_m / ny;
  std::vector<std::uint32_t> cell_of(n);
  std::vector<std::uint32_t> start(static_cast<std::size_t>(nx) * ny + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = std::clamp(static_cast<int>((x[i].x() - x_lo) / cell_m), 0, nx - 1);
    double y = x[i].y();
    if (periodic) y -= width_m * std::floor(y / width_m);
    const int cy = std::clamp(static_cast<int>(y / cell_y), 0, ny - 1);
    cell_of[i] = static_cast<std::uint32_t>(cx * ny + cy);
    ++start[cell_of[i] + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  for (std::size_t i = 0; i < n; ++i) order[start[cell_of[i]]++] = static_cast<std::uint32_t>(i);
}

bool is_identity(const std::vector<std::uint32_t>& order) {
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (order[k] != k) return false;
  }
  return true;
}

void ownership_ranges(long n, int parts, double floe_weight, const std::vector<PairEntry>& pairs,
                      const std::vector<double>& shares, std::vector<long>& floe_bounds,
                      std::vector<long>& pair_bounds) {
  parts = std::max(1, parts);
  floe_bounds.assign(parts + 1, 0);
  pair_bounds.assign(parts + 1, 0);
  // Pairs whose first floe is below k (the list is sorted by i).
  auto pairs_below = [&](long k) {
    return static_cast<long>(std::lower_bound(pairs.begin(), pairs.end(), k,
                                              [](const PairEntry& e, long floe) {
                                                return static_cast<long>(e.i) < floe;
                                              }) -
                             pairs.begin());
  };
  auto work_below = [&](long k) { return k * floe_weight + static_cast<double>(pairs_below(k)); };
  const double total = work_below(n);
  const bool given = shares.size() == static_cast<std::size_t>(parts);
  double below = 0.0;  // the shares of owners 0..c-1
  for (int c = 1; c < parts; ++c) {
    below += given ? shares[c - 1] : 1.0 / parts;
    // The lowest k at or after the previous bound with work_below(k) >= that part of the total.
    const double target = total * below;
    long lo = floe_bounds[c - 1], hi = n;
    while (lo < hi) {
      const long mid = lo + (hi - lo) / 2;
      if (work_below(mid) < target) {
        lo = mid + 1;
      } else {
        hi = mid;
      }
    }
    floe_bounds[c] = lo;
    pair_bounds[c] = pairs_below(lo);
  }
  floe_bounds[parts] = n;
  pair_bounds[parts] = static_cast<long>(pairs.size());
}

void rebalance_shares(const std::vector<double>& work, const std::vector<double>& seconds,
                      std::vector<double>& shares) {
  const std::size_t parts = work.size();
  if (parts < 2 || seconds.size() != parts) return;
  for (std::size_t c = 0; c < parts; ++c) {
    if (!(seconds[c] > 0.0) || !(work[c] > 0.0)) return;
  }
  if (shares.size() != parts) shares.assign(parts, 1.0 / parts);
  double speed_sum = 0.0;
  for (std::size_t c = 0; c < parts; ++c) speed_sum += work[c] / seconds[c];
  const double equal = 1.0 / parts;
  double sum = 0.0;
  for (std::size_t c = 0; c < parts; ++c) {
    const double measured = work[c] / seconds[c] / speed_sum;
    shares[c] = std::clamp(0.5 * shares[c] + 0.5 * measured, 0.5 * equal, 1.5 * equal);
    sum += shares[c];
  }
  for (double& s : shares) s /= sum;
}

}  // namespace wavetank::twin
