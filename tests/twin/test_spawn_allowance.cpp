// The contact law is the paper's linear spring at every overlap: a floe loaded beyond the old
// penalty cap (k x 0.2 d) rests at its static overlap instead of passing through the floe or the
// wall below it. Only floes placed overlapping beyond 0.2 d (spawned: by hand, or the feeder's
// rows at the water's orbital excursion into the upwave wall) feel 0.2 d until they are within
// it, and that state survives a checkpoint.
#include <gtest/gtest.h>

#include <cmath>

#include "scene_helpers.hpp"
#include "twin/contact_normal.hpp"
#include "twin/simulation.hpp"

using namespace wavetank::twin;
using namespace wavetank::twin::testing;

namespace {

constexpr double kSize = 1.0, kThick = 0.167, kStiffness = 1.67e5;

// A field floe (1 m x 0.167 m disc, Table 4's stiffness) in air: no water, no wave.
Scene dry_field_basin() {
  Scene s = basin(ShapeKind::kDisc, kSize, kThick);
  dry(s);
  s.floes.collision_time_s.reset();
  s.floes.stiffness_n_per_m = kStiffness;
  return s;
}

double weight_n(const Simulation& sim) { return sim.derived().mass.mass_kg * 9.81; }

}  // namespace

// B lies face to face on fixed A, pressed down by its weight and a load of three times the old
// cap's force. The linear law holds it at overlap (W + F) / k, 64 % of d; the capped law felt
// at most 0.2 d, so B sank through A.
TEST(SpawnAllowance, ALoadBeyondTheOldCapRestsAtTheLinearOverlap) {
  Simulation sim(dry_field_basin());
  const double load = 3.0 * kStiffness * kOverlapCapFraction * kThick;
  sim.add_floe({0, 0, 0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), true);
  sim.add_floe({0, 0, kThick}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  sim.set_body_force_n({0, 0, -load});
  sim.compute_forces();
  while (sim.time_s() < 3.0) sim.step();
  const double expected = (weight_n(sim) + load) / kStiffness;
  ASSERT_GT(expected, 0.6 * kThick);
  EXPECT_NEAR(kThick - sim.floes().x[1].z(), expected, 0.01 * expected);
  EXPECT_NEAR(sim.last_stats().max_overlap_m, expected, 0.01 * expected);
  EXPECT_LT(sim.floes().v[1].norm(), 1e-3);
}

// The same load against a wall: a floe pushed into the barrier rests at its static overlap.
TEST(SpawnAllowance, ALoadBeyondTheOldCapAgainstAWallRestsAtTheLinearOverlap) {
  Scene s = dry_field_basin();
  Simulation sim(s);
  const double load = 3.0 * kStiffness * kOverlapCapFraction * kThick;
  const double x0 = s.domain.barrier_x_m - 0.5 * kSize;  // rim on the barrier
  sim.add_floe({x0, 0, 0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  sim.set_body_force_n({load, 0, weight_n(sim)});  // weight cancelled: the floe hangs in air
  sim.compute_forces();
  while (sim.time_s() < 3.0) sim.step();
  const double expected = load / kStiffness;
  EXPECT_NEAR(sim.floes().x[0].x() - x0, expected, 0.01 * expected);
  EXPECT_NEAR(sim.last_stats().max_wall_overlap_m, expected, 0.01 * expected);
  EXPECT_EQ(sim.last_stats().max_overlap_m, 0.0);  // no pair
  EXPECT_LT(sim.floes().v[0].norm(), 1e-3);
}

// Spawned 60 % of d into the barrier at rest: the floe feels the allowance, 0.2 d, until it is
// within it (the same state restored from a checkpoint is no spawn: it feels all 0.6 d), and
// leaves with at most the allowance's work.
TEST(SpawnAllowance, AFloeSpawnedIntoAWallFeelsTheAllowanceUntilItIsOut) {
  const Scene s = dry_field_basin();
  Simulation sim(s);
  const double touching_x = s.domain.barrier_x_m - 0.5 * kSize;
  const double depth = 0.6 * kThick, cap = kOverlapCapFraction * kThick;
  sim.add_floe({touching_x + depth, 0, 0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  sim.set_body_force_n({0, 0, weight_n(sim)});  // weight cancelled: the floe hangs in air
  const std::string placed = sim.serialize();
  sim.compute_forces();
  EXPECT_EQ(sim.floes().wall_spawned[0], 1);
  EXPECT_NEAR(sim.floes().f[0].x(), -kStiffness * cap, 1e-9 * kStiffness * cap);
  EXPECT_EQ(sim.last_stats().max_wall_overlap_m, 0.0);  // a placement, not a load: not reported
  Simulation restored(s);
  restored.set_body_force_n({0, 0, weight_n(restored)});
  restored.deserialize(placed);
  restored.compute_forces();
  EXPECT_EQ(restored.floes().wall_spawned[0], 0);
  EXPECT_NEAR(restored.floes().f[0].x(), -kStiffness * depth, 1e-9 * kStiffness * depth);
  EXPECT_NEAR(restored.last_stats().max_wall_overlap_m, depth, 1e-9 * depth);
  double fastest = 0.0;
  while (sim.time_s() < 1.0) {
    sim.step();
    fastest = std::max(fastest, sim.floes().v[0].norm());
  }
  EXPECT_EQ(sim.floes().wall_spawned[0], 0);
  EXPECT_LT(sim.floes().x[0].x(), touching_x);  // out of the wall
  // The allowance's work k cap (depth - cap) + k cap^2 / 2, undamped, bounds the speed.
  const double work = kStiffness * cap * (depth - cap) + 0.5 * kStiffness * cap * cap;
  EXPECT_LT(fastest, std::sqrt(2.0 * work / sim.derived().mass.mass_kg));
}

// A pair spawned overlapping: it feels the allowance, the same state restored from a checkpoint
// (no spawn) feels its whole overlap, and a run resumed while the spawned pair is still
// separating continues bit for bit (the allowance is part of the checkpoint).
TEST(SpawnAllowance, ASpawnedPairsAllowanceSurvivesACheckpoint) {
  auto hang = [](Simulation& sim) { sim.set_body_force_n({0, 0, weight_n(sim)}); };
  const Scene s = dry_field_basin();
  Simulation a(s), restored(s), b(s);
  hang(a);
  hang(restored);
  hang(b);
  a.add_floe({0, 0, 0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  a.add_floe({0.1, 0, 0.5 * kThick}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  const std::string placed = a.serialize();
  a.compute_forces();
  restored.deserialize(placed);
  restored.compute_forces();
  const double cap = kOverlapCapFraction * kThick;
  EXPECT_NEAR(a.floes().f[1].z(), kStiffness * cap, 1e-6 * kStiffness * cap);
  EXPECT_NEAR(restored.floes().f[1].z(), kStiffness * 0.5 * kThick, 1e-6 * kStiffness * kThick);
  for (int k = 0; k < 3; ++k) a.step();
  ASSERT_EQ(a.last_stats().contacts, 1);
  ASSERT_GT(a.last_stats().max_overlap_m, cap);
  b.deserialize(a.serialize());
  for (int k = 0; k < 200; ++k) {
    a.step();
    b.step();
  }
  EXPECT_LT(a.last_stats().max_overlap_m, cap);  // the pair came within the allowance
  EXPECT_TRUE(a.serialize() == b.serialize());
}
