// Contacts: rebound ratio = restitution over a range of stiffness and dt (spheres and
// rim-to-rim plates), Coulomb sliding stop distance, face-face stacking torque balance.

#include <gtest/gtest.h>

#include <cmath>

#include "scene_helpers.hpp"
#include "twin/contact_normal.hpp"
#include "twin/integrator.hpp"
#include "twin/simulation.hpp"

using namespace wavetank::twin;
using namespace wavetank::twin::testing;

namespace {

// Two equal floes approach head-on along x at +-v; returns (separation speed / approach speed).
// `gap_m` moves the first floe back, which shifts the first touch within a step.
double rebound(ShapeKind kind, double restitution, double stiffness, double dt_fraction,
               double gap_m = 0.0) {
  Scene s = basin(kind, 0.05, kind == ShapeKind::kSphere ? 0.05 : 0.006);
  dry(s);
  s.floes.restitution = restitution;
  s.floes.collision_time_s.reset();
  s.floes.stiffness_n_per_m = stiffness;
  s.run.dt_safety = dt_fraction;
  Simulation sim(s);
  const double v = 0.2;
  sim.add_floe({-0.03 - gap_m, 0, 0}, {v, 0, 0}, Eigen::Quaterniond::Identity());
  sim.add_floe({0.03, 0, 0}, {-v, 0, 0}, Eigen::Quaterniond::Identity());
  sim.compute_forces();
  bool touched = false;
  for (long i = 0; i < 1000000; ++i) {
    sim.step();
    const bool touching = sim.last_stats().contacts > 0;
    touched = touched || touching;
    if (touched && !touching) break;
  }
  const auto& f = sim.floes();
  return (f.v[1].x() - f.v[0].x()) / (2 * v);
}

}  // namespace

TEST(Contacts, DampingRatioFromRestitution) {
  // zeta(e) inverts e = exp(-zeta pi / sqrt(1 - zeta^2)) exactly.
  for (double e : {0.1, 0.25, 0.5, 0.9}) {
    const double z = damping_ratio_from_restitution(e);
    EXPECT_NEAR(std::exp(-z * 3.14159265358979323846 / std::sqrt(1 - z * z)), e, 1e-14);
  }
  EXPECT_EQ(damping_ratio_from_restitution(1.0), 0.0);
  EXPECT_EQ(damping_ratio_from_restitution(0.0), 1.0);
}

TEST(Contacts, ReboundRatioIsRestitutionOverStiffnessAndDt) {
  for (ShapeKind kind : {ShapeKind::kSphere, ShapeKind::kSquare}) {
    for (double e : {0.25, 0.7}) {
      for (double k : {1.0e3, 1.0e5}) {
        for (double fraction : {0.05, 0.2}) {
          const double measured = rebound(kind, e, k, fraction);
          // One touch phase: the dashpot switches on abruptly at first touch, inside a step, so
          // the impulse scatters with the touch time, first order in dt / t_c (the mean over
          // the phase is calibrated: next test). Before the calibration: 13 % of e at safety
          // 0.2 (~12 steps per contact) and 2 % at 0.05 for e = 0.25. Tolerance 0.7 x the
          // safety factor covers that line; docs/twin.md lists it as a known weakness.
          const double tol = 0.7 * fraction;
          EXPECT_NEAR(measured / e, 1.0, tol) << "shape " << static_cast<int>(kind) << " e " << e
                                              << " k " << k << " dt " << fraction;
        }
      }
    }
  }
}

TEST(Contacts, ReboundAveragedOverTheTouchPhaseIsRestitution) {
  // The damping ratio is calibrated on the 1-D discrete collision (integrator.hpp); here the
  // full 3-D simulation (contact geometry, Verlet step) of rim-to-rim plates and spheres must
  // rebound at e on average over 16 first-touch times spread over one step. Uncalibrated, the
  // mean is 6 % low at safety 0.4 (15 steps per collision) and 3 % low at 0.2. The discrete
  // rebound jumps by up to 1 % as a step more or less falls in the contact, and a 16-phase mean
  // of the +-5 % phase scatter leaves ~1 %: tolerance 2 %.
  for (ShapeKind kind : {ShapeKind::kSphere, ShapeKind::kSquare}) {
    for (double e : {0.25, 0.7}) {
      for (double fraction : {0.2, 0.4}) {
        Scene s = basin(kind, 0.05, kind == ShapeKind::kSphere ? 0.05 : 0.006);
        dry(s);
        s.floes.restitution = e;
        s.floes.collision_time_s.reset();
        s.floes.stiffness_n_per_m = 1.0e3;
        s.run.dt_safety = fraction;
        const double dt = Simulation(s).derived().dt_s;
        constexpr int kPhases = 16;
        double mean = 0.0;
        for (int p = 0; p < kPhases; ++p) {
          mean += rebound(kind, e, 1.0e3, fraction, 0.4 * dt * (p + 0.5) / kPhases) / kPhases;
        }
        EXPECT_NEAR(mean / e, 1.0, 0.02)
            << "shape " << static_cast<int>(kind) << " e " << e << " safety " << fraction;
      }
    }
  }
}

TEST(Contacts, DiscreteRestitutionConvergesToTheAnalyticValue) {
  // With the analytic damping ratio the discrete collision tends to e as dt -> 0 (second
  // order in the mean), and the calibrated ratio reproduces e at a coarse step.
  const double m = 0.01, k = 1.0e3, e = 0.25;
  const double zeta = damping_ratio_from_restitution(e);
  const double tc = 3.14159265358979323846 / std::sqrt(k / m * (1 - zeta * zeta));
  const double err_coarse = std::fabs(discrete_restitution(k, m, zeta, tc / 15) / e - 1);
  const double err_fine = std::fabs(discrete_restitution(k, m, zeta, tc / 60) / e - 1);
  EXPECT_GT(err_coarse, 0.02);
  EXPECT_LT(err_fine, err_coarse / 8);  // second order: 16 x less, 8 x allows the phase noise
  const double z = calibrated_damping_ratio(e, k, m, tc / 15);
  EXPECT_LT(z, zeta);
  // The discrete rebound is piecewise continuous in zeta (a step more or less in the contact
  // jumps it by up to 1 % at 64 phases): the bisection lands within a jump.
  EXPECT_NEAR(discrete_restitution(k, m, z, tc / 15) / e, 1.0, 0.01);
}

TEST(Contacts, SlidingFloeStopsAtTheCoulombDistance) {
  Scene s = basin(ShapeKind::kSquare, 0.05, 0.006);
  dry(s);
  s.floes.friction = 0.3;
  s.floes.restitution = 0.25;
  s.floes.collision_time_s.reset();
  s.floes.stiffness_n_per_m = 1.0e4;
  Simulation sim(s);
  // A long fixed plate underneath: the slider stays on it.
  sim.add_floe({0, 0, 0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), true);
  const double d = 0.006, v0 = 0.05;
  sim.add_floe({0, 0, d * 0.999}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  sim.compute_forces();
  while (sim.time_s() < 0.2) sim.step();  // settle on the plate
  const double x0 = sim.floes().x[1].x();
  sim.floes().v[1] = Eigen::Vector3d(v0, 0, 0);
  double stopped_at = 0.0;
  while (sim.time_s() < 1.0) {
    sim.step();
    if (sim.floes().v[1].x() <= 0.0) {
      stopped_at = sim.floes().x[1].x();
      break;
    }
  }
  const double truth = v0 * v0 / (2 * 0.3 * 9.81);  // 0.425 mm... x 1 = 0.42 mm at v0 5 cm/s
  // The tangential spring stretches by mu m g / k_t before slipping (0.28 mm / 1e3 ~ 1e-6 m
  // here) and the stop is detected within one step (v0 dt ~ 1e-5 m): 3 % of the distance.
  EXPECT_NEAR(stopped_at - x0, truth, 0.03 * truth);
}

TEST(Contacts, FaceToFaceStackHasNoSpuriousTorque) {
  // A plate resting off-centre on a fixed plate: the contact force must act at the overlap's
  // centroid, so the resting plate neither tips nor slides while its centre is over the base.
  Scene s = basin(ShapeKind::kSquare, 0.05, 0.006);
  dry(s);
  s.floes.friction = 0.5;
  s.floes.collision_time_s.reset();
  s.floes.stiffness_n_per_m = 1.0e4;
  Simulation sim(s);
  sim.add_floe({0, 0, 0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), true);
  sim.add_floe({0.015, 0.0, 0.006}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  sim.compute_forces();
  while (sim.time_s() < 1.0) sim.step();
  const Eigen::Vector3d axis = sim.floes().q[1].toRotationMatrix().col(2);
  EXPECT_GT(axis.z(), 0.99999);                    // not tipped (tilt < 0.26 degrees)
  EXPECT_NEAR(sim.floes().x[1].x(), 0.015, 1e-4);  // not slid
}
