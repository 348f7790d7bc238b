// The seeded pose perturbation of placed floes (supply.heave_jitter_m, supply.tilt_jitter_deg;
// src/twin/pose_jitter.*, docs/scenes.md): within its bounds and uniform as documented, seeded
// (the same seed gives the same bytes, another seed other bytes), absent = the placement of
// before (a closed cover exactly on its grid with level floes, every seed the same bytes), on
// the initial cover and on the fed rows, and validated where it enters.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "core/error.hpp"
#include "resume_helpers.hpp"
#include "scene_helpers.hpp"
#include "twin/pose_jitter.hpp"
#include "twin/scene.hpp"
#include "twin/simulation.hpp"
#include "twin/twin.hpp"

namespace wavetank::twin {
namespace {

// The angle of a turn (2 atan2(|v|, |w|): exact for small angles, unlike 2 acos w).
double turn_angle_rad(const Eigen::Quaterniond& q) {
  return 2.0 * std::atan2(q.vec().norm(), std::fabs(q.w()));
}

// The placed floes' state (position, velocity, attitude) as bytes: what the seed may change.
std::string floe_bytes(const Simulation& sim) {
  std::string out;
  const FloeArrays& f = sim.floes();
  auto put = [&](const double* p, int n) {
    out.append(reinterpret_cast<const char*>(p), n * sizeof(double));
  };
  for (std::size_t i = 0; i < f.size(); ++i) {
    put(f.x[i].data(), 3);
    put(f.v[i].data(), 3);
    put(f.q[i].coeffs().data(), 4);
  }
  return out;
}

// small_tank's strip (run 5's wave on the last metres before the barrier) shortened to 0.6 m,
// with a closed cover (C = 1 on its exact grid, 4 blocks across) and a closed-cover feeder:
// the tank presets' supply in small.
Scene closed_cover(unsigned seed, double heave_m, double tilt_rad) {
  Scene s = testing::small_tank();
  s.source = "closed_cover.scene.yaml";
  s.domain.x_min_m = 14.4;
  s.wave.amplitude_m = 0.025;
  s.supply.initial_concentration = 1.0;
  s.supply.initial_x_from_m = 14.45;
  s.supply.feeder_concentration = 1.0;
  s.supply.feeder_x_m = 14.45;
  s.supply.seed = seed;
  s.supply.heave_jitter_m = heave_m;
  s.supply.tilt_jitter_rad = tilt_rad;
  s.run.duration_s = 4.0;
  s.run.dt_safety = 0.4;
  validate_scene(s);
  return s;
}

// 2 % of the block's thickness: the tank presets' amplitude (docs/twin.md).
constexpr double kHeaveM = 0.02 * 0.006;
const double kTiltRad = std::asin(0.02 * 0.006 / 0.025);

TEST(PoseJitter, DrawsStayWithinTheBoundsAndAreUniform) {
  SupplySpec s;
  s.heave_jitter_m = 1e-4;
  s.tilt_jitter_rad = 5e-3;
  std::mt19937_64 rng(7);
  constexpr int kDraws = 20000;
  int heave_up = 0, inner = 0, first_quadrant = 0;
  double heave_max = 0.0, tilt_max = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const PoseJitter p = draw_pose_jitter(s, rng);
    ASSERT_LE(std::fabs(p.heave_m), s.heave_jitter_m);
    const double angle = turn_angle_rad(p.tilt);
    // The bound to the rounding of the quaternion's half-angle sine and cosine.
    ASSERT_LE(angle, s.tilt_jitter_rad * (1 + 1e-12));
    ASSERT_EQ(p.tilt.vec().z(), 0.0) << "the tilt axis is horizontal";
    heave_up += p.heave_m > 0 ? 1 : 0;
    inner += angle < s.tilt_jitter_rad / std::sqrt(2.0) ? 1 : 0;  // half the disc's area
    first_quadrant += p.tilt.vec().x() > 0 && p.tilt.vec().y() > 0 ? 1 : 0;
    heave_max = std::max(heave_max, std::fabs(p.heave_m));
    tilt_max = std::max(tilt_max, angle);
  }
  // Binomial fractions within 4 sd (sd = sqrt(p (1 - p) / n): 0.0035 at p = 1/2, 0.0031 at 1/4).
  EXPECT_NEAR(heave_up / double(kDraws), 0.5, 4 * 0.0035);
  EXPECT_NEAR(inner / double(kDraws), 0.5, 4 * 0.0035);
  EXPECT_NEAR(first_quadrant / double(kDraws), 0.25, 4 * 0.0031);
  // The draws reach the bounds (P(all 20000 below 0.999 of it) = 0.999^20000 ~ 2e-9).
  EXPECT_GT(heave_max, 0.999 * s.heave_jitter_m);
  EXPECT_GT(tilt_max, 0.999 * s.tilt_jitter_rad);
}

TEST(PoseJitter, ZeroAmplitudesDrawNothing) {
  SupplySpec s;  // the defaults: both 0
  std::mt19937_64 rng(11), untouched(11);
  const PoseJitter p = draw_pose_jitter(s, rng);
  EXPECT_EQ(p.heave_m, 0.0);
  EXPECT_EQ(p.tilt.coeffs(), Eigen::Quaterniond::Identity().coeffs());
  EXPECT_TRUE(rng == untouched);
  // One amplitude draws only its own numbers: heave one, tilt two.
  s.heave_jitter_m = 1e-4;
  draw_pose_jitter(s, rng);
  untouched.discard(1);
  EXPECT_TRUE(rng == untouched);
  s.heave_jitter_m = 0.0;
  s.tilt_jitter_rad = 1e-3;
  draw_pose_jitter(s, rng);
  untouched.discard(2);
  EXPECT_TRUE(rng == untouched);
}

TEST(PoseJitter, WithoutTheKeysTheClosedCoverIsTheExactGridAtEverySeed) {
  Simulation a(closed_cover(1, 0.0, 0.0)), b(closed_cover(2, 0.0, 0.0));
  a.place_initial_cover();
  b.place_initial_cover();
  ASSERT_EQ(a.floes().size(), 44u);  // 11 rows of 4
  const double z0 = a.shape().margin_m - a.derived().equilibrium_draft_m;
  for (std::size_t i = 0; i < a.floes().size(); ++i) {
    const long r = static_cast<long>(i) / 4, c = static_cast<long>(i) % 4;
    EXPECT_EQ(a.floes().x[i].x(), 14.45 + (r + 0.5) * 0.05) << i;
    EXPECT_EQ(a.floes().x[i].y(), (c + 0.5) * 0.05) << i;
    EXPECT_EQ(a.floes().x[i].z(), z0) << i;
    EXPECT_EQ(a.floes().q[i].coeffs(), Eigen::Quaterniond::Identity().coeffs()) << i;
  }
  // The seed has no room at C = 1: the floes do not depend on it (why the keys exist).
  EXPECT_EQ(floe_bytes(a), floe_bytes(b));
}

TEST(PoseJitter, ClosedCoverIsPerturbedWithinTheBoundsAndSeeded) {
  Simulation a(closed_cover(1, kHeaveM, kTiltRad));
  a.place_initial_cover();
  const double z0 = a.shape().margin_m - a.derived().equilibrium_draft_m;
  double heave_max = 0.0, tilt_max = 0.0;
  for (std::size_t i = 0; i < a.floes().size(); ++i) {
    const long r = static_cast<long>(i) / 4, c = static_cast<long>(i) % 4;
    // In the plane still the exact grid: the perturbation is out of the plane only.
    EXPECT_EQ(a.floes().x[i].x(), 14.45 + (r + 0.5) * 0.05) << i;
    EXPECT_EQ(a.floes().x[i].y(), (c + 0.5) * 0.05) << i;
    const double heave = a.floes().x[i].z() - z0;
    EXPECT_LE(std::fabs(heave), kHeaveM * (1 + 1e-9)) << i;  // z0's rounding
    EXPECT_LE(turn_angle_rad(a.floes().q[i]), kTiltRad * (1 + 1e-12)) << i;
    heave_max = std::max(heave_max, std::fabs(heave));
    tilt_max = std::max(tilt_max, turn_angle_rad(a.floes().q[i]));
  }
  // 44 draws each: the largest beyond half the bound (P(not) = 2^-44 for the heave, 4^-44 tilt).
  EXPECT_GT(heave_max, 0.5 * kHeaveM);
  EXPECT_GT(tilt_max, 0.5 * kTiltRad);
  // Neighbours touching rim to rim are moved apart, not into each other: a tilt lifts, lowers
  // or draws in a core edge, except that a corner may reach out by the second-order
  // (1 - cos tilt) x (corner radius 31 mm) = 0.36 um = 6e-5 d; the bound is 1e-4 d (200 seeds
  // measured: at most 8e-8 m).
  const std::string placed = floe_bytes(a);
  a.compute_forces();
  EXPECT_LT(a.last_stats().max_overlap_m, 1e-4 * 0.006);

  Simulation again(closed_cover(1, kHeaveM, kTiltRad)), other(closed_cover(2, kHeaveM, kTiltRad));
  again.place_initial_cover();
  other.place_initial_cover();
  EXPECT_EQ(floe_bytes(again), placed);
  EXPECT_NE(floe_bytes(other), placed);
}

TEST(PoseJitter, FedRowsArePerturbedWithinTheBounds) {
  for (const bool on : {false, true}) {
    Simulation sim(closed_cover(3, on ? kHeaveM : 0.0, on ? kTiltRad : 0.0));
    sim.feed();  // no floes yet: a row on the line at t = 0
    ASSERT_EQ(sim.floes().size(), 4u);
    const double z0 = sim.shape().margin_m - sim.derived().equilibrium_draft_m;
    double heave_max = 0.0;
    for (std::size_t i = 0; i < 4; ++i) {
      // At t = 0 the ramped wave is flat: the row enters at the still-water pose.
      const double heave = sim.floes().x[i].z() - z0;
      const double angle = turn_angle_rad(sim.floes().q[i]);
      if (on) {
        EXPECT_LE(std::fabs(heave), kHeaveM * (1 + 1e-9)) << i;
        EXPECT_LE(angle, kTiltRad * (1 + 1e-12)) << i;
      } else {
        EXPECT_EQ(heave, 0.0) << i;
        EXPECT_EQ(angle, 0.0) << i;
      }
      heave_max = std::max(heave_max, std::fabs(heave));
    }
    if (on) {
      EXPECT_GT(heave_max, 0.0);
    }
  }
}

TEST(PoseJitter, TheSeedMakesAnotherRunOnlyWithTheKeys) {
  SimulationOptions o;
  o.threads = 1;
  o.verbosity = Verbosity::kQuiet;
  auto history = [&](unsigned seed, bool on) {
    Scene s = closed_cover(seed, on ? kHeaveM : 0.0, on ? kTiltRad : 0.0);
    s.run.duration_s = 1.5;  // the probe reads the perturbed poses from the first sample on
    const nlohmann::json j = simulate(s, o);
    return j["thickness_history"]["h_m"].dump() + j["energy"].dump();
  };
  EXPECT_EQ(history(1, false), history(2, false));
  const std::string one = history(1, true);
  EXPECT_EQ(one, history(1, true));
  EXPECT_NE(one, history(2, true));
}

TEST(PoseJitter, ResumeAfterFedRowsIsBitwise) {
  // The generator is in the checkpoint: rows fed after a resume draw the poses the
  // uninterrupted run drew. The cover starts 0.15 m downwave of the feed line, so the feeder
  // keeps placing rows after the checkpoint (asserted: else the test could not fail).
  Scene s = closed_cover(5, kHeaveM, kTiltRad);
  s.supply.initial_x_from_m = 14.6;
  s.run.duration_s = 3.0;
  SimulationOptions quiet;
  quiet.threads = 1;
  quiet.verbosity = Verbosity::kQuiet;
  const testing::ResumedRun r =
      testing::stop_and_resume(s, {.checkpoint_every_s = 0.5, .stop_after_s = 1.0}, quiet);
  ASSERT_LT(r.stopped["feeder"]["rows"].get<long>(), r.whole["feeder"]["rows"].get<long>());
  testing::expect_resumed_equal(r, {"/feeder/rows", "/thickness_history", "/energy", "/profile"});
}

std::string scene_text(const std::string& supply, int layers = 1) {
  return "name: t\n"
         "domain: {x_min_m: 14.4, barrier_x_m: 15.0, width_m: 0.2, water_depth_m: 0.515}\n"
         "wave: {amplitude_m: 0.025, frequency_hz: 0.86}\n"
         "floes: {size_m: 0.05, thickness_m: 0.006}\n"
         "supply:\n"
         "  initial: {concentration: 1.0, x_from_m: 14.45, x_to_m: 15.0, layers: " +
         std::to_string(layers) + "}\n" + supply;
}

// The InputError's field (its file checked), or "" when the text parses.
std::string bad_field(const std::string& supply, int layers = 1) {
  try {
    parse_scene(scene_text(supply, layers), "bad.scene.yaml");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.scene.yaml") << supply;
    return e.field();
  }
  return "";
}

bool names(const std::string& field, const std::string& key) {
  return field.find(key) != std::string::npos;
}

TEST(PoseJitter, BadValuesNameTheKey) {
  const Scene ok =
      parse_scene(scene_text("  heave_jitter_m: 0.00012\n  tilt_jitter_deg: 0.275\n"), "ok");
  EXPECT_EQ(ok.supply.heave_jitter_m, 0.00012);
  EXPECT_DOUBLE_EQ(ok.supply.tilt_jitter_rad, 0.275 * std::numbers::pi / 180.0);
  const Scene absent = parse_scene(scene_text(""), "absent");
  EXPECT_EQ(absent.supply.heave_jitter_m, 0.0);
  EXPECT_EQ(absent.supply.tilt_jitter_rad, 0.0);
  // 0.0007 m: above a tenth of the 6 mm thickness.
  for (const char* v : {"-0.0001", ".nan", ".inf", "0.0007", "big"}) {
    EXPECT_TRUE(
        names(bad_field(std::string("  heave_jitter_m: ") + v + "\n"), "supply.heave_jitter_m"))
        << v;
  }
  // 1.5 degrees lifts a 5 cm block's edge by 0.65 mm, above a tenth of its thickness.
  for (const char* v : {"-0.1", "1.5", "90", ".nan"}) {
    EXPECT_TRUE(
        names(bad_field(std::string("  tilt_jitter_deg: ") + v + "\n"), "supply.tilt_jitter_deg"))
        << v;
  }
  // Stacked layers lie 1e-3 d apart: a perturbation would push them into each other.
  EXPECT_TRUE(names(bad_field("  heave_jitter_m: 0.0001\n", 2), "supply.heave_jitter_m"));
  EXPECT_TRUE(names(bad_field("  tilt_jitter_deg: 0.1\n", 2), "supply.tilt_jitter_deg"));
  EXPECT_EQ(bad_field("", 2), "");
}

}  // namespace
}  // namespace wavetank::twin
