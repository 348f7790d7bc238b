#include "twin/simulation.hpp"

// The floes' order in space (sort_floes, index_by_id) and the threads' ownership of the step's
// loops (owner_count, update_ownership, account_owners): the Simulation's side of
// floe_order.hpp.

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include <omp.h>

#include "twin/floe_order.hpp"
#include "twin/simulation_detail.hpp"

namespace wavetank::twin {
namespace {

// A floe's work in the step's loops (drift, hydrodynamics, gather, walls) in units of one listed
// pair's (distance test, and the narrow phase for the touching ones), for balancing the owners'
// ranges: in threads.sh's field case (cachegrind, one thread, 0.3 s) the per-floe functions take
// 60 % of the instructions and the pair functions 29 %, with 3.3 listed pairs per floe.
constexpr double kFloeWorkInPairs = 7.0;
// Steps between rebalancings of the owners' ranges by their measured speed: 50 steps are 0.1-0.2
// s of loop time, long against the timer (omp_get_wtime, ~30 ns) and the scheduler's slices,
// short against the minutes over which the two cores' speeds drift.
constexpr long kBalanceEverySteps = 50;

}  // namespace

int Simulation::owner_count(long n) {
  return n > detail::kMinParallelItems ? omp_get_max_threads() : 1;
}

void Simulation::update_ownership(int owners, bool force) {
  const std::size_t parts = static_cast<std::size_t>(owners);
  if (owner_s_.size() != parts) {  // a new owner count: equal shares, a fresh window
    owner_shares_.assign(parts, 1.0 / parts);
    owner_work_.assign(parts, 0.0);
    owner_s_.assign(parts, 0.0);
    balance_steps_ = 0;
    force = true;
  }
  if (!force && floe_bounds_.size() == parts + 1) return;
  ownership_ranges(static_cast<long>(floes_.size()), owners, kFloeWorkInPairs, broad_.pairs(),
                   owner_shares_, floe_bounds_, pair_bounds_);
}

void Simulation::account_owners() {
  const int owners = static_cast<int>(floe_bounds_.size()) - 1;
  if (owners < 2 || pair_bounds_.size() != floe_bounds_.size()) return;
  const long n = static_cast<long>(floes_.size());
  for (int c = 0; c < owners; ++c) {
    const long floes = (c + 1 == owners ? n : floe_bounds_[c + 1]) - floe_bounds_[c];
    owner_work_[c] += kFloeWorkInPairs * floes + (pair_bounds_[c + 1] - pair_bounds_[c]);
  }
  if (++balance_steps_ < kBalanceEverySteps) return;
  rebalance_shares(owner_work_, owner_s_, owner_shares_);
  std::fill(owner_work_.begin(), owner_work_.end(), 0.0);
  std::fill(owner_s_.begin(), owner_s_.end(), 0.0);
  balance_steps_ = 0;
  update_ownership(owners, true);
}

void Simulation::sort_floes() {
  const std::size_t n = floes_.size();
  if (spatial_sort_) {
    const double cutoff = 2.0 * shape_.bounding_radius_m() * (1.0 + detail::kSkinFraction);
    spatial_order(floes_.x, cutoff, scene_.domain.width_m,
                  scene_.domain.sides == SideBoundary::kPeriodic, order_);
  } else {
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), 0u);
  }
  // Every per-floe array; the passes' caches and scratch too (sort_now in step_with comes
  // between the drift loop, which fills poses_, omega_ and the half-step velocities in f_prev_ /
  // tau_prev_, and the force pass that reads them). Shorter ones are refilled before use.
  auto carry = [&](auto& v) {
    if (v.size() == n) apply_order(v, order_);
  };
  carry(floes_.x);
  carry(floes_.v);
  carry(floes_.l);
  carry(floes_.q);
  carry(floes_.f);
  carry(floes_.tau);
  carry(floes_.fixed);
  carry(floes_.has_floe_below);
  carry(floes_.in_contact);
  carry(floes_.wall_spawned);
  carry(floes_.id);
  carry(f_prev_);
  carry(tau_prev_);
  carry(inv_m_);
  carry(poses_);
  carry(omega_);
  carry(barrier_fx_);
  carry(held_);
  carry(held_inv_m_);
  broad_.renumber(order_);
  floe_bounds_.clear();
  pair_bounds_.clear();
  cert_rebuild_ = -1;  // the spin sums and the certificates' floes are in the old numbering
}

std::vector<std::size_t> Simulation::index_by_id() const {
  std::vector<std::size_t> index(floes_.size());
  for (std::size_t i = 0; i < floes_.size(); ++i) index[floes_.id[i]] = i;
  return index;
}

}  // namespace wavetank::twin
