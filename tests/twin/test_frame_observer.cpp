// The twin's frame observer (SimulationOptions::on_frame, used by `wavetank synth run`): frames
// arrive at their times with the state of the simulation there, and observing changes nothing.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "scene_helpers.hpp"
#include "twin/simulation.hpp"
#include "twin/twin.hpp"

namespace wavetank::twin {
namespace {

Scene wavy_pair() {
  Scene s = testing::basin(ShapeKind::kSquare, 0.05, 0.006);
  s.wave.amplitude_m = 0.01;
  s.wave.frequency_hz = 1.0;
  for (int k = 0; k < 2; ++k) {
    PlacedFloe p;
    p.x_m = 0.06 * k;
    p.z_m = 0.0;
    s.supply.placed.push_back(p);
  }
  s.run.duration_s = 1.0;
  return s;
}

struct Seen {
  double frame_t, time;
  double ramp;
  std::vector<Eigen::Vector3d> x;
};

TEST(FrameObserver, FramesAtTheirTimesWithTheSimulationsState) {
  const Scene s = wavy_pair();
  std::vector<Seen> seen;
  SimulationOptions o;
  o.frame_every_s = 0.1;
  o.frame_from_s = 0.25;
  o.on_frame = [&](double frame_t, const FrameState& f) {
    EXPECT_EQ(f.x.size(), f.q.size());
    EXPECT_DOUBLE_EQ(f.size_m, 0.05);
    EXPECT_DOUBLE_EQ(f.thickness_m, 0.006);
    seen.push_back({frame_t, f.time_s, f.wave_ramp, {f.x.begin(), f.x.end()}});
  };
  const auto observed = simulate(s, o);
  const auto plain = simulate(s, SimulationOptions{});
  // Observing does not change the run (bitwise).
  EXPECT_EQ(observed["thickness_history"], plain["thickness_history"]);
  EXPECT_EQ(observed["energy"], plain["energy"]);

  // Frames 0.25, 0.35, ..., 0.95: eight of them, each the first state within half a step.
  ASSERT_EQ(seen.size(), 8u);
  const double dt = observed["dt_s"];
  Simulation sim(s);
  sim.place_initial_cover();
  sim.compute_forces();
  const WaveField wave(s.wave, s.domain.water_depth_m, s.run.gravity_m_per_s2);
  for (std::size_t k = 0; k < seen.size(); ++k) {
    EXPECT_NEAR(seen[k].frame_t, 0.25 + 0.1 * k, 1e-12);
    EXPECT_LE(std::fabs(seen[k].time - seen[k].frame_t), 0.5 * dt + 1e-12);
    // An independent drive of the same simulation to the same step gives the same floes.
    while (sim.time_s() < seen[k].frame_t - 0.5 * dt) sim.step();
    EXPECT_DOUBLE_EQ(sim.time_s(), seen[k].time);
    ASSERT_EQ(sim.floes().size(), seen[k].x.size());
    for (std::size_t i = 0; i < seen[k].x.size(); ++i) EXPECT_EQ(sim.floes().x[i], seen[k].x[i]);
    EXPECT_DOUBLE_EQ(seen[k].ramp, wave.ramp(seen[k].time));
  }
}

TEST(FrameObserver, NeedsAPositiveInterval) {
  SimulationOptions o;
  o.on_frame = [](double, const FrameState&) {};
  EXPECT_THROW(simulate(wavy_pair(), o), InputError);
}

}  // namespace
}  // namespace wavetank::twin
