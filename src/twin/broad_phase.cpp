#include "twin/broad_phase.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

#include "twin/periodic.hpp"

namespace wavetank::twin {

BroadPhase::BroadPhase(double reach, double skin, double width, bool periodic)
    : reach_(reach), skin_(skin), width_(width), periodic_(periodic) {}

namespace {

// Below this many floes a rebuild runs on one thread (as the simulation's passes).
constexpr std::size_t kMinParallelFloes = 1000;

}  // namespace

bool BroadPhase::needs_rebuild(const std::vector<Eigen::Vector3d>& x) const {
  const std::size_t n = x.size();
  if (n != reference_.size()) return true;
  if (n == 0) return false;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Per column of the rebuild's grid: the box [lo, hi] of its floes' displacements.
  const std::size_t cols = static_cast<std::size_t>(columns_);
  column_box_.resize(6 * cols);
  for (std::size_t c = 0; c < cols; ++c) {
    double* box = &column_box_[6 * c];
    box[0] = box[1] = box[2] = kInf;
    box[3] = box[4] = box[5] = -kInf;
  }
  // Floes sorted in space come column by column: a run of floes of one column is boxed in
  // registers and merged into its column's box when the column changes (min and max: the same
  // boxes in any order).
  const double quarter_width = 0.25 * width_;
  std::uint32_t run_column = column_of_[0];
  double run[6] = {kInf, kInf, kInf, -kInf, -kInf, -kInf};
  auto merge_run = [&] {
    double* box = &column_box_[6 * run_column];
    for (int k = 0; k < 3; ++k) {
      box[k] = std::min(box[k], run[k]);
      box[3 + k] = std::max(box[3 + k], run[3 + k]);
    }
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = min_image(x[i] - reference_[i], width_, periodic_);
    if (periodic_ && std::fabs(d.y()) > quarter_width) return true;
    if (column_of_[i] != run_column) {
      merge_run();
      run_column = column_of_[i];
      run[0] = run[1] = run[2] = kInf;
      run[3] = run[4] = run[5] = -kInf;
    }
    for (int k = 0; k < 3; ++k) {
      run[k] = std::min(run[k], d[k]);
      run[3 + k] = std::max(run[3 + k], d[k]);
    }
  }
  merge_run();
  double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
  for (std::size_t c = 0; c < cols; ++c) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], column_box_[6 * c + k]);
      hi[k] = std::max(hi[k], column_box_[6 * c + 3 + k]);
    }
  }
  if (!(std::isfinite(lo[0] + lo[1] + lo[2] + hi[0] + hi[1] + hi[2]))) return true;
  // The largest |d_j - d_i| of two floes in columns a and b (each component at its extreme).
  auto spread = [&](std::size_t a, std::size_t b) {
    const double* p = &column_box_[6 * a];
    const double* q = &column_box_[6 * b];
    double s2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double e = std::max(q[3 + k] - p[k], p[3 + k] - q[k]);
      s2 += e * e;
    }
    return std::sqrt(s2);
  };
  const double global =
      std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                (hi[2] - lo[2]) * (hi[2] - lo[2]));
  const double column_w = reach_ + skin_;
  // Margin on the gaps for the binning's rounding (floes on a column edge): 1 nm.
  constexpr double kGapMargin = 1e-9;
  for (std::size_t a = 0; a < cols; ++a) {
    if (column_box_[6 * a] == kInf) continue;  // an empty column
    for (std::size_t k = 0; a + k < cols; ++k) {
      // Floes k >= 2 columns apart were at least the k - 1 columns between them apart in x.
      const double gap = k < 2 ? 0.0 : (static_cast<double>(k - 1) * column_w - kGapMargin);
      if (gap >= reach_ + global) break;  // no pair this far apart can have come within reach
      const std::size_t b = a + k;
      if (column_box_[6 * b] == kInf) continue;
      const double s = spread(a, b);
      // Same or adjacent columns: an unlisted pair was beyond reach + skin. Further apart: beyond
      // the gap.
      if (k < 2 ? s > skin_ : s > gap - reach_) return true;
    }
  }
  return false;
}

void BroadPhase::rebuild(const std::vector<Eigen::Vector3d>& x) {
  ++rebuilds_;
  const std::size_t n = x.size();
  const bool parallel = n > kMinParallelFloes;
  reference_ = x;
  const double cutoff = reach_ + skin_;
  const double cutoff2 = cutoff * cutoff;
  double x_lo = 0.0, x_hi = 0.0;
  if (n > 0) {
    x_lo = x_hi = x[0].x();
#pragma omp parallel for schedule(static) reduction(min : x_lo) reduction(max : x_hi) if (parallel)
    for (std::size_t i = 0; i < n; ++i) {
      x_lo = std::min(x_lo, x[i].x());
      x_hi = std::max(x_hi, x[i].x());
    }
  }
  const int nx = std::max(1, static_cast<int>((x_hi - x_lo) / cutoff) + 1);
  const int ny = std::max(1, static_cast<int>(width_ / cutoff));
  columns_ = nx;
  const double cell_y = width_ / ny;
  const std::size_t cells = static_cast<std::size_t>(nx) * ny;
  // Counting sort of floes into cells (stable: a cell lists its floes by index); positions
  // copied in cell order.
  cell_of_.resize(n);
  column_of_.resize(n);
#pragma omp parallel for schedule(static) if (parallel)
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = std::clamp(static_cast<int>((x[i].x() - x_lo) / cutoff), 0, nx - 1);
    double y = x[i].y();
    if (periodic_) y -= width_ * std::floor(y / width_);
    const int cy = std::clamp(static_cast<int>(y / cell_y), 0, ny - 1);
    cell_of_[i] = static_cast<std::uint32_t>(cx * ny + cy);
    column_of_[i] = static_cast<std::uint32_t>(cx);
  }
  cell_start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::size_t c = 1; c <= cells; ++c) cell_start_[c] += cell_start_[c - 1];
  cell_items_.resize(n);
  cell_x_.resize(n);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t slot = fill_[cell_of_[i]]++;
    cell_items_[slot] = static_cast<std::uint32_t>(i);
    cell_x_[slot] = x[i];
  }
  // Scan cell by cell against the 3 x 3 neighbourhood, each thread a contiguous range of home
  // cells holding about n / threads floes; then order by (i, j): bucket by i (counting sort
  // with per-thread counts, so each thread scatters its own finds) and sort each short bucket
  // by j. The pairs are unique, so the list is the same whatever the thread count.
  const int most_threads = parallel ? omp_get_max_threads() : 1;
  if (chunks_.size() < static_cast<std::size_t>(most_threads)) chunks_.resize(most_threads);
  thread_counts_.resize(static_cast<std::size_t>(most_threads) * n);
  fill_.assign(n + 1, 0);
#pragma omp parallel num_threads(most_threads) if (parallel)
  {
    const int threads = omp_get_num_threads();
    const int t = omp_get_thread_num();
    auto home_begin = [&](int k) -> std::size_t {
      if (k >= threads) return cells;
      const std::uint32_t slot = static_cast<std::uint32_t>(n * k / threads);
      return static_cast<std::size_t>(
                 std::upper_bound(cell_start_.begin(), cell_start_.end(), slot) -
                 cell_start_.begin()) -
             1;
    };
    std::vector<Found>& found = chunks_[t];
    found.clear();
    for (std::size_t home = home_begin(t), end = home_begin(t + 1); home < end; ++home) {
      scan_cell(static_cast<int>(home) / ny, static_cast<int>(home) % ny, nx, ny, cutoff2, found);
    }
    std::uint32_t* counts = thread_counts_.data() + static_cast<std::size_t>(t) * n;
    std::fill(counts, counts + n, 0u);
    for (const Found& f : found) ++counts[f.i];
#pragma omp barrier
#pragma omp single
    {
      // Bucket i starts at fill_[i]; thread t's finds of floe i follow thread t - 1's.
      std::uint32_t run = 0;
      for (std::size_t i = 0; i < n; ++i) {
        fill_[i] = run;
        for (int k = 0; k < threads; ++k) {
          std::uint32_t& c = thread_counts_[static_cast<std::size_t>(k) * n + i];
          const std::uint32_t here = c;
          c = run;
          run += here;
        }
      }
      fill_[n] = run;
      scratch_.resize(run);
    }
    for (const Found& f : found) {
      PairEntry& e = scratch_[counts[f.i]++];
      e.i = f.i;
      e.j = f.j;
      e.shift_y_m = f.shift_y_m;
    }
#pragma omp barrier
    // Each thread a contiguous range of buckets: sort by j, then carry the tangential history
    // of the pairs still listed over (both lists sorted by (i, j)).
    const std::size_t i_begin = n * t / threads, i_end = n * (t + 1) / threads;
    for (std::size_t i = i_begin; i < i_end; ++i) {
      std::sort(scratch_.begin() + fill_[i], scratch_.begin() + fill_[i + 1],
                [](const PairEntry& x, const PairEntry& y) { return x.j < y.j; });
    }
    auto before = [](const PairEntry& old, const PairEntry& e) {
      return old.i < e.i || (old.i == e.i && old.j < e.j);
    };
    const std::size_t p_begin = fill_[i_begin], p_end = fill_[i_end];
    std::size_t k = p_begin < p_end
                        ? static_cast<std::size_t>(std::lower_bound(pairs_.begin(), pairs_.end(),
                                                                    scratch_[p_begin], before) -
                                                   pairs_.begin())
                        : pairs_.size();
    for (std::size_t q = p_begin; q < p_end; ++q) {
      PairEntry& e = scratch_[q];
      while (k < pairs_.size() && before(pairs_[k], e)) ++k;
      if (k < pairs_.size() && pairs_[k].i == e.i && pairs_[k].j == e.j) {
        e.spring = pairs_[k].spring;
        e.spawned = pairs_[k].spawned;
      } else {
        e.spring.setZero();
        e.spawned = 0;
      }
    }
  }
  pairs_.swap(scratch_);
  fill_pair_floes();
}

void BroadPhase::fill_pair_floes() {
  pair_floes_.resize(pairs_.size());
  for (std::size_t p = 0; p < pairs_.size(); ++p) pair_floes_[p] = {pairs_[p].i, pairs_[p].j};
}

void BroadPhase::renumber(const std::vector<std::uint32_t>& order) {
  std::vector<std::uint32_t> new_of_old(order.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    new_of_old[order[k]] = static_cast<std::uint32_t>(k);
  std::size_t kept = 0;
  for (const PairEntry& e : pairs_) {
    if (!e.has_history()) continue;  // the rebuild lists it afresh
    PairEntry r = e;
    r.i = new_of_old[e.i];
    r.j = new_of_old[e.j];
    if (r.i > r.j) {
      std::swap(r.i, r.j);
      r.spring = -r.spring;
      r.shift_y_m = -r.shift_y_m;
    }
    pairs_[kept++] = r;
  }
  pairs_.resize(kept);
  std::sort(pairs_.begin(), pairs_.end(), [](const PairEntry& a, const PairEntry& b) {
    return a.i < b.i || (a.i == b.i && a.j < b.j);
  });
  fill_pair_floes();
  reference_.clear();
}

void BroadPhase::scan_cell(int cx, int cy, int nx, int ny, double cutoff2,
                           std::vector<Found>& found) const {
  const std::uint32_t home = static_cast<std::uint32_t>(cx * ny + cy);
  const std::uint32_t home_begin = cell_start_[home], home_end = cell_start_[home + 1];
  if (home_begin == home_end) return;
  // Floe b's offset from floe a (the nearest image across a periodic width): the pair's entry
  // if within the cutoff. Ordered (i < j) with the offset of j from i: swapping negates the
  // offset exactly (a - b = -(b - a), round_offset(-t) = -round_offset(t)), so the entry has
  // the same bits as one computed from i.
  auto test = [&](std::uint32_t a, std::uint32_t b, const Eigen::Vector3d& xa) {
    Eigen::Vector3d d = cell_x_[b] - xa;
    double shift = 0.0;
    if (periodic_) {
      shift = -width_ * round_offset(d.y() / width_);
      d.y() += shift;
    }
    if (d.squaredNorm() >= cutoff2) return;
    const std::uint32_t i = cell_items_[a], j = cell_items_[b];
    if (i < j) {
      found.push_back({i, j, shift});
    } else {
      found.push_back({j, i, -shift});
    }
  };
  auto wrap_y = [&](int ky) { return periodic_ ? ((ky % ny) + ny) % ny : ky; };
  if (!periodic_ || ny >= 3) {
    // Half shell: the cells (0, +1), (+1, -1), (+1, 0), (+1, +1) from home; the other four
    // see home in theirs. Distinct cells and no cell pair twice (with 3 or more cells across).
    std::uint32_t near[4];
    int near_count = 0;
    const int offsets[4][2] = {{0, 1}, {1, -1}, {1, 0}, {1, 1}};
    for (const auto& o : offsets) {
      const int kx = cx + o[0], ky = wrap_y(cy + o[1]);
      if (kx < nx && ky >= 0 && ky < ny)
        near[near_count++] = static_cast<std::uint32_t>(kx * ny + ky);
    }
    for (std::uint32_t a = home_begin; a < home_end; ++a) {
      const Eigen::Vector3d xa = cell_x_[a];
      // A cell lists its floes by index: b > a in home is j > i.
      for (std::uint32_t b = a + 1; b < home_end; ++b) test(a, b, xa);
      for (int k = 0; k < near_count; ++k) {
        for (std::uint32_t b = cell_start_[near[k]], e = cell_start_[near[k] + 1]; b < e; ++b) {
          test(a, b, xa);
        }
      }
    }
    return;
  }
  // Fewer than three periodic cells across: several offsets reach the same cell; visit each
  // once and keep the pairs with j > i.
  std::uint32_t near[9];
  int near_count = 0;
  int seen[3] = {-1, -1, -1};
  int seen_count = 0;
  for (int dy = -1; dy <= 1; ++dy) {
    const int ky = wrap_y(cy + dy);
    bool dup = false;
    for (int s = 0; s < seen_count; ++s) dup = dup || seen[s] == ky;
    if (dup) continue;
    seen[seen_count++] = ky;
    for (int dx = -1; dx <= 1; ++dx) {
      const int kx = cx + dx;
      if (kx >= 0 && kx < nx) near[near_count++] = static_cast<std::uint32_t>(kx * ny + ky);
    }
  }
  for (std::uint32_t a = home_begin; a < home_end; ++a) {
    const std::uint32_t i = cell_items_[a];
    const Eigen::Vector3d xa = cell_x_[a];
    for (int k = 0; k < near_count; ++k) {
      for (std::uint32_t b = cell_start_[near[k]], e = cell_start_[near[k] + 1]; b < e; ++b) {
        if (cell_items_[b] > i) test(a, b, xa);
      }
    }
  }
}

}  // namespace wavetank::twin
