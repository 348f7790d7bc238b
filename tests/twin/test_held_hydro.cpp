// Hydrodynamics every N steps (hydrodynamics.every_steps, docs/twin.md): the quadrature on the
// grid of step counts k N, the held load extrapolated linearly in between. Against the analytic
// heave and the extrapolation's predicted phase error, and the held state's bookkeeping (sorts,
// checkpoints, threads, bad input).

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "floe_experiments.hpp"
#include "order_helpers.hpp"
#include "resume_helpers.hpp"
#include "scene_helpers.hpp"
#include "twin/simulation.hpp"
#include "twin/twin.hpp"

using namespace wavetank::twin;
using namespace wavetank::twin::testing;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Undamped mid-plane heave (E = m v^2 / 2 + rho g A z^2 / 2 conserved by the exact motion)
// at dt with the loads every `every` steps: the energy's growth rate (1/s, a least-squares
// slope of ln E over [t_from, t_end]) and the mean period of the up-crossings.
struct Heave {
  double energy_rate_per_s, period_s, omega_rad_per_s;
};
Heave heave(double dt, int every, double t_end_s) {
  Scene s = mid_plane_heave(dt);
  s.hydro.every_steps = every;
  Simulation sim(s);
  sim.add_floe({0, 0, 0.005}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  sim.compute_forces();
  const double area = column_area_m2(sim, s.hydro.quadrature);
  const double m = sim.derived().mass.mass_kg, k = 1000 * 9.81 * area;
  double st = 0, se = 0, stt = 0, ste = 0, count = 0;
  std::vector<double> up;
  double z_prev = sim.floes().x[0].z(), t_prev = sim.time_s();
  while (sim.time_s() < t_end_s) {
    sim.step();
    const auto& f = sim.floes();
    const double z = f.x[0].z(), t = sim.time_s();
    if (z_prev < 0 && z >= 0) up.push_back(t_prev + (t - t_prev) * (-z_prev) / (z - z_prev));
    z_prev = z;
    t_prev = t;
    const double e = std::log(0.5 * m * f.v[0].squaredNorm() + 0.5 * k * z * z);
    st += t;
    se += e;
    stt += t * t;
    ste += t * e;
    ++count;
  }
  Heave h;
  h.energy_rate_per_s = (count * ste - st * se) / (count * stt - st * st);
  h.period_s = (up.back() - up.front()) / (up.size() - 1);
  h.omega_rad_per_s = std::sqrt(k / m);
  return h;
}

// The extrapolation's delay of the restoring force, as a phase: the load at step j of a hold of
// N (sigma = j / N) is F_k + sigma (F_k - F_{k-N}); for F ~ exp(i omega t) its phase lag behind
// the true force is (omega N dt)^3 (sigma^3 / 3 + sigma^2 / 2 + sigma / 6) to leading order,
// averaged over the hold's steps. A lag tau of the spring force grows the energy at omega^2 tau.
// Its in-phase error, a^2 (sigma / 2 + sigma^2 / 2), stiffens the spring: the period shortens by
// half the mean of that.
struct HoldPrediction {
  double energy_rate_per_s, period_ratio;
};
HoldPrediction predicted(double omega, double dt, int every) {
  const double a = omega * every * dt;
  double lag = 0.0, stiffening = 0.0;
  for (int j = 0; j < every; ++j) {
    const double sigma = static_cast<double>(j) / every;
    lag += sigma * sigma * sigma / 3 + sigma * sigma / 2 + sigma / 6;
    stiffening += sigma / 2 + sigma * sigma / 2;
  }
  lag *= a * a * a / every;  // radians
  stiffening *= a * a / every;
  return {omega * lag, 1.0 - 0.5 * stiffening};  // omega^2 x (lag / omega)
}

// The layered disc strip (three layers, bottom-layer drag, waves, a feeder; above the parallel
// threshold, so step() sorts) with friction and the loads every 4 steps.
Scene held_strip() {
  Scene s = layered_disc_strip();
  s.floes.friction = 0.3;
  s.hydro.every_steps = 4;
  return s;
}

}  // namespace

TEST(HeldHydro, UndampedHeaveKeepsItsPeriodAndGrowsAtThePredictedRate) {
  // omega = 14.6 rad/s, dt 2 ms: every 4 steps hold 0.117 rad, every 8 0.234 (the bound is 0.25).
  const double dt = 2e-3, t_end = 20.0;
  const Heave one = heave(dt, 1, t_end);
  const double period = 2 * kPi / one.omega_rad_per_s;
  // Every step: Verlet's energy error is bounded (no trend) and its period exact to 1e-3.
  EXPECT_LT(std::fabs(one.energy_rate_per_s), 2e-5);
  EXPECT_NEAR(one.period_s / period, 1.0, 1e-3);
  for (int every : {4, 8}) {
    const Heave held = heave(dt, every, t_end);
    const HoldPrediction p = predicted(held.omega_rad_per_s, dt, every);
    std::printf(
        "every %d (omega %.3f rad/s): energy rate %.4g /s (predicted %.4g), period / analytic "
        "%.6f (%.6f)\n",
        every, held.omega_rad_per_s, held.energy_rate_per_s, p.energy_rate_per_s,
        held.period_s / period, p.period_ratio);
    // The period shortens as predicted (-0.20 % at 4 steps, -0.97 % at 8; measured -0.21 %
    // and -0.91 %: the shift within 10 %, the next order's at 8).
    EXPECT_NEAR((1.0 - held.period_s / period) / (1.0 - p.period_ratio), 1.0, 0.1) << every;
    // The energy grows by the extrapolation's third-order lag, at its predicted rate (4 steps
    // 5.1e-3 /s, 8 steps 5.1e-2 /s; measured within 1 % and 3 %: allowed 10 %). A zero-order
    // hold's lag (N - 1) dt / 2 would grow it at omega^2 (N - 1) dt / 2 (0.64 /s at 4 steps);
    // the field scenes' heave damping (0.4 of critical, 2 zeta omega = 6.7 /s at 8.4 rad/s) is
    // three orders above the 4-step rate there.
    EXPECT_NEAR(held.energy_rate_per_s / p.energy_rate_per_s, 1.0, 0.1) << every;
  }
}

TEST(HeldHydro, TheDragReadsTheVelocityOfEveryStep) {
  // A floating plate drifting at 1 m/s through still water against form drag and the heave and
  // pitch damping, turned to -1 m/s at step 11 (three steps into a hold of 8), as a collision
  // would. The drag is taken every step at the velocity then, so the held run follows the
  // every-step run; only the pitch the drag's lever arm starts (the pressure loads' hold) differs.
  // A drag held with the pressure loads (session 18's hold) pushes the wrong way until the next
  // quadrature and extrapolates the turn's jump over the hold after it: 7e-4 m and 4e-4 m/s off
  // after 1 s, against 8e-18 m and 4e-17 m/s with the drag every step.
  auto run = [](int every) {
    Scene s = mid_plane_heave(2e-3);
    s.hydro.form_drag = 0.6;
    s.hydro.linear_damping = 0.4;
    s.hydro.every_steps = every;
    Simulation sim(s);
    sim.add_floe({0, 0, 0}, {1, 0, 0}, Eigen::Quaterniond::Identity());
    sim.compute_forces();
    for (int k = 0; k < 500; ++k) {
      if (k == 11) sim.floes().v[0].x() = -1.0;
      sim.step();
    }
    return sim.floes();
  };
  const FloeArrays one = run(1), held = run(8);
  const double dx = (one.x[0] - held.x[0]).norm(), dv = (one.v[0] - held.v[0]).norm();
  std::printf("after 1 s: |dx| %.3g m, |dv| %.3g m/s (x %.4f m)\n", dx, dv, one.x[0].x());
  EXPECT_LT(one.x[0].x(), -0.2) << "the turned plate drifts back";
  EXPECT_LT(dx, 1e-6);
  EXPECT_LT(dv, 1e-6);
}

TEST(HeldHydro, TheDragReadsTheWaterOfEveryStep) {
  // A disc kept 0.5 m under water by a body force that cancels its weight, buoyancy and
  // Froude-Krylov off, carried by the form drag and the linear damping alone in a wave (A 0.1 m,
  // 0.5 Hz, 10 m deep: the orbital velocity ~0.19 m/s there). With no pressure load, all a hold
  // keeps is the wet state, and under water that is the whole disc, the same every step: so the
  // held run follows the every-step run to rounding when the drag reads the water at the held
  // centre every step: 3e-18 m off after 4 s. The water of the last quadrature's instant (1.5
  // steps late on average) puts it 2.3e-4 m off (measured with such a hold).
  auto run = [](int every) {
    Scene s = basin(ShapeKind::kDisc, 1.0, 0.167);
    s.wave.amplitude_m = 0.1;
    s.wave.frequency_hz = 0.5;
    s.wave.ramp_periods = 1.0;
    s.hydro.buoyancy = false;
    s.hydro.froude_krylov = false;
    s.hydro.form_drag = 0.6;
    s.hydro.linear_damping = 0.4;
    s.floes.collision_time_s.reset();
    s.floes.stiffness_n_per_m = 1.0;  // a lone floe: keep the contact limit out of the way
    s.run.dt_s = 2e-3;
    s.hydro.every_steps = every;
    Simulation sim(s);
    sim.set_body_force_n({0, 0, sim.derived().mass.mass_kg * s.run.gravity_m_per_s2});
    sim.add_floe({0, 0, -0.5}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
    sim.compute_forces();
    for (int k = 0; k < 2000; ++k) sim.step();
    return sim.floes();
  };
  const FloeArrays one = run(1), held = run(4);
  const double dx = (one.x[0] - held.x[0]).norm(), dv = (one.v[0] - held.v[0]).norm();
  std::printf("after 4 s: |dx| %.3g m, |dv| %.3g m/s (moved %.4f m)\n", dx, dv,
              (one.x[0] - Eigen::Vector3d(0, 0, -0.5)).norm());
  EXPECT_GT((one.x[0] - Eigen::Vector3d(0, 0, -0.5)).norm(), 0.05) << "the wave carries it";
  EXPECT_LT(dx, 1e-12);
  EXPECT_LT(dv, 1e-12);
}

TEST(HeldHydro, AFloeInContactHoldsLikeAFreeOne) {
  // Two discs pressed against the barrier by a body force, touching each other at every pass,
  // in a wave, and a third disc floating free far from them. With the loads every 4 steps every
  // floe holds its pressure loads, touching or not (a contact rule taking the quadrature every
  // step for touching floes cost most of the hold's saving in a pile, where 65 % of the floes
  // touch, and moved the piles' h_eq by ~1 %: docs/performance.md 10a, 10b): each run differs
  // from every step, by the hold's error only.
  auto run = [](int every) {
    Scene s = basin(ShapeKind::kDisc, 1.0, 0.167);
    s.wave.amplitude_m = 0.01;
    s.wave.frequency_hz = 0.5;
    s.domain.sides = SideBoundary::kPeriodic;
    s.hydro.every_steps = every;
    Simulation sim(s);
    sim.set_body_force_n({400.0, 0, 0});  // far above the wave's push (~10 N)
    sim.add_floe({19.5001, 0, 0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
    sim.add_floe({18.5002, 0, 0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
    sim.add_floe({-10.0, 0, 0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
    sim.compute_forces();
    int lost = -1;  // the first step after which the pair did not touch, or the lone disc did
    for (int k = 0; k < 400; ++k) {
      sim.step();
      const FloeArrays& f = sim.floes();
      const bool as_set = f.in_contact[0] && f.in_contact[1] && !f.in_contact[2];
      if (!as_set && lost < 0) lost = k;
    }
    EXPECT_EQ(lost, -1) << "every " << every;
    return sim.floes();
  };
  const FloeArrays one = run(1), held = run(4);
  for (int i : {0, 1, 2}) {
    EXPECT_NE(one.x[i], held.x[i]) << i << ": its loads were held";
    // ... by the hold's error: the discs were placed 7 cm above their draft and heave by that.
    EXPECT_LT((one.x[i] - held.x[i]).norm(), 1e-4) << i;
  }
}

TEST(HeldHydro, SortCarriesTheHeldLoads) {
  // A sort every 10 steps against the identity order: only rounding may differ (as
  // FloeOrder.SortedRunAgreesWithTheIdentityOrderToRounding); a held load left on the wrong
  // floe moves floes by its force x dt^2 / m, far above 1e-12 m.
  auto final_state = [](bool sort) {
    Simulation sim(held_strip());
    sim.set_spatial_sort(sort);
    sim.place_initial_cover();
    sim.compute_forces();
    run_with_feeds(sim, 62, 10);
    return sim;
  };
  const Simulation a = final_state(true);
  const Simulation b = final_state(false);
  ASSERT_EQ(a.floes().size(), b.floes().size());
  const ByIdDifference d = difference_by_id(a, b);
  EXPECT_GT(d.reordered, static_cast<long>(a.floes().size()) / 2) << "the sort did reorder";
  EXPECT_LT(d.dx_m, 1e-12);
  EXPECT_LT(d.dv_m_per_s, 1e-10);
}

TEST(HeldHydro, ACheckpointInsideAHoldContinuesBitwiseAtAnyThreadCount) {
  // Checkpoint at step 30 (2 steps into a hold of 4), after sorts at 0 and 20; both go on past
  // the sort at 40 and two grid steps to step 60: the same bytes, on 1 and on 2 threads; with
  // added mass too (the held effective masses).
  for (const double heave_added_mass : {0.0, 1.0}) {
    SCOPED_TRACE(heave_added_mass);
    Scene s = held_strip();
    s.hydro.added_mass_heave = heave_added_mass;
    const Continued one = continued_after_checkpoint(s, 1);
    const Continued two = continued_after_checkpoint(s, 2);
    EXPECT_TRUE(one.state == two.state) << "the 2-thread state differs from the 1-thread state";
  }
}

TEST(HeldHydro, HoldsChangeTheRunOnlyByTheHoldsError) {
  // The same strip with the loads every step and every 4: not the same run (the held loads
  // differ from the quadrature by the extrapolation's error), but within that error after 60
  // steps (~0.2 s): 1e-4 m, against the floes' ~1e-2 m motion over them.
  auto final_state = [](int every) {
    Scene s = held_strip();
    s.hydro.every_steps = every;
    Simulation sim(s);
    sim.place_initial_cover();
    sim.compute_forces();
    run_with_feeds(sim, 60, 200);
    return sim;
  };
  const Simulation a = final_state(1), b = final_state(4);
  ASSERT_EQ(a.floes().size(), b.floes().size());
  const std::vector<std::size_t> ia = a.index_by_id(), ib = b.index_by_id();
  double dx = 0.0;
  for (std::size_t id = 0; id < ia.size(); ++id) {
    dx = std::max(dx, (a.floes().x[ia[id]] - b.floes().x[ib[id]]).norm());
  }
  EXPECT_GT(dx, 0.0) << "the holds changed nothing: were they applied?";
  EXPECT_LT(dx, 1e-4);
}

TEST(HeldHydro, TheRunReportsItsHoldAndResumesBitwise) {
  Scene s = small_tank();
  s.hydro.every_steps = 4;
  const ResumedRun r = stop_and_resume(s, {.checkpoint_every_s = 0.25, .stop_after_s = 1.3});
  EXPECT_EQ(r.whole["settings"]["hydro_every_steps"], 4);
  expect_resumed_equal(r, {"/thickness_history", "/profile", "/steps", "/force_balance",
                           "/equilibrium_thickness_m"});
}

TEST(HeldHydro, BadHoldsAreRefusedNamingTheKey) {
  // Out of range in the scene file.
  const std::string base =
      "domain: {x_min_m: 14.2, barrier_x_m: 15.0, width_m: 0.2, water_depth_m: 0.515}\n"
      "wave: {height_m: 0.04, frequency_hz: 0.86}\n"
      "floes: {shape: disc, size_m: 0.05, thickness_m: 0.006}\n";
  auto refused = [&](const std::string& hydro) {
    return refused_field(base + "hydrodynamics: {" + hydro + "}\n", "s.yaml");
  };
  for (const char* bad : {"every_steps: 0", "every_steps: 65", "every_steps: 1.5"}) {
    EXPECT_EQ(refused(bad).rfind("hydrodynamics.every_steps", 0), 0u)
        << bad << ": " << refused(bad);
  }
  EXPECT_EQ(refused("every_steps: 4"), "");
  // A hold beyond 0.25 rad of the heave at this step: 14.6 rad/s x 20 x 2 ms = 0.58 rad.
  Scene s = mid_plane_heave(2e-3);
  s.hydro.every_steps = 20;
  try {
    Simulation sim(s);
    ADD_FAILURE() << "a 0.58 rad hold was accepted";
  } catch (const wavetank::InputError& e) {
    EXPECT_EQ(e.field(), "hydrodynamics.every_steps");
    EXPECT_NE(std::string(e.what()).find("at most 8"), std::string::npos) << e.what();
  }
  // A checkpoint of one hold is not resumed under another.
  Scene held = held_strip();
  Simulation a(held);
  a.place_initial_cover();
  a.compute_forces();
  a.step();
  held.hydro.every_steps = 1;
  Simulation b(held);
  try {
    b.deserialize(a.serialize());
    ADD_FAILURE() << "a held checkpoint was resumed every step";
  } catch (const wavetank::InputError& e) {
    EXPECT_EQ(e.field(), "hydrodynamics.every_steps");
  }
  // Nor one of an older held layout (session 18's held the drag too, session 19's took the
  // quadrature every step in contact; the layout tag 4 after N now). The held state is the
  // checkpoint's tail: per floe f, tau, df, dtau, the step of the last quadrature and the wet
  // geometry (volume, wetted area, centre offset: 5 doubles; no added mass here).
  std::string bytes = a.serialize();
  const std::size_t per_floe = 4 * 3 * sizeof(double) + sizeof(long) + 5 * sizeof(double);
  const std::size_t tag = bytes.size() - a.floes().size() * per_floe - sizeof(std::uint32_t);
  std::uint32_t every = 0, layout = 0;
  std::memcpy(&every, bytes.data() + tag - sizeof every, sizeof every);
  std::memcpy(&layout, bytes.data() + tag, sizeof layout);
  ASSERT_EQ(every, 4u);
  ASSERT_EQ(layout, 4u);
  for (const std::uint32_t old_layout : {1u, 3u}) {
    std::memcpy(bytes.data() + tag, &old_layout, sizeof old_layout);
    held.hydro.every_steps = 4;
    Simulation c(held);
    try {
      c.deserialize(bytes);
      ADD_FAILURE() << "a checkpoint of held layout " << old_layout << " was resumed";
    } catch (const wavetank::InputError& e) {
      EXPECT_EQ(e.field(), "hydrodynamics.every_steps");
      EXPECT_NE(std::string(e.what()).find("older wavetank"), std::string::npos) << e.what();
    }
  }
}
