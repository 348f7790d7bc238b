#pragma once
// Broad phase: a cell grid in the horizontal plane (floes form a thin layer, so 2-D bins are
// enough) builds a Verlet list of pairs whose bounding spheres come within a skin; the list is
// kept until some floe has moved more than half the skin. Periodic width is handled with a
// per-pair image shift. Pairs are sorted (i < j, then by j) so results do not depend on the
// thread count, and the per-pair tangential history survives a rebuild.
// A rebuild is linear in the floe count: floes are binned by a counting sort with their
// positions copied in cell order (the neighbour scan reads memory in order whatever the floe
// numbering), the pairs are bucketed by i with a second counting sort and sorted by j within
// a bucket, and every work array is a member reused from one rebuild to the next. Above 1000
// floes binning, scan, bucketing and the history carry run on all threads (the scan over
// ranges of home cells, the bucketing with per-thread counts): the same list bit for bit at
// any thread count.

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <vector>

namespace wavetank::twin {

struct PairEntry {
  std::uint32_t i = 0, j = 0;
  double shift_y_m = 0.0;                            // add to j's y to get the nearest image
  Eigen::Vector3d spring = Eigen::Vector3d::Zero();  // tangential history (friction only)
  /// 1 while the pair feels the spawn allowance (placed overlapping beyond it, not yet within
  /// it since: kOverlapCapFraction in contact_normal.hpp).
  std::uint8_t spawned = 0;
  /// Whether the pair has a state to keep (a tangential history or the spawn allowance).
  bool has_history() const { return spawned != 0 || spring.squaredNorm() > 0.0; }
};

/// The floes of a listed pair (the same order as the pairs): the pair loop's distance test
/// reads these 8 bytes, not the 40 of a PairEntry.
struct PairFloes {
  std::uint32_t i = 0, j = 0;
};

class BroadPhase {
 public:
  /// `reach_m`: centre distance below which two floes may touch (2 x bounding radius);
  /// `skin_m`: extra margin; `width_m` and `periodic` describe the sides.
  BroadPhase(double reach_m, double skin_m, double width_m, bool periodic);

  /// True when the list may miss a pair within reach at the positions `x` (or the floe count
  /// changed). With d_i the displacement of floe i since the last rebuild, an unlisted pair
  /// (i, j) comes within reach only if |d_j - d_i| exceeds the skin (and exceeds the gap
  /// between them at the rebuild less the reach): the test bounds |d_j - d_i| by the boxes of
  /// the displacements of the floes in each column of the rebuild's grid (x bins of width
  /// reach + skin, all of y), pair of columns by pair of columns. Floes moving together (a
  /// wave's orbits) keep the list however far they move; a floe more than a quarter of a
  /// periodic width across (its wrap count would be ambiguous) forces a rebuild.
  bool needs_rebuild(const std::vector<Eigen::Vector3d>& x) const;
  /// Floes in the last rebuild.
  std::size_t listed_floes() const { return reference_.size(); }
  /// Rebuilds the pair list (keeping the history of pairs still listed: spring and spawned).
  void rebuild(const std::vector<Eigen::Vector3d>& x);

  /// The floes were renumbered: new index k is old index order[k] (floe_order.hpp). Keeps the
  /// pairs' history (spring and spawned) under the new numbers (a pair whose numbers swap order
  /// gets its spring negated: it is j's displacement relative to i) and drops the rest of the list,
  /// which must be rebuilt before the next use (listed_floes() is 0 until then).
  void renumber(const std::vector<std::uint32_t>& order);

  std::vector<PairEntry>& pairs() { return pairs_; }
  const std::vector<PairEntry>& pairs() const { return pairs_; }
  /// pair_floes()[p] = {pairs()[p].i, pairs()[p].j}.
  const std::vector<PairFloes>& pair_floes() const { return pair_floes_; }
  long rebuilds() const { return rebuilds_; }

 private:
  double reach_, skin_, width_;
  bool periodic_;
  std::vector<PairEntry> pairs_, scratch_;
  std::vector<PairFloes> pair_floes_;
  std::vector<Eigen::Vector3d> reference_;  // positions at the last rebuild
  std::vector<std::uint32_t> cell_start_, cell_items_, cell_of_, fill_;
  int columns_ = 0;                         // x columns of the last rebuild's grid
  std::vector<std::uint32_t> column_of_;    // per floe: its column at the last rebuild
  mutable std::vector<double> column_box_;  // needs_rebuild's scratch: 6 per column
  std::vector<Eigen::Vector3d> cell_x_;     // positions in cell order
  struct Found {  // a pair in scan order, before the sort by (i, j): 16 bytes, not 40
    std::uint32_t i, j;
    double shift_y_m;
  };
  // The pairs (i < j) of the floes in home cell (cx, cy) with the floes of that cell and of the
  // cells around it (grid of nx x ny cells), appended to `found` in scan order: the home cell
  // against itself and 4 of its 8 neighbours (each pair of cells once), or with fewer than 3
  // periodic cells across (neighbours repeat) against the 3 x 3 cells, keeping j > i.
  void scan_cell(int cx, int cy, int nx, int ny, double cutoff2, std::vector<Found>& found) const;
  void fill_pair_floes();                     // pair_floes_ from pairs_
  std::vector<std::vector<Found>> chunks_;    // per thread: the pairs of its home cells
  std::vector<std::uint32_t> thread_counts_;  // per thread and floe: pairs found, then slots
  long rebuilds_ = 0;
};

}  // namespace wavetank::twin
