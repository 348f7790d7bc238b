#include "twin/broad_phase.hpp"

#include <algorithm>
#include <cmath>

namespace wavetank::twin {

BroadPhase::BroadPhase(double reach, double skin, double width, bool periodic)
    : reach_(reach), skin_(skin), width_(width), periodic_(periodic) {}

bool BroadPhase::needs_rebuild(const std::vector<Eigen::Vector3d>& x) const {
  if (x.size() != reference_.size()) return true;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (moved_beyond_skin(i, x[i])) return true;
  }
  return false;
}

namespace {

// std::round(t) for the wrapped offsets of periodic sides (|t| < 1.5 but for round-off): the
// same value, zero's sign included, without the libm call; anything else falls back.
double round_offset(double t) {
  if (t >= 0.5) return t < 1.5 ? 1.0 : std::round(t);
  if (t <= -0.5) return t > -1.5 ? -1.0 : std::round(t);
  return std::copysign(0.0, t);
}

}  // namespace

void BroadPhase::rebuild(const std::vector<Eigen::Vector3d>& x) {
  ++rebuilds_;
  const std::size_t n = x.size();
  reference_ = x;
  const double cutoff = reach_ + skin_;
  const double cutoff2 = cutoff * cutoff;
  double x_lo = 0.0, x_hi = 0.0;
  if (n > 0) {
    x_lo = x_hi = x[0].x();
    for (const auto& p : x) {
      x_lo = std::min(x_lo, p.x());
      x_hi = std::max(x_hi, p.x());
    }
  }
  const int nx = std::max(1, static_cast<int>((x_hi - x_lo) / cutoff) + 1);
  const int ny = std::max(1, static_cast<int>(width_ / cutoff));
  const double cell_y = width_ / ny;
  const std::size_t cells = static_cast<std::size_t>(nx) * ny;
  // Counting sort of floes into cells; positions copied in cell order.
  cell_start_.assign(cells + 1, 0);
  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = std::clamp(static_cast<int>((x[i].x() - x_lo) / cutoff), 0, nx - 1);
    double y = x[i].y();
    if (periodic_) y -= width_ * std::floor(y / width_);
    const int cy = std::clamp(static_cast<int>(y / cell_y), 0, ny - 1);
    cell_of_[i] = static_cast<std::uint32_t>(cx * ny + cy);
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::size_t c = 1; c <= cells; ++c) cell_start_[c] += cell_start_[c - 1];
  cell_items_.resize(n);
  cell_x_.resize(n);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t slot = fill_[cell_of_[i]]++;
    cell_items_[slot] = static_cast<std::uint32_t>(i);
    cell_x_[slot] = x[i];
  }
  // Scan cell by cell against the 3 x 3 neighbourhood. Walls: cells beyond the ends are not
  // neighbours; in y the grid wraps when periodic. With fewer than three cells across,
  // several offsets reach the same cell: visit each once.
  found_.clear();
  for (int cx = 0; cx < nx; ++cx) {
    for (int cy = 0; cy < ny; ++cy) {
      const std::uint32_t home = static_cast<std::uint32_t>(cx * ny + cy);
      if (cell_start_[home] == cell_start_[home + 1]) continue;
      std::uint32_t near[9];
      int near_count = 0;
      int seen[3] = {-1, -1, -1};
      int seen_count = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        int ky = cy + dy;
        if (periodic_) {
          ky = ((ky % ny) + ny) % ny;
        } else if (ky < 0 || ky >= ny) {
          continue;
        }
        bool dup = false;
        for (int s = 0; s < seen_count; ++s) dup = dup || seen[s] == ky;
        if (dup) continue;
        seen[seen_count++] = ky;
        for (int dx = -1; dx <= 1; ++dx) {
          const int kx = cx + dx;
          if (kx >= 0 && kx < nx) near[near_count++] = static_cast<std::uint32_t>(kx * ny + ky);
        }
      }
      for (std::uint32_t a = cell_start_[home]; a < cell_start_[home + 1]; ++a) {
        const std::uint32_t i = cell_items_[a];
        const Eigen::Vector3d xi = cell_x_[a];
        for (int k = 0; k < near_count; ++k) {
          const std::uint32_t cell = near[k];
          for (std::uint32_t b = cell_start_[cell]; b < cell_start_[cell + 1]; ++b) {
            const std::uint32_t j = cell_items_[b];
            if (j <= i) continue;
            Eigen::Vector3d d = cell_x_[b] - xi;
            double shift = 0.0;
            if (periodic_) {
              shift = -width_ * round_offset(d.y() / width_);
              d.y() += shift;
            }
            if (d.squaredNorm() < cutoff2) found_.push_back({i, j, shift});
          }
        }
      }
    }
  }
  // Order by (i, j): bucket by i (counting sort), then sort each short bucket by j.
  fill_.assign(n + 1, 0);
  for (const Found& f : found_) ++fill_[f.i + 1];
  for (std::size_t i = 1; i <= n; ++i) fill_[i] += fill_[i - 1];
  scratch_.resize(found_.size());
  for (const Found& f : found_) {
    PairEntry& e = scratch_[fill_[f.i]++];
    e.i = f.i;
    e.j = f.j;
    e.shift_y_m = f.shift_y_m;
    e.spring.setZero();
  }
  for (std::size_t i = 0, begin = 0; i < n; begin = fill_[i], ++i) {
    std::sort(scratch_.begin() + static_cast<std::ptrdiff_t>(begin),
              scratch_.begin() + static_cast<std::ptrdiff_t>(fill_[i]),
              [](const PairEntry& a, const PairEntry& b) { return a.j < b.j; });
  }
  // Carry the tangential history over (both lists sorted).
  std::size_t k = 0;
  for (PairEntry& e : scratch_) {
    while (k < pairs_.size() && (pairs_[k].i < e.i || (pairs_[k].i == e.i && pairs_[k].j < e.j)))
      ++k;
    if (k < pairs_.size() && pairs_[k].i == e.i && pairs_[k].j == e.j) e.spring = pairs_[k].spring;
  }
  pairs_.swap(scratch_);
  // CSR membership, in pair order (deterministic accumulation).
  offsets_.assign(n + 1, 0);
  for (const PairEntry& e : pairs_) {
    ++offsets_[e.i + 1];
    ++offsets_[e.j + 1];
  }
  for (std::size_t i = 1; i <= n; ++i) offsets_[i] += offsets_[i - 1];
  members_.resize(offsets_[n]);
  fill_.assign(offsets_.begin(), offsets_.end() - 1);
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    members_[fill_[pairs_[p].i]++] = static_cast<std::uint32_t>(p);
    members_[fill_[pairs_[p].j]++] = static_cast<std::uint32_t>(p);
  }
}

}  // namespace wavetank::twin
