// The tank presets' numerics (docs/twin.md "Tank scenes and fidelity"): apply_tank_numerics
// gives a scene the numerics of a preset and leaves its strip, supply and duration alone, so
// the study's "default strip at full numerics" row differs from the default in numerics only.

#include <gtest/gtest.h>

#include <cmath>

#include "core/run_file.hpp"
#include "twin/scene.hpp"

namespace {

using wavetank::RunSpec;
using wavetank::twin::apply_tank_numerics;
using wavetank::twin::Fidelity;
using wavetank::twin::Scene;
using wavetank::twin::scene_from_run;

RunSpec run5() {
  RunSpec run;
  run.id = "run5";
  run.path = "run5/run.yaml";
  run.water_depth_m = 0.515;
  run.nominal_frequency_hz = 0.86;
  run.barrier_x_m = 15.0;
  return run;
}

TEST(TankPresets, FullNumericsOnTheDefaultStripChangeOnlyTheNumerics) {
  const Scene def = scene_from_run(run5(), 0.0264, 0.86, Fidelity::kDefault);
  const Scene full = scene_from_run(run5(), 0.0264, 0.86, Fidelity::kFull);
  Scene fine = def;
  apply_tank_numerics(fine, Fidelity::kFull);
  // The numerics are the full preset's ...
  EXPECT_EQ(fine.floes.collision_time_s, full.floes.collision_time_s);
  EXPECT_EQ(fine.hydro.quadrature, full.hydro.quadrature);
  EXPECT_EQ(fine.run.dt_safety, full.run.dt_safety);
  EXPECT_FALSE(fine.run.dt_s.has_value());
  EXPECT_EQ(fine.probes.points, full.probes.points);
  // ... and they differ from the default's (else the row would measure nothing).
  EXPECT_NE(fine.floes.collision_time_s, def.floes.collision_time_s);
  EXPECT_NE(fine.hydro.quadrature, def.hydro.quadrature);
  EXPECT_NE(fine.run.dt_safety, def.run.dt_safety);
  // Strip, supply, wave and duration stay the default's.
  EXPECT_EQ(fine.domain.x_min_m, def.domain.x_min_m);
  EXPECT_EQ(fine.domain.width_m, def.domain.width_m);
  EXPECT_EQ(fine.run.duration_s, def.run.duration_s);
  EXPECT_EQ(fine.supply.initial_concentration, def.supply.initial_concentration);
  EXPECT_EQ(fine.supply.feeder_concentration, def.supply.feeder_concentration);
  EXPECT_EQ(fine.wave.amplitude_m, def.wave.amplitude_m);
  EXPECT_EQ(fine.probes.interval_s, def.probes.interval_s);
  // And scene_from_run's own presets are what apply_tank_numerics sets.
  Scene again = full;
  apply_tank_numerics(again, Fidelity::kFull);
  EXPECT_EQ(again.floes.collision_time_s, full.floes.collision_time_s);
  EXPECT_EQ(again.probes.points, full.probes.points);
}

// Every preset may run on to its plateau, to twice its duration (docs/twin.md "Runs to the
// plateau"), and the full numerics on the default strip keep the default's maximum.
TEST(TankPresets, RunsMayGoOnToTwiceTheirDuration) {
  for (const Fidelity f : {Fidelity::kLow, Fidelity::kDefault, Fidelity::kFull}) {
    const Scene s = scene_from_run(run5(), 0.0264, 0.86, f);
    ASSERT_TRUE(s.run.max_duration_s.has_value());
    EXPECT_DOUBLE_EQ(*s.run.max_duration_s, 2.0 * s.run.duration_s);
  }
  Scene fine = scene_from_run(run5(), 0.0264, 0.86, Fidelity::kDefault);
  const double max = fine.run.max_duration_s.value();
  apply_tank_numerics(fine, Fidelity::kFull);
  EXPECT_EQ(fine.run.max_duration_s.value(), max);
}

TEST(TankPresets, ClosedCoverPresetsSeedThePoseAndDriftInKeepsItsJitter) {
  // At C = 1 on the exact grid the in-plane jitter has no room; low and default seed the pose
  // instead: heave offsets and tilts lifting an edge by up to 2 % of the 6 mm thickness
  // (docs/twin.md "Seed ensembles of the tank presets").
  for (const Fidelity f : {Fidelity::kLow, Fidelity::kDefault}) {
    const Scene s = scene_from_run(run5(), 0.0264, 0.86, f);
    ASSERT_EQ(s.supply.initial_concentration, 1.0);
    EXPECT_DOUBLE_EQ(s.supply.heave_jitter_m, 0.02 * 0.006);
    EXPECT_DOUBLE_EQ(0.5 * 0.05 * std::sin(s.supply.tilt_jitter_rad), 0.02 * 0.006);
    EXPECT_EQ(s.supply.initial_layers, 1);
  }
  // Full fidelity's drift-in cover (C0 = 0.8) has room for the seeded position jitter.
  const Scene full = scene_from_run(run5(), 0.0264, 0.86, Fidelity::kFull);
  EXPECT_LT(full.supply.initial_concentration, 1.0);
  EXPECT_GT(full.supply.position_jitter, 0.0);
  EXPECT_EQ(full.supply.heave_jitter_m, 0.0);
  EXPECT_EQ(full.supply.tilt_jitter_rad, 0.0);
}

}  // namespace
