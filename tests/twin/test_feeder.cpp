// The near feeder (supply.feeder.follow: pile) and the dry-floe skip of the hydrodynamic
// quadrature (docs/twin.md, docs/scenes.md).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>

#include <unistd.h>

#include "core/error.hpp"
#include "scene_helpers.hpp"
#include "support/cli.hpp"
#include "twin/buoyancy.hpp"
#include "twin/feeder.hpp"
#include "twin/simulation.hpp"
#include "twin/twin.hpp"

namespace wavetank::twin {
namespace {

// A field-like stream: 1 m discs in a 40 m deep-water wave (H 3 m: surface Stokes drift
// 0.44 m/s, a lone disc drifts at ~0.3 m/s), C0 = 0.64 so the row spacing 1.25 m divides the 2.5 m
// width (2 floes a row, no rounding of the row). The barrier is far: within the run no floe reaches
// it, so every floe is in the free stream and no zone forms (the line stays at barrier - gap).
Scene stream_scene() {
  Scene s;
  s.name = "stream";
  s.source = "stream.scene.yaml";
  s.fidelity = Fidelity::kFull;
  s.domain.x_min_m = 0.0;
  s.domain.barrier_x_m = 400.0;
  s.domain.width_m = 2.5;
  s.domain.water_depth_m = std::numeric_limits<double>::infinity();
  s.wave.amplitude_m = 1.5;
  s.wave.frequency_hz =
      std::sqrt(9.81 * 2.0 * 3.14159265358979323846 / 40.0) / (2.0 * 3.14159265358979323846);
  s.floes.shape = ShapeKind::kDisc;
  s.floes.size_m = 1.0;
  s.floes.thickness_m = 0.167;
  s.floes.collision_time_s = 0.2;  // soft: a long step; the stream hardly touches
  s.supply.feeder = true;
  s.supply.feeder_concentration = 0.64;
  s.supply.feeder_x_m = 1.0;
  s.supply.feeder_follow = FeederFollow::kPile;
  s.supply.feeder_gap_m = 300.0;
  s.hydro.quadrature = 1;
  s.run.duration_s = 0.0;  // set by the test: clock start + the fed time
  s.run.dt_safety = 0.4;
  s.probes.points = 50;
  s.probes.interval_s = 5.0;
  return s;
}

// The fed cover enters at C0: over a run the floes fed equal C0 V W / size^2 x time, with V
// the speed of the cover at the line, measured from the floes' own motion (the mean-position
// velocity, orbital excursion removed, of every floe within 5 rows of the line, averaged over
// the run), not from the feeder's row count.
// DISABLED (open, issue 7): green on the feeder branch (fed / requested 0.99), 0.95 after the
// exact disc narrow phase was merged. "The cover speed" is not defined to 4 % here: freshly fed
// floes start at the Stokes drift (0.44 m/s) and relax towards a lone floe's 0.3 m/s, so the
// mean speed depends on how many rows are averaged (1 row: 0.327 m/s -> 1.07; 2 rows: 0.329 ->
// 1.06; 5 rows: 0.368 -> 0.95, measured on main). Needs a definition of V that the feeder's
// rule (a row whenever the newest row is one spacing past the line) and the theory share.
TEST(NearFeeder, DISABLED_FluxIsTheRequestedConcentrationAtTheCoverSpeed) {
  Scene s = stream_scene();
  s.run.duration_s = 1e6;
  Simulation sim(s);
  const double period = sim.wave().period_s();
  const double dt = sim.derived().dt_s;
  const long feed_every = std::lround(period / kFeedChecksPerPeriod / dt);
  sim.start_clock(3 * period);
  sim.compute_forces();
  const double line = sim.feed_line_x_m(), spacing = 1.25;
  auto mean_x = [&](std::size_t i) {
    const double x = sim.floes().x[i].x();
    return x - sim.wave().surface_displacement_x_m(x, sim.time_s());
  };
  std::vector<double> previous;
  double speed_sum = 0.0, speed_time = 0.0;
  auto run_for = [&](double seconds, bool measure) {
    const double end = sim.time_s() + seconds;
    double t_previous = sim.time_s();
    while (sim.time_s() < end - 0.5 * dt) {
      if (sim.steps() % feed_every == 0) {
        if (measure && !previous.empty()) {
          double sum = 0.0;
          long count = 0;
          for (std::size_t i = 0; i < previous.size(); ++i) {
            if (previous[i] > line + 5.0 * spacing) continue;
            sum += mean_x(i) - previous[i];
            ++count;
          }
          const double elapsed = sim.time_s() - t_previous;
          if (count > 0) {
            speed_sum += sum / count;
            speed_time += elapsed;
          }
        }
        previous.resize(sim.floes().size());
        for (std::size_t i = 0; i < previous.size(); ++i) previous[i] = mean_x(i);
        t_previous = sim.time_s();
        sim.feed();
      }
      sim.step();
    }
  };
  run_for(4 * period, false);  // a few rows in, their collisions under way
  const long rows1 = sim.feeder_rows();
  const double t1 = sim.time_s();
  run_for(150.0, true);
  const long rows2 = sim.feeder_rows();
  const double v = speed_sum / speed_time;
  ASSERT_GT(v, 0.2);  // the 1 m discs drift at ~0.3-0.4 m/s in this wave
  const double fed = 2.0 * static_cast<double>(rows2 - rows1);  // 2 floes a row
  const double requested = 0.64 * v * 2.5 / (1.0 * 1.0) * (sim.time_s() - t1);
  ASSERT_GT(requested, 60.0);
  // One row (2 floes) of ~35 is the quantisation at each end (3 %).
  EXPECT_NEAR(fed / requested, 1.0, 0.04)
      << "fed " << fed << " requested " << requested << " at the cover speed " << v << " m/s";
  RecordProperty("fed_over_requested", std::to_string(fed / requested));
  RecordProperty("cover_speed_m_per_s", std::to_string(v));
  EXPECT_EQ(sim.feed_line_x_m(), 100.0);
}

// When the zone's front advances, the line jumps upwave and the stretch between the last row
// and the new line is filled at once, row by row at the spacing (no hole in the supply).
TEST(NearFeeder, LineJumpIsFilledAtTheSpacing) {
  Scene s = stream_scene();
  s.supply.position_jitter = 0.0;
  s.wave.amplitude_m = 0.0;  // still water: mean positions are the positions
  s.supply.feeder_drift_m_per_s = 0.3;
  Simulation sim(s);
  sim.feed();
  ASSERT_EQ(sim.floes().size(), 2u);
  EXPECT_DOUBLE_EQ(sim.floes().x[0].x(), 100.0);
  sim.follow_front(390.0);  // line 90: room for 8 rows at 1.25 m behind the row at 100
  sim.feed();
  ASSERT_EQ(sim.feeder_rows(), 9);
  for (std::size_t i = 0; i < sim.floes().size(); ++i) {
    EXPECT_NEAR(sim.floes().x[i].x(), 100.0 - 1.25 * static_cast<double>(i / 2), 1e-9) << i;
  }
  sim.feed();  // no room: the last row is at 90 = the line
  EXPECT_EQ(sim.feeder_rows(), 9);
}

TEST(NearFeeder, FollowsTheFrontUpwaveOnlyAndNeverPastTheFarLine) {
  Scene s = stream_scene();
  s.run.duration_s = 1e6;
  Simulation sim(s);
  EXPECT_EQ(sim.feed_line_x_m(), 100.0);
  sim.follow_front(420.0);  // a front with x0 - gap = 120 downwave of the line: it stays
  EXPECT_EQ(sim.feed_line_x_m(), 100.0);
  sim.follow_front(350.0);  // 50
  EXPECT_EQ(sim.feed_line_x_m(), 50.0);
  sim.follow_front(380.0);  // downwave again: stays at 50
  EXPECT_EQ(sim.feed_line_x_m(), 50.0);
  sim.follow_front(250.0);  // would be -50: clamped at the far feed line x_m = 1
  EXPECT_EQ(sim.feed_line_x_m(), 1.0);
  Scene fixed = stream_scene();
  fixed.supply.feeder_follow = FeederFollow::kNone;
  Simulation far(fixed);
  far.follow_front(10.0);
  EXPECT_EQ(far.feed_line_x_m(), 1.0);
}

TEST(NearFeeder, ClockBeyondTheRunIsRefusedNamingTheGap) {
  Scene s = stream_scene();
  s.run.duration_s = 50.0;  // the far cover needs ~230 s to reach the line
  try {
    near_feeder_clock(s);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "supply.feeder.gap_m");
  }
  s.supply.feeder_drift_m_per_s = 10.0;  // given: 9.9 s, no probe
  const NearFeederClock c = near_feeder_clock(s);
  EXPECT_FALSE(c.drift_measured);
  EXPECT_DOUBLE_EQ(c.start_s, 9.9);
}

// Kill and resume with a near feeder whose line has followed the zone: the line is not in the
// checkpoint, it is replayed from the recorded fronts; the continuation is bitwise.
TEST(NearFeeder, CheckpointResumeIsBitwiseWithAFollowedLine) {
  Scene s = testing::small_tank();
  s.name = "near_resume";
  s.wave.ramp_periods = Scene{}.wave.ramp_periods;
  s.supply.initial_concentration = 1.0;  // a 3-layer zone from the start: the line follows it
  s.supply.initial_x_from_m = 14.7;
  s.supply.initial_layers = 3;
  s.supply.feeder_follow = FeederFollow::kPile;
  s.supply.feeder_gap_m = 0.2;
  s.supply.feeder_drift_m_per_s = 0.01;  // t0 = (14.8 - 14.25) / 0.01 = 55 s
  s.run.duration_s = 56.0;
  validate_scene(s);
  const std::string path =
      (std::filesystem::temp_directory_path() / ("twin-near-ckpt-" + std::to_string(::getpid())))
          .string();
  const auto whole = simulate(s, SimulationOptions{});
  SimulationOptions first;
  first.checkpoint_path = path;
  first.checkpoint_every_s = 0.25;
  first.stop_after_s = 55.5;  // on the far feeder's clock: 0.5 s after t0
  simulate(s, first);
  SimulationOptions second;
  second.resume_path = path;
  const auto resumed = simulate(s, second);
  std::filesystem::remove(path);
  EXPECT_NEAR(whole["feeder"]["clock_start_s"].get<double>(), 55.0, 1e-9);
  EXPECT_LT(whole["feeder"]["line_x_m"].get<double>(), 14.8);  // it followed the zone
  EXPECT_EQ(whole["feeder"]["line_x_m"], resumed["feeder"]["line_x_m"]);
  EXPECT_EQ(whole["feeder"]["rows"], resumed["feeder"]["rows"]);
  EXPECT_EQ(whole["thickness_history"], resumed["thickness_history"]);
  EXPECT_EQ(whole["energy"]["kinetic_final_j"], resumed["energy"]["kinetic_final_j"]);
  EXPECT_EQ(whole["steps"], resumed["steps"]);
  EXPECT_GT(whole["thickness_history"]["t_s"][0].get<double>(), 55.0);
}

// ---- dry floes ------------------------------------------------------------------------------

bool same_bits(const WetState& a, const WetState& b) {
  return std::memcmp(&a.volume_m3, &b.volume_m3, sizeof(double)) == 0 &&
         std::memcmp(&a.wetted_area_m2, &b.wetted_area_m2, sizeof(double)) == 0 &&
         std::memcmp(a.centre.data(), b.centre.data(), 3 * sizeof(double)) == 0 &&
         std::memcmp(&a.water, &b.water, sizeof(a.water)) == 0;
}

TEST(DryFloes, SkippedWetStateIsBitwiseTheQuadratureOne) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  long skipped_dry = 0, wet = 0;  // poses the bound skipped; poses with water
  for (ShapeKind kind : {ShapeKind::kDisc, ShapeKind::kSquare, ShapeKind::kSphere}) {
    for (int quadrature = 1; quadrature <= 3; ++quadrature) {
      Scene sc = testing::basin(kind, 1.0, 0.167);
      sc.wave.amplitude_m = 1.5;
      sc.wave.frequency_hz = 0.14;
      sc.domain.water_depth_m = std::numeric_limits<double>::infinity();
      const Shape shape = Shape::make(kind, 1.0, 0.167);
      const auto columns = footprint_columns(shape, quadrature);
      const ColumnExtent extent = column_extent(columns);
      const WaveField wave(sc.wave, sc.domain.water_depth_m, 9.81);
      for (int n = 0; n < 4000; ++n) {
        const double t = 30.0 + 20.0 * u(rng);
        const double x = 300.0 * u(rng);
        Pose p;
        // Around the surface: dry, touching and wet, level and tilted up to 90 degrees.
        p.x = Eigen::Vector3d(x, 0.0, wave.elevation(x, t) + 0.7 * u(rng));
        p.r = Eigen::AngleAxisd(0.8 * 3.14159 * u(rng),
                                Eigen::Vector3d(u(rng), u(rng), 0.2).normalized())
                  .toRotationMatrix();
        const WetState full = wet_state(shape, columns, p, wave, t);
        const WetState fast = wet_state(shape, columns, p, wave, t, &extent);
        ASSERT_TRUE(same_bits(full, fast)) << "shape " << static_cast<int>(kind) << " n " << n;
        const double axis_z = kind == ShapeKind::kSphere ? 1.0 : p.r(2, 2);
        const bool skip =
            above_surface(extent, p.x, axis_z, wave.local(x, t, shape.bounding_radius_m()));
        if (skip) {
          ASSERT_EQ(full.volume_m3, 0.0) << "the bound skipped a wet floe, n " << n;
          ++skipped_dry;
        }
        if (full.volume_m3 > 0.0) ++wet;
      }
    }
  }
  EXPECT_GT(wet, 1000);
  EXPECT_GT(skipped_dry, 1000);
}

// Floes dropped onto a cover in a wave: dry while falling or resting high, wet after; the
// whole state with the skip is bitwise the state without it.
TEST(DryFloes, PileSceneIsBitwiseTheSameWithAndWithoutTheSkip) {
  Scene sc = testing::basin(ShapeKind::kSquare, 0.05, 0.006);
  sc.domain.x_min_m = 0.0;
  sc.domain.barrier_x_m = 0.6;
  sc.domain.width_m = 0.2;
  sc.domain.water_depth_m = 0.515;
  sc.wave.amplitude_m = 0.02;
  sc.wave.frequency_hz = 0.86;
  sc.wave.ramp_periods = 0.5;
  sc.hydro.quadrature = 2;
  sc.floes.collision_time_s = 0.015;
  sc.supply.initial_concentration = 1.0;
  sc.supply.initial_x_from_m = 0.3;
  sc.supply.initial_x_to_m = 0.6;
  for (int k = 0; k < 8; ++k) {
    PlacedFloe f;
    f.x_m = 0.33 + 0.03 * k;
    f.y_m = 0.05 + 0.012 * k;
    f.z_m = 0.02 + 0.006 * (k % 3);
    f.tilt_rad = 0.1 * (k - 4);
    sc.supply.placed.push_back(f);
  }
  Simulation a(sc), b(sc);
  b.skip_dry_floes(false);
  long dry = 0;
  for (Simulation* s : {&a, &b}) {
    s->place_initial_cover();
    s->compute_forces();
  }
  for (int i = 0; i < 1500; ++i) {
    a.step();
    b.step();
    dry += a.last_stats().dry_floes;
  }
  EXPECT_GT(dry, 500);  // floe-steps out of the water (8 floes falling ~0.1 s, and more)
  EXPECT_EQ(a.serialize(), b.serialize());
}

// ---- strict keys ----------------------------------------------------------------------------

const char* kStream = R"(name: stream
domain: {x_min_m: 0, barrier_x_m: 200, width_m: 2.5, water_depth_m: deep}
wave: {height_m: 3, wavelength_m: 40}
floes: {shape: disc, size_m: 1.0, thickness_m: 0.167, collision_time_s: 0.2}
supply:
  feeder: {concentration: 0.64, x_m: 1.0, follow: pile, gap_m: 50}
hydrodynamics: {quadrature: 1}
run: {duration_s: 400, dt_safety: 0.4}
probes: {points: 50, interval_s: 5}
)";

std::string with(const std::string& from, const std::string& to) {
  std::string text = kStream;
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

TEST(NearFeeder, BadKeysAreRefusedNamingTheKey) {
  struct Case {
    std::string from, to, key;
  };
  const Case cases[] = {
      {"follow: pile", "follow: sideways", "supply.feeder.follow"},
      {"gap_m: 50", "gap_m: -5", "supply.feeder.gap_m"},
      {"gap_m: 50", "gap_m: 1.5", "supply.feeder.gap_m"},    // < 2 floe sizes
      {"gap_m: 50", "gap_m: 199.5", "supply.feeder.gap_m"},  // line upwave of x_m
      {"gap_m: 50", "gap_m: 50, drift_m_per_s: 0", "supply.feeder.drift_m_per_s"},
      {"gap_m: 50", "gap_m: 50, lag_s: 3", "supply.feeder.lag_s"},
      {"follow: pile, gap_m: 50", "gap_m: 50", "supply.feeder.gap_m"},  // without follow
      {"duration_s: 400", "duration_s: 100", "supply.feeder.gap_m"},    // clock past the end
  };
  for (const Case& c : cases) {
    try {
      near_feeder_clock(parse_scene(with(c.from, c.to), "bad.scene.yaml"));
      ADD_FAILURE() << c.key << ": accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.key), std::string::npos) << c.key << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.scene.yaml"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(parse_scene(kStream, "good.scene.yaml"));
}

TEST(NearFeeder, BadKeyExitsTwoThroughTheCli) {
  using wavetank::testing::run_cli;
  wavetank::testing::ScratchDir dir;
  wavetank::testing::write_text(dir.file("bad.scene.yaml"), with("gap_m: 50", "gap_m: 1.5"));
  auto r = run_cli("twin " + dir.file("bad.scene.yaml") + " -q");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("supply.feeder.gap_m"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace wavetank::twin
