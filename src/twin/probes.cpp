#include "twin/probes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace wavetank::twin {
namespace {
// A zone must be this much thicker than the incoming cover to count as rafted.
constexpr double kZoneFactor = 1.5;
// Fixed-point iterations of (threshold -> x0 -> zone mean): converges in 2-3 in practice.
constexpr int kZoneIterations = 4;
// Floes within this many floe sizes of the barrier form the first zone estimate.
constexpr double kZoneSeedSizes = 3.0;
// static_cast<long>(std::ceil(t)) for |t| < 2^62 without the library call: truncation towards
// zero, plus one where that fell below t (the same integer).
long ceil_to_long(double t) {
  const long c = static_cast<long>(t);
  return c + (static_cast<double>(c) < t ? 1 : 0);
}
}  // namespace

Profile thickness_profile(const Simulation& sim, int points, double x_from, double x_to,
                          double smoothing, int lines) {
  Profile p;
  const auto& x = sim.floes().x;
  const std::size_t n = x.size();
  const double width = sim.scene().domain.width_m;
  // Bin floes by x so each probe point only looks at its neighbours.
  const double rb = sim.shape().bounding_radius_m();
  const double bin = 2.0 * rb;
  const int bins = std::max(1, static_cast<int>((x_to - x_from) / bin) + 1);
  std::vector<std::vector<std::uint32_t>> by_bin(bins);
  for (std::size_t i = 0; i < n; ++i) {
    const int b = static_cast<int>(std::floor((x[i].x() - x_from) / bin));
    if (b >= -1 && b <= bins)
      by_bin[std::clamp(b, 0, bins - 1)].push_back(static_cast<std::uint32_t>(i));
  }
  std::vector<double> raw(points, 0.0);
  const double dx = points > 1 ? (x_to - x_from) / (points - 1) : 0.0;
  for (int k = 0; k < points; ++k) {
    const double xp = x_from + k * dx;
    const int b = std::clamp(static_cast<int>(std::floor((xp - x_from) / bin)), 0, bins - 1);
    double sum = 0.0;
    for (int line = 0; line < lines; ++line) {
      const double yp = width * (line + 0.5) / lines;
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (int nb = std::max(0, b - 1); nb <= std::min(bins - 1, b + 1); ++nb) {
        for (std::uint32_t i : by_bin[nb]) {
          double bottom, top;
          if (sim.vertical_extent(i, xp, yp, bottom, top)) {
            lo = std::min(lo, bottom);
            hi = std::max(hi, top);
          }
        }
      }
      if (hi > lo) sum += hi - lo;
    }
    raw[k] = sum / lines;
  }
  // Running average over the smoothing window.
  const int half = dx > 0 ? static_cast<int>(std::round(0.5 * smoothing / dx)) : 0;
  p.x_m.resize(points);
  p.thickness_m.resize(points);
  for (int k = 0; k < points; ++k) {
    const int a = std::max(0, k - half), e = std::min(points - 1, k + half);
    double s = 0.0;
    for (int j = a; j <= e; ++j) s += raw[j];
    p.x_m[k] = x_from + k * dx;
    p.thickness_m[k] = s / (e - a + 1);
  }
  p.raw_thickness_m = std::move(raw);
  return p;
}

RaftedZone rafted_zone(const Profile& p, double cover, double floe_size, double barrier_gap) {
  RaftedZone z;
  const std::size_t n_all = p.x_m.size();
  if (n_all < 2) return z;
  const double barrier = p.x_m.back();
  z.x0_m = barrier;
  // Points beyond barrier - gap are left out (the orbital gap), but never all of them.
  std::size_t n = n_all;
  while (n > 2 && p.x_m[n - 1] > barrier - barrier_gap) --n;
  const double seed_end = p.x_m[n - 1];
  double ref = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (p.x_m[k] >= seed_end - kZoneSeedSizes * floe_size) {
      ref += p.thickness_m[k];
      ++count;
    }
  }
  ref = count ? ref / count : 0.0;
  if (!(ref > kZoneFactor * cover)) {
    z.thickness_m = ref;
    return z;
  }
  for (int it = 0; it < kZoneIterations; ++it) {
    const double threshold = 0.5 * (ref + cover);
    // Walk upwave from the last point above the threshold within the seed (a dip right at the
    // gap's edge must not end the zone at its first point).
    std::size_t k = n - 1;
    while (k > 0 && p.thickness_m[k] < threshold &&
           p.x_m[k - 1] >= seed_end - kZoneSeedSizes * floe_size) {
      --k;
    }
    while (k > 0 && p.thickness_m[k - 1] >= threshold) --k;
    double x0 = p.x_m[k];
    if (k > 0) {  // interpolate the crossing between k-1 (below) and k (above)
      const double h0 = p.thickness_m[k - 1], h1 = p.thickness_m[k];
      const double f = h1 > h0 ? (threshold - h0) / (h1 - h0) : 0.0;
      x0 = p.x_m[k - 1] + f * (p.x_m[k] - p.x_m[k - 1]);
    }
    double s = 0.0;
    int c = 0;
    for (std::size_t j = k; j < n; ++j) {
      s += p.thickness_m[j];
      ++c;
    }
    z.x0_m = x0;
    ref = c ? s / c : ref;
  }
  z.present = true;
  z.thickness_m = ref;
  return z;
}

double pile_porosity(const Simulation& sim, const Profile& p, double a, double b) {
  // Trapezoid rule of the raw h(x) over [a, b] on the profile's grid, the end segments clipped.
  double area = 0.0;
  for (std::size_t k = 1; k < p.x_m.size(); ++k) {
    const double x0 = p.x_m[k - 1], x1 = p.x_m[k];
    const double lo = std::max(a, x0), hi = std::min(b, x1);
    if (!(hi > lo) || !(x1 > x0)) continue;
    const std::vector<double>& h = p.raw_thickness_m;
    auto h_at = [&](double x) { return h[k - 1] + (h[k] - h[k - 1]) * (x - x0) / (x1 - x0); };
    area += 0.5 * (h_at(lo) + h_at(hi)) * (hi - lo);
  }
  const double zone_volume = area * sim.scene().domain.width_m;
  if (!(zone_volume > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const double half = 0.5 * sim.scene().floes.size_m;
  double inside = 0.0;  // floes' worth of volume inside [a, b]
  for (const Eigen::Vector3d& x : sim.floes().x) {
    const double lo = std::max(a, x.x() - half), hi = std::min(b, x.x() + half);
    if (hi > lo) inside += (hi - lo) / (2.0 * half);
  }
  return 1.0 - inside * sim.derived().mass.volume_m3 / zone_volume;
}

void add_compression(const Simulation& sim, double barrier, double spacing,
                     std::vector<double>& sum_n) {
  const auto& pairs = sim.pairs();
  const auto& force = sim.pair_forces();
  const auto& x = sim.floes().x;
  const long sections = static_cast<long>(sum_n.size());
  // The touching pairs in pair order: the same sum, in the same order, as a loop over all
  // listed pairs skipping the inactive ones.
  for (const std::uint32_t p : sim.touching_pairs()) {
    const double xi = x[pairs[p].i].x(), xj = x[pairs[p].j].x();
    if (xi == xj) continue;
    // The force of the upwave floe on the downwave one (pair_forces acts on j).
    const double fx = xj > xi ? force[p].x() : -force[p].x();
    const double lo = std::min(xi, xj), hi = std::max(xi, xj);
    // Sections with lo < barrier - k spacing <= hi.
    const long k_min = std::max(1L, ceil_to_long((barrier - hi) / spacing));
    const long k_max = std::min(sections, ceil_to_long((barrier - lo) / spacing) - 1);
    for (long k = k_min; k <= k_max; ++k) sum_n[k - 1] += fx;
  }
}

double trend(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  if (n < 3) return std::numeric_limits<double>::quiet_NaN();
  double mt = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mt += t[i];
    my += y[i];
  }
  mt /= n;
  my /= n;
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (t[i] - mt) * (y[i] - my);
    sxx += (t[i] - mt) * (t[i] - mt);
  }
  return sxx > 0 ? sxy / sxx : std::numeric_limits<double>::quiet_NaN();
}

WindowStats window_stats(const std::vector<double>& t, const std::vector<double>& v,
                         double window) {
  WindowStats w;
  if (t.empty()) {
    w.mean = std::numeric_limits<double>::quiet_NaN();
    return w;
  }
  auto in_window = [&](std::size_t i) { return t[i] >= t.back() - window && std::isfinite(v[i]); };
  double sum = 0.0;
  for (std::size_t i = 0; i < t.size() && i < v.size(); ++i) {
    if (!in_window(i)) continue;
    sum += v[i];
    ++w.count;
  }
  if (w.count == 0) {
    w.mean = std::numeric_limits<double>::quiet_NaN();
    return w;
  }
  w.mean = sum / w.count;
  double var = 0.0;
  for (std::size_t i = 0; i < t.size() && i < v.size(); ++i) {
    if (in_window(i)) var += (v[i] - w.mean) * (v[i] - w.mean);
  }
  w.sd = w.count > 1 ? std::sqrt(var / (w.count - 1)) : 0.0;
  return w;
}

Plateau plateau(const std::vector<double>& t, const std::vector<double>& h, double window,
                double tolerance) {
  Plateau p;
  p.window_s = window;
  if (t.empty()) return p;
  std::vector<double> tw, hw;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= t.back() - window) {
      tw.push_back(t[i]);
      hw.push_back(h[i]);
    }
  }
  const WindowStats w = window_stats(t, h, window);
  const double mean = w.mean;
  p.mean_m = mean;
  p.sd_m = w.sd;
  const double slope = trend(tw, hw);
  p.relative_change = mean > 0 && std::isfinite(slope) ? std::fabs(slope * window) / mean : 1.0;
  p.reached = hw.size() >= 3 && p.relative_change < tolerance;
  return p;
}

int ExtensionPlan::extensions() const {
  if (!(window_s > 0.0) || !(max_duration_s > duration_s)) return 0;
  // Relative slack for the sum of windows against a max given as duration + n window.
  const double n = std::floor((max_duration_s - duration_s) / window_s + 1e-9);
  return static_cast<int>(std::min(n, static_cast<double>(kMaxExtensions)));
}

}  // namespace wavetank::twin
