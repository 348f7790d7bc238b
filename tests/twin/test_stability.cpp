// Stiff and extreme: stiffness x1000 with dt auto stays stable; a fixed dt above the limit is
// refused naming the limit; floes spawned coincident or overlapping separate gently; results
// do not depend on floe order or thread count; checkpoint + resume continues bitwise.

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "resume_helpers.hpp"
#include "scene_helpers.hpp"
#include "twin/simulation.hpp"
#include "twin/twin.hpp"

using namespace wavetank::twin;
using namespace wavetank::twin::testing;

TEST(Stability, StiffnessTimesThousandWithAutoDtStaysStable) {
  Scene s = basin(ShapeKind::kSquare, 0.05, 0.006);
  s.floes.collision_time_s.reset();
  s.floes.stiffness_n_per_m = 1.0e3;
  const double dt_soft = Simulation(s).derived().dt_s;
  s.floes.stiffness_n_per_m = 1.0e6;
  Simulation sim(s);
  // The auto step shrinks as 1 / sqrt(k): x1000 stiffness -> dt / 31.6.
  EXPECT_NEAR(dt_soft / sim.derived().dt_s, std::sqrt(1000.0), 1e-6 * std::sqrt(1000.0));
  for (int k = 0; k < 3; ++k) {
    sim.add_floe({0.01 * k, 0, 0.006 * k}, {0.05, 0, -0.05}, Eigen::Quaterniond::Identity());
  }
  sim.compute_forces();
  EXPECT_NO_THROW(while (sim.time_s() < 0.3) sim.step());
  EXPECT_LT(sim.kinetic_energy_j(), 1e-3);
}

TEST(Stability, TooLargeFixedDtIsRefusedWithTheLimit) {
  Scene s = basin(ShapeKind::kSquare, 0.05, 0.006);
  const double limit = Simulation(s).derived().limit.dt_limit_s;
  s.run.dt_s = 1.01 * limit;
  try {
    Simulation sim(s);
    FAIL() << "dt above the limit accepted";
  } catch (const wavetank::InputError& e) {
    EXPECT_EQ(e.field(), "run.dt_s");
    char text[64];
    std::snprintf(text, sizeof text, "%g", limit);
    EXPECT_NE(e.problem().find("stability limit"), std::string::npos) << e.problem();
  }
  s.run.dt_s = 0.99 * limit;
  EXPECT_NO_THROW(Simulation{s});
}

TEST(Stability, CoincidentAndOverlappingSpawnsResolveGently) {
  Scene s = basin(ShapeKind::kSquare, 0.05, 0.006);
  Simulation sim(s);
  const double z = sim.shape().margin_m - sim.derived().equilibrium_draft_m;
  for (int k = 0; k < 3; ++k)
    sim.add_floe({0, 0, z}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  for (int k = 0; k < 4; ++k) {
    sim.add_floe({0.2 + 0.02 * k, 0, z + 0.001 * k}, Eigen::Vector3d::Zero(),
                 Eigen::Quaterniond::Identity());
  }
  sim.compute_forces();
  double fastest = 0;
  EXPECT_NO_THROW(while (sim.time_s() < 5.0) {
    sim.step();
    for (const auto& v : sim.floes().v) fastest = std::max(fastest, v.norm());
  });
  // Overlap cap: the release energy is at most k (0.2 d)^2 per pair -> well under 1 m/s.
  EXPECT_LT(fastest, 1.0);
  EXPECT_LT(sim.last_stats().max_overlap_m, 0.05 * 0.006);  // separated into a resting pile
}

// The step's parallel loops (drift with the rebuild test, pair forces, the fused per-floe pass
// with its dynamic schedule) run on one thread below 1000 floes: this scene has ~1100 in three
// stacked layers between side walls, waves, bottom-layer drag and a feeder row, so every loop,
// a rebuild on movement and one on a changed floe count take the parallel path.
TEST(Stability, StepsAboveTheParallelThresholdAreBitwiseIndependentOfThreadCount) {
  const Scene s = layered_disc_strip();
  constexpr int kSteps = 60;
  auto run = [&](int threads, long& rebuilds, long& contacts, long& stacked) {
    const int previous = omp_get_max_threads();
    omp_set_num_threads(threads);
    Simulation sim(s);
    sim.set_sort_interval_steps(20);  // sorts, each with its rebuild, at steps 0, 20 and 40
    sim.place_initial_cover();
    sim.compute_forces();
    for (int k = 0; k < kSteps; ++k) {
      if (k == 0 || k == kSteps / 2) sim.feed();
      sim.step();
    }
    omp_set_num_threads(previous);
    rebuilds = sim.neighbour_rebuilds();
    contacts = sim.last_stats().contacts;
    stacked = 0;
    for (unsigned char b : sim.floes().has_floe_below) stacked += b;
    EXPECT_GT(sim.floes().size(), 1000u);
    return sim.serialize();  // every floe's state and force, and the tangential history
  };
  long r1 = 0, c1 = 0, s1 = 0, r2 = 0, c2 = 0, s2 = 0;
  const std::string one = run(1, r1, c1, s1);
  const std::string two = run(2, r2, c2, s2);
  EXPECT_TRUE(one == two) << "the 2-thread state differs from the 1-thread state";
  EXPECT_EQ(r1, r2);
  EXPECT_EQ(c1, c2);
  // Not vacuous: the list was rebuilt during the steps (the first list, the feeder rows, the
  // sorts: 4 here; the wave's motion alone no longer forces one, needs_rebuild keeps the list
  // while the floes move together) and the stacked layers have settled onto each other (377 of
  // the ~1100 floes rest on another and as many pairs touch).
  EXPECT_GE(r1, 3);
  EXPECT_GT(c1, 300);
  EXPECT_GT(s1, 300);
}

TEST(Stability, IndependentOfThreadCountAndFloeOrder) {
  Scene s = small_tank();
  SimulationOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const auto a = simulate(s, one);
  const auto b = simulate(s, two);
  // Deterministic reductions: bitwise equal.
  EXPECT_EQ(a["thickness_history"], b["thickness_history"]);
  EXPECT_EQ(a["energy"], b["energy"]);
  // Floe order: the same floes placed in reverse order (a rafting row: chaotic), short run.
  // Summation order changes the last bit and contacts amplify it; over 0.3 s it stays below
  // 1e-9 m (a million times below the floe thickness).
  Scene fwd = basin(ShapeKind::kSquare, 0.05, 0.006);
  fwd.wave.amplitude_m = 0.01;
  fwd.wave.frequency_hz = 1.0;
  for (int k = 0; k < 6; ++k) {
    PlacedFloe p;
    p.x_m = 0.045 * k;
    p.z_m = (k % 2) * 0.006;
    fwd.supply.placed.push_back(p);
  }
  Scene rev = fwd;
  std::reverse(rev.supply.placed.begin(), rev.supply.placed.end());
  Simulation sf(fwd), sr(rev);
  sf.place_initial_cover();
  sr.place_initial_cover();
  sf.compute_forces();
  sr.compute_forces();
  while (sf.time_s() < 0.3) {
    sf.step();
    sr.step();
  }
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR((sf.floes().x[k] - sr.floes().x[5 - k]).norm(), 0.0, 1e-9) << k;
  }
}

TEST(Stability, CheckpointResumeIsBitwise) {
  const ResumedRun r =
      stop_and_resume(small_tank(), {.checkpoint_every_s = 1.0, .stop_after_s = 1.0});
  expect_resumed_equal(
      r, {"/thickness_history", "/profile", "/energy/kinetic_final_j", "/steps", "/contacts"});
}

// A checkpoint resumed at another step is refused naming the file and run.dt_s (the run's end,
// probes and feeder checks count steps: resumed at 0.9 dt it would have run 11 % past its end);
// the same step with a longer run is the documented continuation and is accepted.
TEST(Stability, ACheckpointResumedAtAnotherStepIsRefused) {
  const wavetank::testing::ScratchDir dir;
  const Scene s = small_tank();
  SimulationOptions first;
  first.checkpoint_path = dir.file("run.ckpt");
  first.checkpoint_every_s = 0.5;
  first.stop_after_s = 0.5;
  const nlohmann::json stopped = simulate(s, first);
  SimulationOptions second;
  second.resume_path = first.checkpoint_path;
  Scene finer = s;
  finer.run.dt_s = 0.9 * stopped["dt_s"].get<double>();
  try {
    simulate(finer, second);
    ADD_FAILURE() << "resumed at another step";
  } catch (const wavetank::InputError& e) {
    EXPECT_EQ(e.field(), "run.dt_s");
    EXPECT_EQ(e.file(), first.checkpoint_path);
    EXPECT_NE(std::string(e.what()).find("ms"), std::string::npos) << e.what();
  }
  Scene longer = s;
  longer.run.duration_s = s.run.duration_s + 0.5;
  const nlohmann::json resumed = simulate(longer, second);
  EXPECT_NEAR(resumed["simulated_s"].get<double>(), longer.run.duration_s,
              resumed["dt_s"].get<double>());
}

// A scene built in code with a zero or non-finite step is refused naming run.dt_s (the YAML reader
// already takes only positive ones): a zero step would never reach the end of the run.
TEST(Stability, AStepThatIsNotPositiveIsRefused) {
  for (const double dt : {0.0, -1e-3, std::numeric_limits<double>::quiet_NaN()}) {
    Scene s = basin(ShapeKind::kDisc, 1.0, 0.167);
    s.run.dt_s = dt;
    try {
      Simulation sim(s);
      ADD_FAILURE() << "dt " << dt << " accepted";
    } catch (const wavetank::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("run.dt_s"), std::string::npos) << e.what();
    }
  }
}
