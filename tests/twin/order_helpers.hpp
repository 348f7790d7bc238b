#pragma once
// Runs of a floe strip with feeds and sorts, compared floe by floe (by id) or byte by byte
// through a checkpoint: the checks that the spatial sort and the checkpoint carry every per-floe
// state (test_floe_order.cpp, test_held_hydro.cpp).

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <string>
#include <vector>

#include "twin/scene.hpp"
#include "twin/simulation.hpp"

namespace wavetank::twin::testing {

/// Runs `steps` steps (feeding at the first and at the middle one) with a sort every
/// `sort_every` steps.
inline void run_with_feeds(Simulation& sim, int steps, long sort_every) {
  sim.set_sort_interval_steps(sort_every);
  for (int k = 0; k < steps; ++k) {
    if (k == 0 || k == steps / 2) sim.feed();
    sim.step();
  }
}

/// Two runs of the same floes compared by id: floes at another index, and the largest position
/// and velocity differences.
struct ByIdDifference {
  long reordered = 0;
  double dx_m = 0.0, dv_m_per_s = 0.0;
};
inline ByIdDifference difference_by_id(const Simulation& a, const Simulation& b) {
  ByIdDifference d;
  const std::vector<std::size_t> ia = a.index_by_id(), ib = b.index_by_id();
  for (std::size_t id = 0; id < ia.size(); ++id) {
    d.reordered += ia[id] != ib[id];
    d.dx_m = std::max(d.dx_m, (a.floes().x[ia[id]] - b.floes().x[ib[id]]).norm());
    d.dv_m_per_s = std::max(d.dv_m_per_s, (a.floes().v[ia[id]] - b.floes().v[ib[id]]).norm());
  }
  return d;
}

/// On `threads` threads: `s` run 30 steps (a sort every 20), checkpointed, restored into a
/// fresh simulation, and both run 30 steps more; expects the two final states to be the same
/// bytes and returns them, with the floe count and the floes the restored run had at another
/// index than their id.
struct Continued {
  std::string state;
  long floes = 0, moved = 0;
};
inline Continued continued_after_checkpoint(const Scene& s, int threads) {
  const int previous = omp_get_max_threads();
  omp_set_num_threads(threads);
  Simulation whole(s);
  whole.place_initial_cover();
  whole.compute_forces();
  run_with_feeds(whole, 30, 20);
  const std::string checkpoint = whole.serialize();
  Simulation resumed(s);
  resumed.deserialize(checkpoint);
  resumed.set_sort_interval_steps(20);
  EXPECT_EQ(resumed.serialize(), checkpoint);
  Continued c;
  const std::vector<std::size_t> at = resumed.index_by_id();
  c.floes = static_cast<long>(at.size());
  for (std::size_t id = 0; id < at.size(); ++id) c.moved += at[id] != id;
  for (int k = 0; k < 30; ++k) {
    whole.step();
    resumed.step();
  }
  omp_set_num_threads(previous);
  EXPECT_TRUE(whole.serialize() == resumed.serialize()) << threads << " threads";
  c.state = whole.serialize();
  return c;
}

}  // namespace wavetank::twin::testing
