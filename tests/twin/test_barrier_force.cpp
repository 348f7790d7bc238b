// The force-balance probes (docs/twin.md "Force balance"): the x force the floes exert on the
// barrier (Newton's third law against a known applied force) and the pile's porosity (against
// the closed-form volume and vertical cross-section of rounded squares).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "resume_helpers.hpp"
#include "scene_helpers.hpp"
#include "twin/probes.hpp"
#include "twin/simulation.hpp"
#include "twin/twin.hpp"

namespace wavetank::twin {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSize = 0.05, kThick = 0.006;  // the tank's blocks
constexpr double kBarrier = 15.0, kWidth = 4 * kSize;

// A calm tank strip at the barrier: four blocks across a periodic width, run 5's depth.
Scene calm_strip() {
  Scene s = testing::basin(ShapeKind::kSquare, kSize, kThick);
  s.domain.x_min_m = 14.0;
  s.domain.barrier_x_m = kBarrier;
  s.domain.width_m = kWidth;
  s.domain.water_depth_m = 0.515;
  s.floes.collision_time_s = 0.015;
  s.hydro.quadrature = 1;
  return s;
}

// Closed forms of the rounded square (core side L - d swept by a ball of radius d/2): volume,
// and the area of its vertical section through the core along x.
double block_volume() {
  const double r = 0.5 * kThick, core = kSize - kThick;
  return core * core * kThick + 4.0 * core * 0.5 * kPi * r * r + 4.0 / 3.0 * kPi * r * r * r;
}
double block_section_area() {
  const double r = 0.5 * kThick;
  return (kSize - kThick) * kThick + kPi * r * r;
}

// Mean barrier force (N) over `average_s` after `settle_s` of simulated time.
double mean_barrier_force_n(Simulation& sim, double settle_s, double average_s) {
  sim.compute_forces();
  while (sim.time_s() < settle_s) sim.step();
  double sum = 0.0;
  long n = 0;
  while (sim.time_s() < settle_s + average_s) {
    sim.step();
    sum += sim.last_stats().barrier_force_n;
    ++n;
  }
  return sum / n;
}

TEST(BarrierForce, StaticPilePushedByAKnownForceLoadsTheBarrierWithItAll) {
  // Three rows of four blocks against the barrier and four more on the second row, each pushed
  // downwave by a constant 0.02 N (15 % of its weight) in calm water. At rest nothing else
  // acts along x (buoyancy is vertical, drag and damping vanish with the velocity, the pair
  // forces cancel, the upwave wall is 0.85 m away), so the barrier carries the whole push:
  // N x 0.02 N (Newton's third law). Tolerance 0.1 % (measured 0.015 %): the settling motion left
  // after 4 s (the dashpots and the damping ring it down).
  const Scene s = calm_strip();
  Simulation sim(s);
  const double z0 = sim.shape().margin_m - sim.derived().equilibrium_draft_m;
  int floes = 0;
  for (int row = 0; row < 3; ++row) {
    for (int c = 0; c < 4; ++c) {
      const double x = kBarrier - 0.5 * kSize - row * 1.01 * kSize, y = (c + 0.5) * kSize;
      sim.add_floe({x, y, z0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
      ++floes;
      if (row == 1) {
        sim.add_floe({x, y, z0 + 1.01 * kThick}, Eigen::Vector3d::Zero(),
                     Eigen::Quaterniond::Identity());
        ++floes;
      }
    }
  }
  const double push_n = 0.02;
  sim.set_body_force_n({push_n, 0.0, 0.0});
  const double f = mean_barrier_force_n(sim, 4.0, 1.0);
  EXPECT_NEAR(f, floes * push_n, 1e-3 * floes * push_n);
  // The contact force across a section carries the push on every floe upwave of it (by
  // centre, at the settled state): sections every half block over the 3 rows.
  std::vector<double> across(6, 0.0);
  add_compression(sim, kBarrier, 0.5 * kSize, across);
  for (std::size_t k = 0; k < across.size(); ++k) {
    const double section = kBarrier - (k + 1) * 0.5 * kSize;
    int upwave = 0;
    for (const Eigen::Vector3d& x : sim.floes().x) upwave += x.x() < section ? 1 : 0;
    EXPECT_NEAR(across[k], upwave * push_n, 1e-3 * floes * push_n) << "section " << section;
  }
  // Pushed the other way, the pile leaves the barrier: no force on it.
  sim.set_body_force_n({-push_n, 0.0, 0.0});
  EXPECT_EQ(mean_barrier_force_n(sim, sim.time_s() + 1.0, 0.5), 0.0);
}

TEST(BarrierForce, ImpactOnTheBarrierCarriesTheFloesMomentumChange) {
  // A block hits the barrier at 5 cm/s and rebounds. With drag off nothing else acts along x
  // (calm water: buoyancy vertical; the linear damping is heave and pitch/roll), so in velocity
  // Verlet the barrier force summed over the contact's steps times dt is exactly the momentum
  // change m (v_in - v_out) (the half kicks at the contact's first and last force evaluations
  // add up to whole ones). Tolerance: rounding. This counts the dashpot's pull at the end too.
  Scene s = calm_strip();
  s.hydro.form_drag = 0.0;
  s.hydro.skin_drag = 0.0;
  Simulation sim(s);
  const double z0 = sim.shape().margin_m - sim.derived().equilibrium_draft_m;
  sim.add_floe({kBarrier - 0.5 * kSize - 0.005, 0.1, z0}, {0.05, 0.0, 0.0},
               Eigen::Quaterniond::Identity());
  sim.compute_forces();
  const double dt = sim.derived().dt_s, m = sim.derived().mass.mass_kg;
  double v_in = 0.0, impulse = 0.0;
  bool touched = false;
  for (long step = 0; step < 100000; ++step) {
    const double v_before = sim.floes().v[0].x();
    sim.step();
    const double f = sim.last_stats().barrier_force_n;
    if (f != 0.0 && !touched) {
      touched = true;
      v_in = v_before;
    }
    impulse += f * dt;
    if (touched && f == 0.0) break;
  }
  ASSERT_TRUE(touched);
  const double v_out = sim.floes().v[0].x();
  EXPECT_LT(v_out, 0.0);  // rebounded
  EXPECT_NEAR(impulse, m * (v_in - v_out), 1e-9 * m * v_in);
  // Restitution 0.25 (calibrated to the step, within its +-5 % touch-phase scatter).
  EXPECT_NEAR(-v_out / v_in, 0.25, 0.25 * 0.1);
}

TEST(BarrierForce, LoneFloeInCalmWaterLeavesNoForceOnTheBarrierAndTheJsonReportsIt) {
  // A block thrown at the barrier from 5 mm away at 5 cm/s: it hits at once and drifts off
  // after the rebound. The history's first samples carry the impact (its impulse over the
  // 0.5 s sample interval and the 0.2 m width: (1 + e) m v / 0.5 s / 0.2 m ~ 8 mN/m); over the
  // plateau window (the last quarter of 4 s) the barrier carries nothing.
  Scene s = calm_strip();
  s.run.duration_s = 4.0;
  s.probes.points = 100;
  s.probes.x_from_m = 14.0;
  s.probes.x_to_m = kBarrier;
  PlacedFloe p;
  p.x_m = kBarrier - 0.5 * kSize - 0.005;
  p.y_m = 0.1;
  p.vx_m_per_s = 0.05;
  p.z_m = Simulation(s).shape().margin_m - Simulation(s).derived().equilibrium_draft_m;
  s.supply.placed.push_back(p);
  SimulationOptions o;
  o.threads = 1;
  o.verbosity = Verbosity::kQuiet;
  const nlohmann::json j = simulate(s, o);
  const auto& hist = j["barrier_force_history"]["f_n_per_m"];
  ASSERT_EQ(hist.size(), j["thickness_history"]["t_s"].size());
  const double m = j["settings"]["floe_mass_kg"].get<double>();
  const double expected = 1.25 * m * 0.05 / 0.5 / kWidth;
  EXPECT_NEAR(hist[0].get<double>(), expected, 0.15 * expected);  // drag slows it a little
  EXPECT_EQ(j["barrier_force_n_per_m"].get<double>(), 0.0);
  EXPECT_EQ(j["force_balance"]["barrier_force_n_per_m"].get<double>(), 0.0);
  EXPECT_TRUE(j["pile_porosity"].is_number());
}

TEST(BarrierForce, CheckpointResumeMidIntervalIsBitwise) {
  // The running sum since the last thickness sample is in the checkpoint: a kill between
  // samples (samples every 0.25 s, the checkpoint at 0.6 s) resumes to the same history. The
  // closed cover leans on the barrier from ~0.3 s to ~1 s (then the wave pulls it off), so the
  // interval the checkpoint splits carries force (asserted: else the test could not fail).
  Scene s = testing::small_tank();
  s.name = "barrier_resume";
  s.supply.initial_concentration = 1.0;  // closed rows: the last one touches the barrier
  s.run.duration_s = 1.5;
  const testing::ResumedRun r =
      testing::stop_and_resume(s, {.checkpoint_every_s = 0.3, .stop_after_s = 0.6});
  const auto& t = r.whole["barrier_force_history"]["t_s"];
  const auto& f = r.whole["barrier_force_history"]["f_n_per_m"];
  std::size_t split = 0;
  while (split < t.size() && t[split].get<double>() < 0.6) ++split;
  ASSERT_LT(split, t.size());
  EXPECT_GT(f[split].get<double>(), 0.0);
  testing::expect_resumed_equal(r, {"/barrier_force_history", "/force_balance", "/contacts"});
}

// Porosity of a block arrangement at rest, measured on the raw (unsmoothed) profile along the
// four probe lines (each through a column of block centres) over [x_from, barrier].
double porosity_of(const std::vector<Eigen::Vector3d>& centres, double x_from) {
  const Scene s = calm_strip();
  Simulation sim(s);
  for (const Eigen::Vector3d& c : centres)
    sim.add_floe(c, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  const Profile p = thickness_profile(sim, 20001, x_from - 0.05, kBarrier, 0.0, 4);
  return pile_porosity(sim, p, x_from, kBarrier);
}

TEST(PilePorosity, ClosedLayerAndGappedStackMatchTheBlocksClosedForms) {
  // Along a line through the core the profile's integral over one block is its vertical
  // section a = (L - d) d + pi d^2 / 4, so a closed layer (rows touching) has porosity
  // 1 - V / (L a): only the rounded side rims are void (2.7 %). A two-layer column whose upper
  // block floats a gap of d above the lower one (centres 2d apart) spans
  // (L - d)(2d + d) + rims = L (2d) + a, porosity 1 - 2V / (L (2 L d + a)) = 36 %.
  // Tolerance 2e-4: the trapezoid rule on 20001 points over the rims' square-root ends.
  std::vector<Eigen::Vector3d> layer, stack;
  for (int c = 0; c < 4; ++c) {
    const double y = (c + 0.5) * kSize;
    for (int row = 0; row < 3; ++row) layer.push_back({kBarrier - (row + 0.5) * kSize, y, 0.0});
    stack.push_back({kBarrier - 0.5 * kSize, y, 0.0});
    stack.push_back({kBarrier - 0.5 * kSize, y, 2.0 * kThick});
  }
  const double v = block_volume(), a = block_section_area();
  EXPECT_NEAR(porosity_of(layer, kBarrier - 3 * kSize), 1.0 - v / (kSize * a), 2e-4);
  EXPECT_NEAR(porosity_of(stack, kBarrier - kSize),
              1.0 - 2.0 * v / (kSize * (2.0 * kSize * kThick + a)), 2e-4);
  // A range with no floe encloses no volume.
  const Simulation empty(calm_strip());
  const Profile none = thickness_profile(empty, 11, 14.0, kBarrier, 0.0, 4);
  EXPECT_TRUE(std::isnan(pile_porosity(empty, none, 14.0, kBarrier)));
}

TEST(BarrierForce, CompressionAndContactFlagsComeFromTheTouchingPairsInPairOrder) {
  // The same pile as above, mid-settling (many contacts open and close): the touching list is
  // exactly the listed pairs the narrow phase, called here on every one at the step's poses,
  // finds touching, in pair order (the contact pass skips pairs its separation certificates
  // prove apart: none of those may be missing); the compression profile equals the sum over
  // every listed pair skipping the others (the same order: bitwise); a floe is in contact
  // exactly when a touching pair holds it.
  const Scene s = calm_strip();
  Simulation sim(s);
  const double z0 = sim.shape().margin_m - sim.derived().equilibrium_draft_m;
  for (int row = 0; row < 3; ++row) {
    for (int c = 0; c < 4; ++c) {
      const double x = kBarrier - 0.5 * kSize - row * 1.01 * kSize, y = (c + 0.5) * kSize;
      sim.add_floe({x, y, z0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
      sim.add_floe({x + 0.3 * kSize, y, z0 + 1.01 * kThick}, Eigen::Vector3d::Zero(),
                   Eigen::Quaterniond::Identity());
    }
  }
  sim.set_body_force_n({0.02, 0.0, 0.0});
  sim.compute_forces();
  const std::vector<Eigen::Vector3d> samples = core_boundary_samples(sim.shape(), 16);
  long checked = 0;
  for (int step = 0; step < 400; ++step) {
    sim.step();
    if (step % 40 != 39) continue;
    // The truth: the narrow phase on every listed pair, j at its nearest periodic image.
    std::vector<unsigned char> active(sim.pairs().size(), 0);
    std::vector<std::uint32_t> flagged;
    for (std::uint32_t p = 0; p < sim.pairs().size(); ++p) {
      const PairEntry& e = sim.pairs()[p];
      Eigen::Vector3d d = sim.floes().x[e.j] - sim.floes().x[e.i];
      if (std::fabs(d.y()) >= 0.5 * kWidth) d.y() -= kWidth * std::round(d.y() / kWidth);
      const Pose a = sim.pose(e.i);
      const Pose b{a.x + d, sim.pose(e.j).r};
      if (contact_between(sim.shape(), samples, a, b).touching) {
        active[p] = 1;
        flagged.push_back(p);
      }
    }
    ASSERT_EQ(sim.touching_pairs(), flagged) << "step " << step;
    EXPECT_EQ(static_cast<long>(flagged.size()), sim.last_stats().contacts);
    checked += static_cast<long>(flagged.size());
    std::vector<unsigned char> held(sim.floes().size(), 0);
    for (const std::uint32_t p : flagged) held[sim.pairs()[p].i] = held[sim.pairs()[p].j] = 1;
    EXPECT_EQ(held, sim.floes().in_contact) << "step " << step;
    // The profile as a loop over every listed pair (the form before the touching list).
    std::vector<double> expected(6, 0.0), got(6, 0.0);
    const auto& x = sim.floes().x;
    const double spacing = 0.5 * kSize;
    for (std::size_t p = 0; p < sim.pairs().size(); ++p) {
      if (!active[p]) continue;
      const double xi = x[sim.pairs()[p].i].x(), xj = x[sim.pairs()[p].j].x();
      if (xi == xj) continue;
      const double fx = xj > xi ? sim.pair_forces()[p].x() : -sim.pair_forces()[p].x();
      const double lo = std::min(xi, xj), hi = std::max(xi, xj);
      for (long k = 1; k <= 6; ++k) {
        const double section = kBarrier - k * spacing;
        if (lo < section && section <= hi) expected[k - 1] += fx;
      }
    }
    add_compression(sim, kBarrier, spacing, got);
    for (std::size_t k = 0; k < 6; ++k) EXPECT_EQ(got[k], expected[k]) << "section " << k;
  }
  EXPECT_GT(checked, 100);  // the checks saw a pile in contact, not an empty list
}

}  // namespace
}  // namespace wavetank::twin
