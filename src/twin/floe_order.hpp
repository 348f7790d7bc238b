#pragma once
// Floe order for locality (docs/twin.md "Floe order and ownership"): the floes are renumbered
// in space now and then, so that floes near each other sit near each other in the floe arrays
// and a contiguous range of floe indices is a contiguous slab of the domain; each thread then
// owns one such range in every loop of a step (ownership_ranges), and only the pairs that
// straddle a range boundary touch another thread's floes.

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "twin/broad_phase.hpp"

namespace wavetank::twin {

/// The spatial order of floes at `x`: a stable counting sort by the horizontal cell of size
/// `cell_m` (x from the lowest floe, y across `width_m`, wrapped when `periodic`), cells
/// x-major then y. order[k] is the current index of the floe that goes to place k. Stable: the
/// floes of one cell keep their relative order, so sorting a sorted set is the identity.
void spatial_order(const std::vector<Eigen::Vector3d>& x, double cell_m, double width_m,
                   bool periodic, std::vector<std::uint32_t>& order);

/// True when order[k] == k for every k.
bool is_identity(const std::vector<std::uint32_t>& order);

/// v[k] <- v[order[k]] (order from spatial_order; v.size() == order.size()).
template <class T>
void apply_order(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  std::vector<T> moved(v.size());
  const long n = static_cast<long>(v.size());
  for (long k = 0; k < n; ++k) moved[k] = v[order[k]];
  v.swap(moved);
}

/// Contiguous ranges of the floes 0..n-1 for `parts` owners, owner c getting about shares[c] of
/// the work (shares sum to 1; empty: equal shares): owner c has the floes [floe_bounds[c],
/// floe_bounds[c + 1]) and the pairs [pair_bounds[c], pair_bounds[c + 1]) of `pairs` (sorted by
/// their first floe i), those whose first floe it owns. The work of the floes below k is
/// k floe_weight + (pairs whose i is below k). Both bounds get parts + 1 entries from 0 to n
/// (to pairs.size()).
void ownership_ranges(long n, int parts, double floe_weight, const std::vector<PairEntry>& pairs,
                      const std::vector<double>& shares, std::vector<long>& floe_bounds,
                      std::vector<long>& pair_bounds);

/// New work shares of `owners.size()` owners from the work each did and the seconds it took
/// (its own loop time, not the wait at the barrier): each owner's speed work / seconds, the
/// shares made proportional to the speeds, averaged half and half with `shares` (noise of one
/// window damped) and kept within [0.5, 1.5] of an equal share. Unchanged where a time is 0.
void rebalance_shares(const std::vector<double>& work, const std::vector<double>& seconds,
                      std::vector<double>& shares);

}  // namespace wavetank::twin
