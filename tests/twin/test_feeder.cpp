// The near feeder (supply.feeder.follow: pile) and the dry-floe skip of the hydrodynamic
// quadrature (docs/twin.md, docs/scenes.md).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <sstream>
#include <string>

#include "core/error.hpp"
#include "resume_helpers.hpp"
#include "scene_helpers.hpp"
#include "support/cli.hpp"
#include "twin/buoyancy.hpp"
#include "twin/contact_normal.hpp"
#include "twin/feeder.hpp"
#include "twin/shapes.hpp"
#include "twin/simulation.hpp"
#include "twin/study.hpp"
#include "twin/twin.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::twin {
namespace {

// A field-like stream: 1 m discs in a 40 m deep-water wave (H 3 m: surface Stokes drift
// 0.44 m/s, a lone disc drifts at 0.39 m/s), fed at C0 (default 0.64, the row spacing 1.25 m)
// into a width of two row spacings (2 floes a row, no rounding of the row). The barrier is far:
// within the run no floe reaches it, so every floe is in the free stream and no zone forms (the
// line stays at barrier - gap).
Scene stream_scene(double concentration = 0.64) {
  Scene s;
  s.name = "stream";
  s.source = "stream.scene.yaml";
  s.fidelity = Fidelity::kFull;
  s.domain.x_min_m = 0.0;
  s.domain.barrier_x_m = 400.0;
  s.domain.width_m = 2.0 / std::sqrt(concentration);
  s.domain.water_depth_m = std::numeric_limits<double>::infinity();
  s.wave.amplitude_m = 1.5;
  s.wave.frequency_hz =
      std::sqrt(9.81 * 2.0 * 3.14159265358979323846 / 40.0) / (2.0 * 3.14159265358979323846);
  s.floes.shape = ShapeKind::kDisc;
  s.floes.size_m = 1.0;
  s.floes.thickness_m = 0.167;
  s.floes.collision_time_s = 0.2;  // soft: a long step; the stream hardly touches
  s.supply.feeder = true;
  s.supply.feeder_concentration = concentration;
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

// A stream run from the near feeder's clock start: `seconds` of feeding at C0, the feeder
// checked `checks` times a wave period. With `window_from_s` > 0 it also counts, at every
// check from then on, the floes whose (displaced) x lies within one wavelength downwave of
// line + 2 m (a whole wavelength: the orbital bunching of the cover integrates out).
struct Stream {
  NearFeederClock clock;
  long rows = 0;
  double fed_s = 0.0;
  double spacing_m = 0.0, width_m = 0.0;
  double mean_window_floes = 0.0;
  double upwave_most_x_m = 0.0;  // at the end
};

constexpr double kStreamWavelengthM = 40.0;

Stream run_stream(double concentration, int checks, double seconds, double window_from_s = 0) {
  Scene s = stream_scene(concentration);
  s.run.duration_s = 1e6;
  Stream out;
  out.clock = near_feeder_clock(s);
  out.spacing_m = 1.0 / std::sqrt(concentration);
  out.width_m = s.domain.width_m;
  Simulation sim(s);
  sim.set_feed_clock(out.clock);
  sim.start_clock(out.clock.start_s);
  sim.compute_forces();
  const double period = sim.wave().period_s();
  const double dt = sim.derived().dt_s;
  const long every = std::max(1L, std::lround(period / checks / dt));
  const double from = sim.feed_line_x_m() + 2.0, to = from + kStreamWavelengthM;
  double window_sum = 0.0;
  long samples = 0;
  while (sim.time_s() < out.clock.start_s + seconds - 0.5 * dt) {
    if (sim.steps() % every == 0) {
      sim.feed();
      if (window_from_s > 0 && sim.time_s() >= out.clock.start_s + window_from_s) {
        for (const Eigen::Vector3d& x : sim.floes().x) window_sum += x.x() >= from && x.x() < to;
        ++samples;
      }
    }
    sim.step();
  }
  out.rows = sim.feeder_rows();
  out.fed_s = sim.time_s() - out.clock.start_s;
  out.mean_window_floes = samples > 0 ? window_sum / samples : 0.0;
  out.upwave_most_x_m = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& x : sim.floes().x)
    out.upwave_most_x_m = std::min(out.upwave_most_x_m, x.x());
  EXPECT_EQ(sim.feed_line_x_m(), 100.0);  // no zone: the line never moved
  return out;
}

// The fed cover is the far feeder's settled stream: C0 moving at the lone floe's drift V (the
// clock's). At C0 = 0.36 (spacing 1.67 m) the rows never meet (they close by A k spacing =
// 0.39 m a period, less than the 0.67 m free gap), so the stream can carry it: (1) the rows fed
// are V t / spacing + 1 (the row at t0), within one row; (2) independently of the feeder's
// count, the cover downwave of the line has the concentration C0, i.e. it moves at V by its own
// motion: the floes within one wavelength, averaged over 130 s (~30 rows pass: a row entering
// or leaving the window is 2 of 48 floes, so ~1 % after averaging), are C0 W lambda / size^2
// within 4 % (a cover entering at the Stokes drift 0.44 m/s, as rows did before, would
// thin to 0.89 of it).
TEST(NearFeeder, FluxIsTheRequestedConcentrationAtTheCoverSpeed) {
  const double c0 = 0.36;
  const Stream r = run_stream(c0, kFeedChecksPerPeriod, 250.0, 120.0);
  const double v = r.clock.drift_m_per_s;
  ASSERT_TRUE(r.clock.drift_measured);
  ASSERT_FALSE(r.clock.orbit.empty());
  ASSERT_GT(v, 0.3);  // the 1 m discs drift at ~0.4 m/s in this wave
  const double requested_rows = v * r.fed_s / r.spacing_m + 1.0;
  EXPECT_NEAR(static_cast<double>(r.rows), requested_rows, 1.0) << "at V " << v << " m/s";
  const double expected = c0 * r.width_m * kStreamWavelengthM / (1.0 * 1.0);
  EXPECT_NEAR(r.mean_window_floes / expected, 1.0, 0.04)
      << r.mean_window_floes << " floes in the window, C0 W lambda / size^2 = " << expected;
  RecordProperty("rows_over_requested", std::to_string(r.rows / requested_rows));
  RecordProperty("window_concentration_over_c0", std::to_string(r.mean_window_floes / expected));
  RecordProperty("drift_m_per_s", std::to_string(v));
}

// The count is the scene's, not the check cadence's: 1, 5 and 20 checks a period feed the
// same rows within one (the last due row enters at the next check).
TEST(NearFeeder, FedCountDoesNotDependOnTheCheckCadence) {
  long rows[3];
  int k = 0;
  for (int checks : {1, 5, 20}) rows[k++] = run_stream(0.36, checks, 150.0).rows;
  EXPECT_LE(std::abs(rows[0] - rows[2]), 1) << rows[0] << " " << rows[1] << " " << rows[2];
  EXPECT_LE(std::abs(rows[1] - rows[2]), 1) << rows[0] << " " << rows[1] << " " << rows[2];
}

// At C0 = 0.64 the rows close by 0.29 m a period, more than the 0.25 m free gap: a new row
// meets the one ahead at the line, the rows collide and the stream moves slower than a lone
// floe. The feeder still delivers C0 V W: a row that waited a wave period enters touching the
// floe ahead, upwave of the line if need be, so the cover backs up upwave of the line (as the
// far feeder's would behind it). All due rows but those waiting (< one period of drift, 1.6
// rows) are in, at 1 and 20 checks a period alike (within one row).
TEST(NearFeeder, CollidingStreamBacksUpPastTheLineAtTheRequestedFlux) {
  const Stream a = run_stream(0.64, 1, 150.0), b = run_stream(0.64, 20, 150.0);
  EXPECT_LE(std::abs(a.rows - b.rows), 1) << a.rows << " " << b.rows;
  const double requested_rows = b.clock.drift_m_per_s * b.fed_s / b.spacing_m + 1.0;
  EXPECT_GE(b.rows, requested_rows - 2.0);
  EXPECT_LE(b.rows, requested_rows);
  EXPECT_LT(b.upwave_most_x_m, 100.0 - 2.0) << "the cover backs up past the line";
  RecordProperty("rows_over_requested", std::to_string(b.rows / requested_rows));
  RecordProperty("upwave_most_x_m", std::to_string(b.upwave_most_x_m));
}

// A fed row starts on the settled lone floe's orbit at its phase, so it drifts at V from its
// first encounter period on (x over whole encounter periods 2 pi / (omega - k V), where the
// orbit repeats; the nearest of the orbit's samples, one a step, is within 0.3 % of a cycle,
// <= 0.03 m of 1.7 m excursion: 0.6 % of V t over two periods). Entering at the orbital
// velocity + V instead (the fallback when V is the scene's) it drifts at 0.91 V over the first.
TEST(NearFeeder, FedRowEntersOnTheLoneFloesSettledOrbit) {
  Scene s = stream_scene(0.36);
  s.run.duration_s = 1e6;
  const NearFeederClock clock = near_feeder_clock(s);
  ASSERT_FALSE(clock.orbit.empty());
  const double v = clock.drift_m_per_s;
  for (bool orbit : {true, false}) {
    Simulation sim(s);
    NearFeederClock c = clock;
    if (!orbit) c.orbit.clear();
    sim.set_feed_clock(c);
    sim.start_clock(c.start_s + 1.3);  // any phase
    sim.compute_forces();
    sim.feed();
    ASSERT_EQ(sim.floes().size(), 2u);
    const double te = 2.0 * waves::kPi /
                      (sim.derived().omega_rad_per_s - sim.derived().wave_number_rad_per_m * v);
    const double x0 = sim.floes().x[0].x(), t0 = sim.time_s(), dt = sim.derived().dt_s;
    std::vector<double> drift;
    for (int m = 1; m <= 2; ++m) {
      while (sim.time_s() < t0 + m * te - 0.5 * dt) sim.step();
      drift.push_back((sim.floes().x[0].x() - x0) / (sim.time_s() - t0));
    }
    if (orbit) {
      EXPECT_NEAR(drift[1] / v, 1.0, 0.02) << "over two encounter periods";
      EXPECT_NEAR(drift[0] / v, 1.0, 0.03) << "over the first";
    } else {
      EXPECT_LT(drift[0] / v, 0.95) << "orbital velocity + V: not the settled orbit";
    }
  }
}

// The near feeder's clock by hand: t0 = 0, V = 0.3 m/s (still water: mean positions are the
// positions, the floes do not move unless they are moved).
NearFeederClock still_clock() {
  NearFeederClock c;
  c.drift_m_per_s = 0.3;
  return c;
}

// When the zone's front advances, the line jumps upwave and the stretch between the last row
// and the new line is filled at once, row by row at the spacing (no hole in the supply): the
// rows of the far feeder's stream that are now downwave of the new line.
TEST(NearFeeder, LineJumpIsFilledAtTheSpacing) {
  Scene s = stream_scene();
  s.supply.position_jitter = 0.0;
  s.wave.amplitude_m = 0.0;  // still water: mean positions are the positions
  s.supply.feeder_drift_m_per_s = 0.3;
  Simulation sim(s);
  sim.set_feed_clock(still_clock());
  sim.feed();
  ASSERT_EQ(sim.floes().size(), 2u);
  EXPECT_DOUBLE_EQ(sim.floes().x[0].x(), 100.0);
  sim.follow_front(390.0);  // line 90: room for 8 rows at 1.25 m behind the row at 100
  EXPECT_EQ(sim.feeder_rows_due(), 9);
  sim.feed();
  ASSERT_EQ(sim.feeder_rows(), 9);
  for (std::size_t i = 0; i < sim.floes().size(); ++i) {
    EXPECT_NEAR(sim.floes().x[i].x(), 100.0 - 1.25 * static_cast<double>(i / 2), 1e-9) << i;
    EXPECT_NEAR(sim.floes().v[i].x(), 0.3, 1e-12) << "enters at V";
  }
  sim.feed();  // nothing more due at t = 0
  EXPECT_EQ(sim.feeder_rows(), 9);
}

// Still water, no jitter, V = 0.3 m/s given, and a fixed floe half a floe downwave of the
// line (x 100.5 m, y 0.625 m): the first due row overlaps it.
Scene blocked_line_scene() {
  Scene s = stream_scene();
  s.supply.position_jitter = 0.0;
  s.wave.amplitude_m = 0.0;
  s.supply.feeder_drift_m_per_s = 0.3;
  PlacedFloe blocker;
  blocker.x_m = 100.5;
  blocker.y_m = 0.625;
  blocker.z_m = 0.0;
  blocker.fixed = true;
  s.supply.placed.push_back(blocker);
  return s;
}

// An occupied line (a floe in the way): the due row waits, stays due, and enters once the way
// is clear, at its place in the stream, or touching the floe ahead if it waited a wave period.
TEST(NearFeeder, RowWaitsWhileTheLineIsOccupied) {
  Simulation sim(blocked_line_scene());
  sim.set_feed_clock(still_clock());
  sim.place_initial_cover();
  sim.feed();
  EXPECT_EQ(sim.feeder_rows(), 0);
  EXPECT_EQ(sim.feeder_rows_due(), 1);
  sim.floes().x[0].x() = 101.2;  // moved on: the row at 100 touches nothing
  sim.feed();
  ASSERT_EQ(sim.feeder_rows(), 1);
  EXPECT_DOUBLE_EQ(sim.floes().x[1].x(), 100.0);
  // The line jumps to 95: 4 more rows due, their places 98.75 ... 95, but a floe is at 97.9.
  // Rows whose place is more than a wave period of drift (0.3 m/s x 5.06 s = 1.5 m) downwave of
  // the line crossed it long ago in the far feeder's stream: they enter touching the floe
  // ahead (96.9, 95.9); the next (place 96.25, 1.25 m from the line) would overlap: it waits.
  sim.floes().x[0].x() = 97.9;
  sim.follow_front(395.0);
  EXPECT_EQ(sim.feeder_rows_due(), 5);
  sim.feed();
  ASSERT_EQ(sim.feeder_rows(), 3);
  EXPECT_NEAR(sim.floes().x[3].x(), 96.9, 1e-9);
  EXPECT_NEAR(sim.floes().x[5].x(), 95.9, 1e-9);
  EXPECT_EQ(sim.feeder_rows_due(), 5);
}

// A row that has waited a wave period (the cover ahead backed up to the line) enters touching
// the floe ahead, upwave of the line: the far feeder's cover would back up there too.
TEST(NearFeeder, RowThatWaitedAPeriodEntersUpwaveOfTheLine) {
  Simulation sim(blocked_line_scene());
  sim.set_feed_clock(still_clock());
  sim.place_initial_cover();
  sim.compute_forces();
  const double period = sim.wave().period_s();  // 5.06 s: patience 0.3 m/s x period = 1.52 m
  sim.feed();
  EXPECT_EQ(sim.feeder_rows(), 0);
  while (sim.time_s() < 0.9 * period) sim.step();
  sim.feed();
  EXPECT_EQ(sim.feeder_rows(), 0) << "waited less than a period: still waiting";
  while (sim.time_s() < 1.1 * period) sim.step();
  sim.feed();
  ASSERT_EQ(sim.feeder_rows(), 1);
  EXPECT_NEAR(sim.floes().x[1].x(), 99.5, 1e-9) << "touching the floe at 100.5";
  EXPECT_NEAR(sim.floes().x[2].x(), 99.5, 1e-9);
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
  // Stopped on the far feeder's clock: 0.5 s after t0.
  const testing::ResumedRun r =
      testing::stop_and_resume(s, {.checkpoint_every_s = 0.25, .stop_after_s = 55.5});
  EXPECT_NEAR(r.whole["feeder"]["clock_start_s"].get<double>(), 55.0, 1e-9);
  EXPECT_LT(r.whole["feeder"]["line_x_m"].get<double>(), 14.8);  // it followed the zone
  testing::expect_resumed_equal(r, {"/feeder/line_x_m", "/feeder/rows", "/thickness_history",
                                    "/energy/kinetic_final_j", "/steps"});
  EXPECT_GT(r.whole["thickness_history"]["t_s"][0].get<double>(), 55.0);
}

// Kill and resume a near feeder whose V and orbit come from the lone-floe probe: the schedule
// is the scene's (the probe is rerun on resume, deterministically), the rows fed so far are in
// the checkpoint; the continuation is bitwise, with rows entering after the resume.
TEST(NearFeeder, CheckpointResumeIsBitwiseWithTheMeasuredOrbit) {
  Scene s = stream_scene(0.36);
  s.name = "stream_resume";
  const NearFeederClock clock = near_feeder_clock([&] {
    Scene probe = s;
    probe.run.duration_s = 1e6;
    return probe;
  }());
  ASSERT_FALSE(clock.orbit.empty());
  s.run.duration_s = clock.start_s + 30.0;
  const testing::ResumedRun r = testing::stop_and_resume(
      s, {.checkpoint_every_s = 1.0, .stop_after_s = clock.start_s + 12.0});
  EXPECT_EQ(r.whole["feeder"]["drift_source"], "lone_floe");
  EXPECT_LT(r.stopped["feeder"]["rows"].get<long>(), r.whole["feeder"]["rows"].get<long>());
  testing::expect_resumed_equal(
      r, {"/feeder/rows", "/floes", "/energy/kinetic_final_j", "/thickness_history", "/steps"});
}

// ---- feeder check times ----------------------------------------------------------------------

// The step times at which feed_check_due() checks the feeder (the far_flux pre-run), stepping
// t += dt from start_s as the Simulation does.
std::vector<double> check_times(double start_s, double dt_s, double period_s, double seconds) {
  std::vector<double> out;
  double t = start_s;
  for (long n = 0; t < start_s + seconds; ++n) {
    if (feed_check_due(t, dt_s, start_s, period_s)) out.push_back(t);
    t += dt_s;
  }
  return out;
}

// The checks are at fixed simulated times start + k P / 20, the first step at or after each:
// at a field step (4.82 ms, a 7.16 s period: 0.358 s between checks, 74.2 steps) and at half of
// it, over 8000 s (1.7 M steps), check k is within [k P / 20, k P / 20 + dt) of the clock start
// (the truth: the definition), so the two steps' check times agree to a step and the counts are
// equal. The previous cadence (every round(P / 20 / dt) steps: 74 and 148 steps) drifted
// against the wave by (74.2 - 74) dt per check: 0.5 period over 8000 s between the two steps.
TEST(FeedChecks, AtFixedSimulatedTimesWhateverTheStep) {
  const double period = 7.1614, start = 1584.3, seconds = 8000.0;
  const double interval = period / kFeedChecksPerPeriod;
  for (double dt : {4.82e-3, 2.41e-3, 0.3}) {  // 0.3 s: steps without a check in between
    const std::vector<double> t = check_times(start, dt, period, seconds);
    // Every check time whose step falls within the run, none twice (the last may fall beyond).
    ASSERT_GE(static_cast<double>(t.size()), std::ceil((seconds - dt) / interval)) << "dt " << dt;
    ASSERT_LE(static_cast<double>(t.size()), std::ceil(seconds / interval)) << "dt " << dt;
    // t accumulates dt as Simulation::step() does: rounding ~1e-9 s after 1.7 M steps; 1e-6.
    for (std::size_t k = 0; k < t.size(); ++k) {
      const double due = start + static_cast<double>(k) * interval;
      ASSERT_GE(t[k], due - 1e-6) << "check " << k << " before its time, dt " << dt;
      ASSERT_LT(t[k], due + dt + 1e-6) << "check " << k << " over a step late, dt " << dt;
    }
  }
  const std::vector<double> a = check_times(start, 4.82e-3, period, seconds),
                            b = check_times(start, 2.41e-3, period, seconds);
  ASSERT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::fabs(a[k] - b[k]));
  EXPECT_LT(worst, 4.82e-3 + 1e-6) << "check times at dt and dt / 2 agree to a step";
  // A step longer than the interval checks once per step (every step here).
  EXPECT_EQ(check_times(0.0, 1.0, period, 10.0).size(), 10u);
}

// The far feeder's rows at dt and dt / 2 on a tiny strip: the tiny case's wave (H 5 m, lambda
// 80 m, ak 0.20) and feed (C0 0.8, 2 floes a row in 2.5 m), soft contacts (a long step), the
// far_flux pre-run (35 periods, 40-50 rows). Its rule is sensitive to the wave phase it is
// checked at (docs/twin.md), so with checks every round(P / 20 / dt) steps it fed 49 rows at
// dt_safety 0.4 and 47 at 0.2 (V 0.206 / 0.191 m/s); with checks at fixed times the same rows
// enter at the same checks: the count within one row and each row's entry within one step.
TEST(FeedChecks, FarFeederFeedsTheSameRowsAtHalfTheStep) {
  const std::string yaml =
      "name: far_tiny\n"
      "domain: {x_min_m: 0, barrier_x_m: 400, width_m: 2.5, water_depth_m: deep}\n"
      "wave: {height_m: 5, wavelength_m: 80}\n"
      "floes: {shape: disc, size_m: 1.0, thickness_m: 0.167, collision_time_s: 0.2}\n"
      "supply:\n  feeder: {concentration: 0.8, x_m: 1.0}\n"
      "hydrodynamics: {quadrature: 1}\n"
      "run: {duration_s: 400, dt_safety: 0.4}\n"
      "probes: {points: 50, interval_s: 5}\n";
  Scene a = parse_scene(yaml, "far_tiny.scene.yaml");
  a.supply.feeder_far_flux_dt_safety = 1.0;  // the pre-run at the scene's step
  Scene b = a;
  b.run.dt_safety = 0.2;
  const FarFlux fa = far_feeder_flux(a), fb = far_feeder_flux(b);
  const double dt = Simulation(a).derived().dt_s;
  ASSERT_EQ(fa.dt_s, dt);
  ASSERT_NEAR(fb.dt_s, 0.5 * dt, 1e-12);
  ASSERT_GE(fa.row_times_s.size(), 30u);
  EXPECT_LE(
      std::abs(static_cast<long>(fa.row_times_s.size()) - static_cast<long>(fb.row_times_s.size())),
      1)
      << fa.row_times_s.size() << " rows at dt, " << fb.row_times_s.size() << " at dt / 2";
  const std::size_t n = std::min(fa.row_times_s.size(), fb.row_times_s.size());
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_NEAR(fa.row_times_s[i], fb.row_times_s[i], dt + 1e-9) << "row " << i;
  RecordProperty("rows_dt", std::to_string(fa.row_times_s.size()));
  RecordProperty("v_dt_m_per_s", std::to_string(fa.speed_m_per_s));
  RecordProperty("v_half_dt_m_per_s", std::to_string(fb.speed_m_per_s));
}

// The far feeder in the tank's closed cover (C = 1: spacing = size). The water's excursion
// converges where d xi / dx < 0 (by up to A k coth kh = 9 % here), so a row one spacing upwave
// in mean position lands up to 4.7 mm (0.8 d) inside the floe ahead in displaced position; the
// row then enters upwave of its place, clear of the cover's upwave-most point, also when that
// floe is yawed (a yawed square reaches further upwave). Without that the new floes overlapped
// the cover by up to 0.8 d (felt as the spawn allowance) and once threw a floe onto its edge.
TEST(FarFeeder, RowInAConvergingPhaseClearsTheCoverAhead) {
  const std::string yaml =
      "name: closed\n"
      "domain: {x_min_m: 0, barrier_x_m: 3, width_m: 0.2, sides: periodic, water_depth_m: 0.56}\n"
      "wave: {amplitude_m: 0.028, frequency_hz: 0.86, ramp_periods: 0}\n"
      "floes: {shape: square, size_m: 0.05, thickness_m: 0.006, collision_time_s: 0.015}\n"
      "supply:\n  feeder: {concentration: 1.0, x_m: LINE}\n"
      "  placed: [{position_m: [FLOE, 0.1, 0]}]\n"
      "run: {duration_s: 1}\n";
  auto scene_at = [&](double line, double floe) {
    std::string y = yaml;
    y.replace(y.find("LINE"), 4, std::to_string(line));
    y.replace(y.find("FLOE"), 4, std::to_string(floe));
    return parse_scene(y, "closed.scene.yaml");
  };
  const double size = 0.05;
  // The line where the excursion converges most at t = 0 (over one wavelength, ~2 m).
  const Simulation probe(scene_at(0.5, 1.0));
  double line = 0.5, steepest = 0.0;
  for (double x = 0.5; x < 2.5; x += 1e-3) {
    const double slope = (probe.wave().surface_displacement_x_m(x + size, 0.0) -
                          probe.wave().surface_displacement_x_m(x, 0.0)) /
                         size;
    if (slope < steepest) {
      steepest = slope;
      line = x;
    }
  }
  ASSERT_LT(steepest, -0.08) << "the wave's excursion must converge somewhere";
  for (const double yaw_deg : {0.0, 10.0}) {
    // The cover's floe: its mean position just one spacing downwave of the line, so a row is due.
    double x = line + size;
    for (int it = 0; it < 50; ++it)
      x = line + size + 1e-6 + probe.wave().surface_displacement_x_m(x, 0.0);
    Simulation sim(scene_at(line, x));
    sim.place_initial_cover();
    ASSERT_EQ(sim.floes().size(), 1u);
    sim.floes().q[0] = Eigen::Quaterniond(
        Eigen::AngleAxisd(yaw_deg * waves::kPi / 180.0, Eigen::Vector3d::UnitZ()));
    // The row's place in displaced position overlaps that floe (what the rule used to do).
    const double old_place = line + sim.wave().surface_displacement_x_m(line, 0.0);
    ASSERT_GT(old_place + size, x + 1e-3) << "the setup must put the row's place in the floe";
    sim.feed();
    ASSERT_EQ(sim.floes().size(), 5u) << "a row of 4 is due";
    const Shape& shape = sim.shape();
    const std::vector<Eigen::Vector3d> samples = core_boundary_samples(shape, 16);
    for (std::size_t k = 1; k < 5; ++k) {
      const Pose fed{sim.floes().x[k], sim.floes().q[k].toRotationMatrix()};
      // The cover's floe at the fed floe's height (it floats on the same surface there).
      Pose ahead{sim.floes().x[0], sim.floes().q[0].toRotationMatrix()};
      ahead.x.z() = fed.x.z();
      const ContactGeometry g = contact_between(shape, samples, ahead, fed);
      EXPECT_TRUE(!g.touching || g.overlap_m < 1e-9)
          << "yaw " << yaw_deg << ", fed floe " << k << " overlaps by " << g.overlap_m << " m";
      EXPECT_LT(sim.floes().x[k].x(), old_place) << "the row enters upwave of its place";
      EXPECT_GT(sim.floes().x[k].x(), old_place - 0.01) << "but only by the overlap";
    }
  }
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

// ---- supply.feeder.drift: far_flux (the far feeder's own flux as V) -------------------------

// The stream scene of the strict-key tests as a far feeder (the paper's setup: follow none, the
// line at x = 1 m, the barrier 400 m away, so within 400 s no floe reaches it and the whole run is
// the free stream) at C0 in a width of two row spacings.
std::string far_stream_yaml(double c0) {
  std::ostringstream y;
  y << "name: far_stream\n"
    << "domain: {x_min_m: 0, barrier_x_m: 400, width_m: " << 2.0 / std::sqrt(c0)
    << ", water_depth_m: deep}\n"
    << "wave: {height_m: 3, wavelength_m: 40}\n"
    << "floes: {shape: disc, size_m: 1.0, thickness_m: 0.167, collision_time_s: 0.2}\n"
    << "supply:\n  feeder: {concentration: " << c0 << ", x_m: 1.0}\n"
    << "hydrodynamics: {quadrature: 1}\n"
    << "run: {duration_s: 400, dt_safety: 0.4}\n"
    << "probes: {points: 50, interval_s: 5}\n";
  return y.str();
}

// The pre-run's V is the far run's fed_cover_speed_m_per_s (its rows x spacing / time fed, over
// the whole 400 s run, computed by simulate() independently of the pre-run's fit over 30 periods
// after the ramp and 2 periods). Tolerance 5 %: the far feeder lets rows through in phase-locked
// bursts (1-3 a period), so the 30 rows fitted resolve the rate to about one row in 30 (3 %),
// and the far run's count over 400 s is within one row (1.3 % at C0 0.64, 1.7 % at 0.36) of
// its rate. Measured (step-counted checks, pre-run at the run's step): -1.2 % at C0 0.64
// (0.247 against 0.250 m/s), 0.0 % at 0.36. The lone floe's drift (the default V, 0.39 m/s)
// is not that flux: the far feeder lets 0.64-0.85 of it through here, so this test tells the
// two apart.
TEST(FarFlux, PreRunSpeedIsTheFarRunsFedCoverSpeed) {
  for (double c0 : {0.64, 0.36}) {
    const Scene far = parse_scene(far_stream_yaml(c0), "far_stream.scene.yaml");
    SimulationOptions so;
    so.threads = 1;
    const double far_speed = simulate(far, so)["feeder"]["fed_cover_speed_m_per_s"].get<double>();
    Scene near = far;
    near.supply.feeder_follow = FeederFollow::kPile;
    near.supply.feeder_gap_m = 50.0;
    near.supply.feeder_drift = FeederDrift::kFarFlux;
    near.run.duration_s = 1e4;  // only the clock: t0 ~ 349 m / V
    const NearFeederClock c = near_feeder_clock(near);
    EXPECT_STREQ(c.drift_source, "far_flux");
    EXPECT_FALSE(c.drift_measured);
    EXPECT_TRUE(c.orbit.empty());  // rows enter as with a given V
    EXPECT_NEAR(c.drift_m_per_s / far_speed, 1.0, 0.05) << "C0 " << c0;
    EXPECT_DOUBLE_EQ(c.start_s, (350.0 - 1.0) / c.drift_m_per_s);
    EXPECT_EQ(c.far_flux.rows_fitted,
              static_cast<long>(std::count_if(c.far_flux.row_times_s.begin(),
                                              c.far_flux.row_times_s.end(),
                                              [&](double t) { return t >= c.far_flux.settle_s; })));
    EXPECT_GE(c.far_flux.rows_fitted, 25);
    const double period = 1.0 / far.wave.frequency_hz;
    EXPECT_NEAR(c.far_flux.settle_s, 5.0 * period, 1e-9);  // ramp 3 + settle 2 periods
    EXPECT_NEAR(c.far_flux.window_s, 30.0 * period, 1e-9);
    if (c0 == 0.64) {
      near.supply.feeder_drift = FeederDrift::kLoneFloe;
      const double lone = near_feeder_clock(near).drift_m_per_s;
      EXPECT_GT(lone / far_speed, 1.3);  // the lone floe outruns what the far feeder lets in
    }
  }
}

// The pre-run is deterministic (the scene's seed), and simulate() reports it and drives the
// near feeder's schedule with it: a near run with drift: far_flux is bitwise the near run with
// drift_m_per_s set to the pre-run's V (same t0, same stream), apart from the source.
TEST(FarFlux, PreRunIsDeterministicAndDrivesTheSchedule) {
  Scene near = parse_scene(with("gap_m: 50}", "gap_m: 50, drift: far_flux}"), "s.scene.yaml");
  near.run.duration_s = 1e4;
  const NearFeederClock a = near_feeder_clock(near), b = near_feeder_clock(near);
  EXPECT_EQ(std::memcmp(&a.drift_m_per_s, &b.drift_m_per_s, sizeof(double)), 0);
  EXPECT_EQ(a.far_flux.row_times_s, b.far_flux.row_times_s);
  EXPECT_EQ(a.far_flux.floe_steps, b.far_flux.floe_steps);
  // A run 30 s past t0.
  near.run.duration_s = a.start_s + 30.0;
  SimulationOptions so;
  so.threads = 1;
  const nlohmann::json j = simulate(near, so);
  Scene given = near;
  given.supply.feeder_drift = FeederDrift::kLoneFloe;
  given.supply.feeder_drift_m_per_s = a.drift_m_per_s;
  const nlohmann::json g = simulate(given, so);
  EXPECT_EQ(j["feeder"]["drift_source"], "far_flux");
  EXPECT_EQ(g["feeder"]["drift_source"], "scene");
  EXPECT_EQ(j["feeder"]["far_flux"]["cover_speed_m_per_s"].get<double>(), a.drift_m_per_s);
  EXPECT_EQ(j["feeder"]["far_flux"]["rows_fitted"].get<long>(), a.far_flux.rows_fitted);
  EXPECT_EQ(j["feeder"]["far_flux"]["dt_s"].get<double>(), a.far_flux.dt_s);
  EXPECT_LT(a.far_flux.dt_s, j["dt_s"].get<double>());  // its own step (0.1), the run's 0.4
  EXPECT_EQ(j["feeder"]["clock_start_s"], g["feeder"]["clock_start_s"]);
  EXPECT_GT(j["feeder"]["rows"].get<long>(), 5);
  EXPECT_EQ(j["feeder"]["rows"], g["feeder"]["rows"]);
  EXPECT_EQ(j["profile"], g["profile"]);
  EXPECT_EQ(j["energy"], g["energy"]);
  EXPECT_FALSE(g["feeder"].contains("far_flux"));
}

// The pre-run runs at its own step, supply.feeder.far_flux_dt_safety x the stability limit (0.1
// by default), not at the near run's (here dt_safety 0.4), unless the scene's is finer: the
// V it measures is bitwise that of a far_flux pre-run on the scene stepped at that dt_safety.
TEST(FarFlux, PreRunRunsAtItsOwnStep) {
  Scene near = parse_scene(with("gap_m: 50}", "gap_m: 50, drift: far_flux}"), "s.scene.yaml");
  near.run.duration_s = 1e4;
  const double dt = Simulation(near).derived().dt_s;  // auto at 0.4
  EXPECT_DOUBLE_EQ(near.supply.feeder_far_flux_dt_safety, 0.1);
  near.supply.feeder_far_flux_dt_safety = 0.2;  // half the run's step: cheaper to test
  const NearFeederClock c = near_feeder_clock(near);
  EXPECT_NEAR(c.far_flux.dt_s, 0.5 * dt, 1e-12 * dt);
  Scene at_its_step = near;
  at_its_step.run.dt_safety = 0.2;
  at_its_step.supply.feeder_far_flux_dt_safety = 1.0;  // the scene's step is the finer
  const FarFlux direct = far_feeder_flux(at_its_step);
  EXPECT_EQ(direct.dt_s, Simulation(at_its_step).derived().dt_s);
  EXPECT_EQ(direct.row_times_s, c.far_flux.row_times_s);
  EXPECT_EQ(direct.speed_m_per_s, c.drift_m_per_s);
  const Scene keyed = parse_scene(
      with("gap_m: 50}", "gap_m: 50, drift: far_flux, far_flux_dt_safety: 0.05}"), "k.scene.yaml");
  EXPECT_DOUBLE_EQ(keyed.supply.feeder_far_flux_dt_safety, 0.05);
}

// simulate() checks the feeder at the fixed times k P / 20 from its clock start: a far-feeder
// stream (far_stream_yaml: P = 5.06 s, checks 0.253 s apart) killed between two checks (at
// 25.03 s, 0.9 of an interval past check 98) and resumed from its checkpoint checks at the same
// times, whatever step count the resumed run starts from; the continuation is bitwise, with
// rows fed after the resume.
TEST(FeedChecks, ResumeBetweenChecksIsBitwise) {
  Scene s = parse_scene(far_stream_yaml(0.64), "far_stream.scene.yaml");
  s.run.duration_s = 60.0;
  SimulationOptions so;
  so.threads = 1;
  const testing::ResumedRun r =
      testing::stop_and_resume(s, {.checkpoint_every_s = 25.03, .stop_after_s = 25.03}, so);
  EXPECT_GT(r.stopped["feeder"]["rows"].get<long>(), 2);
  EXPECT_GT(r.whole["feeder"]["rows"].get<long>(), r.stopped["feeder"]["rows"].get<long>() + 4);
  testing::expect_resumed_equal(
      r, {"/feeder/rows", "/floes", "/thickness_history", "/energy/kinetic_final_j", "/steps"});
}

// The pre-run's step, chosen without a probe Simulation: an auto step at min(dt_safety,
// far_flux_dt_safety) of the limit, bitwise the probe's min(scene dt, far_flux_dt_safety x
// limit) it replaced (the truth here: that formula on a Simulation of the scene); a given step
// where it is finer, else the pre-run's own. One period after the ramp is enough to read it.
TEST(FarFlux, PreRunStepIsTheFinerOfTheScenesAndItsOwn) {
  Scene s = parse_scene(far_stream_yaml(0.64), "far_stream.scene.yaml");
  s.wave.ramp_periods = 1.0;
  const double limit = Simulation(s).derived().limit.dt_limit_s;
  const double own = s.supply.feeder_far_flux_dt_safety * limit;
  for (double safety : {0.4, 0.1, 0.05}) {
    s.run.dt_safety = safety;
    const double probe = std::min(Simulation(s).derived().dt_s, own);
    EXPECT_EQ(far_feeder_flux(s, 0.0, 1.0).dt_s, probe) << "dt_safety " << safety;
  }
  s.run.dt_s = 0.5 * own;  // a given step finer than the pre-run's
  EXPECT_EQ(far_feeder_flux(s, 0.0, 1.0).dt_s, 0.5 * own);
  s.run.dt_s = 0.9 * limit;  // coarser: the pre-run's own
  EXPECT_EQ(far_feeder_flux(s, 0.0, 1.0).dt_s, own);
}

// The feeder study's dt check quarters the whole chain: the near run's step and the far_flux
// pre-run's own step (so the check covers the V the clock and stream are built on).
TEST(FarFlux, StudyQuarterStepQuartersThePreRunToo) {
  Scene near = parse_scene(with("gap_m: 50}", "gap_m: 50, drift: far_flux}"), "s.scene.yaml");
  const Scene q = quarter_step_scene(near);
  EXPECT_DOUBLE_EQ(q.run.dt_safety, 0.25 * near.run.dt_safety);
  EXPECT_DOUBLE_EQ(q.supply.feeder_far_flux_dt_safety, 0.025);
  EXPECT_NEAR(Simulation(q).derived().dt_s, 0.25 * Simulation(near).derived().dt_s, 1e-15);
  near.run.dt_s = 0.01;
  EXPECT_DOUBLE_EQ(*quarter_step_scene(near).run.dt_s, 0.0025);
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
      {"gap_m: 50", "gap_m: 50, drift: sideways", "supply.feeder.drift"},
      {"gap_m: 50", "gap_m: 50, drift: far_flux, drift_m_per_s: 0.3", "supply.feeder.drift"},
      {"follow: pile, gap_m: 50", "drift: far_flux", "supply.feeder.drift"},  // without follow
      {"gap_m: 50", "gap_m: 50, far_flux_dt_safety: 0.1", "supply.feeder.far_flux_dt_safety"},
      {"gap_m: 50", "gap_m: 50, drift: far_flux, far_flux_dt_safety: 0",
       "supply.feeder.far_flux_dt_safety"},
      {"gap_m: 50", "gap_m: 50, drift: far_flux, far_flux_dt_safety: 1.5",
       "supply.feeder.far_flux_dt_safety"},
      {"follow: pile, gap_m: 50", "far_flux_dt_safety: 0.1",
       "supply.feeder.far_flux_dt_safety"},                             // without follow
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
  wavetank::testing::write_text(dir.file("bad_drift.scene.yaml"),
                                with("gap_m: 50", "gap_m: 50, drift: far"));
  r = run_cli("twin " + dir.file("bad_drift.scene.yaml") + " -q");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("supply.feeder.drift"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bad_drift.scene.yaml"), std::string::npos) << r.err;
}

// ---- resume of a far_flux run: the pre-run's result is in the checkpoint ---------------------

// 64-bit FNV-1a (the published constants), the checkpoint's checksum over its two blocks: the
// test rewrites a checkpoint's probe block and must sign it again.
std::uint64_t fnv1a64(const std::string& a, const std::string& b) {
  std::uint64_t h = 14695981039346656037ull;
  for (const std::string* part : {&a, &b}) {
    for (unsigned char c : *part) {
      h ^= c;
      h *= 1099511628211ull;
    }
  }
  return h;
}

// The JSON of a run less what differs between an uninterrupted and a resumed run by design:
// the wall times and where V came from.
nlohmann::json without_wall_times(nlohmann::json j) {
  j.erase("wall_s");
  j["feeder"].erase("drift_measurement_wall_s");
  j["feeder"].erase("drift_from");
  return j;
}

// A far_flux near feeder killed 12 s past its clock start and resumed: the checkpoint holds the
// pre-run's result, so the resume takes V and t0 from it (feeder.drift_from "checkpoint": the
// pre-run did not run) and continues bitwise: its JSON is the uninterrupted run's but for the
// wall times, and the checkpoint it writes 24 s past t0 is byte for byte the uninterrupted
// run's. A checkpoint without that record (the format before it: the record cut off the probe
// block, re-signed) re-runs the pre-run (drift_from "pre_run") and is bitwise too; one whose
// t0 is not the scene's (the gap changed) is refused naming supply.feeder. Tiny: the stream
// scene with the pre-run at the scene's step (far_flux_dt_safety 1), 30 s past t0.
TEST(FarFlux, ResumeTakesThePreRunFromTheCheckpointAndIsBitwise) {
  Scene s = parse_scene(with("gap_m: 50}", "gap_m: 50, drift: far_flux, far_flux_dt_safety: 1}"),
                        "s.scene.yaml");
  s.run.duration_s = 1e4;
  const NearFeederClock clock = near_feeder_clock(s);
  s.run.duration_s = clock.start_s + 30.0;
  wavetank::testing::ScratchDir dir;
  SimulationOptions so;
  so.threads = 1;
  so.checkpoint_every_s = 12.0;
  SimulationOptions whole_o = so;
  whole_o.checkpoint_path = dir.file("whole.ckpt");
  const nlohmann::json whole = simulate(s, whole_o);
  SimulationOptions first = so;
  first.checkpoint_path = dir.file("part.ckpt");
  first.stop_after_s = clock.start_s + 12.0;
  const nlohmann::json part = simulate(s, first);
  const std::string part_bytes = wavetank::testing::read_text(first.checkpoint_path);
  SimulationOptions second = so;
  second.resume_path = first.checkpoint_path;
  second.checkpoint_path = dir.file("resumed.ckpt");
  const nlohmann::json resumed = simulate(s, second);

  EXPECT_EQ(whole["feeder"]["drift_from"], "pre_run");
  EXPECT_EQ(part["feeder"]["drift_from"], "pre_run");
  EXPECT_EQ(resumed["feeder"]["drift_from"], "checkpoint");
  EXPECT_EQ(resumed["feeder"]["drift_source"], "far_flux");
  EXPECT_GT(part["feeder"]["rows"].get<long>(), 2);
  EXPECT_GT(whole["feeder"]["rows"].get<long>(), part["feeder"]["rows"].get<long>() + 2);
  EXPECT_EQ(without_wall_times(whole), without_wall_times(resumed));
  EXPECT_EQ(resumed["feeder"]["far_flux"]["floe_steps"].get<std::int64_t>(),
            clock.far_flux.floe_steps);  // the pre-run's report, from the checkpoint
  const std::string whole_bytes = wavetank::testing::read_text(whole_o.checkpoint_path);
  EXPECT_FALSE(whole_bytes.empty());
  EXPECT_TRUE(whole_bytes == wavetank::testing::read_text(second.checkpoint_path));

  // The same checkpoint without the far_flux record: magic and name lines, the header (block
  // sizes and checksum), the simulation block, the probe block ending in the record (tag 1,
  // 7 doubles, 2 counts, the row times as a count and doubles).
  const std::size_t head = part_bytes.find('\n', part_bytes.find('\n') + 1) + 1;
  std::uint64_t header[3];
  std::memcpy(header, part_bytes.data() + head, sizeof header);
  const std::string body = part_bytes.substr(head + sizeof header, header[0]);
  std::string probes = part_bytes.substr(head + sizeof header + header[0], header[1]);
  const std::size_t record = 8 + 7 * 8 + 2 * 8 + 8 + 8 * clock.far_flux.row_times_s.size();
  ASSERT_GT(probes.size(), record);
  std::uint64_t tag = 0;
  std::memcpy(&tag, probes.data() + probes.size() - record, sizeof tag);
  ASSERT_EQ(tag, 1u);
  probes.resize(probes.size() - record);
  const std::uint64_t old_header[3] = {body.size(), probes.size(), fnv1a64(body, probes)};
  std::string old_format = part_bytes.substr(0, head);
  old_format.append(reinterpret_cast<const char*>(old_header), sizeof old_header);
  old_format += body + probes;
  wavetank::testing::write_text(dir.file("old.ckpt"), old_format);
  SimulationOptions third = so;
  third.resume_path = dir.file("old.ckpt");
  const nlohmann::json from_old = simulate(s, third);
  EXPECT_EQ(from_old["feeder"]["drift_from"], "pre_run");
  EXPECT_EQ(without_wall_times(whole), without_wall_times(from_old));

  Scene moved = s;
  moved.supply.feeder_gap_m = 60.0;
  SimulationOptions fourth = so;
  fourth.resume_path = first.checkpoint_path;
  try {
    simulate(moved, fourth);
    ADD_FAILURE() << "a checkpoint whose t0 is not the scene's was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "supply.feeder") << e.what();
    EXPECT_NE(std::string(e.what()).find("part.ckpt"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wavetank::twin
