// Contacts: rebound ratio = restitution over a range of stiffness and dt (spheres and
// rim-to-rim plates), Coulomb sliding stop distance, face-face stacking torque balance.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "floe_experiments.hpp"
#include "plate_poses.hpp"
#include "scene_helpers.hpp"
#include "twin/contact_normal.hpp"
#include "twin/core_penetration.hpp"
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

namespace {

// The rebound ratio averaged over 16 first-touch times spread over 0.4 of a step (k_n 1 kN/m,
// dt = fraction x the stability limit), for plates and discs of 5 cm x 6 mm and 5 cm spheres.
double phase_averaged_rebound(ShapeKind kind, double e, double fraction) {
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
  return mean;
}

}  // namespace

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
        EXPECT_NEAR(phase_averaged_rebound(kind, e, fraction) / e, 1.0, 0.02)
            << "shape " << static_cast<int>(kind) << " e " << e << " safety " << fraction;
      }
    }
  }
}

TEST(Contacts, DiscReboundAveragedOverTheTouchPhaseIsRestitution) {
  // The same 16-phase mean for rounded discs meeting rim to rim: the exact disc-disc path
  // (normal, overlap, force point) in the full 3-D step; same tolerance as above.
  for (double e : {0.25, 0.7}) {
    for (double fraction : {0.2, 0.4}) {
      EXPECT_NEAR(phase_averaged_rebound(ShapeKind::kDisc, e, fraction) / e, 1.0, 0.02)
          << "e " << e << " safety " << fraction;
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

namespace {

// A 5 cm floe resting off-centre on a fixed one of the same shape (floe_experiments.hpp): the
// contact force must act at the overlap's centroid, so the resting floe neither tips nor slides.
void expect_off_centre_stack_rests(ShapeKind shape) {
  const Resting r = rest_off_centre(shape);
  EXPECT_GT(r.axis_z, 0.99999);     // not tipped (tilt < 0.26 degrees)
  EXPECT_NEAR(r.x_m, 0.015, 1e-4);  // not slid
}

}  // namespace

TEST(Contacts, FaceToFaceStackHasNoSpuriousTorque) {
  expect_off_centre_stack_rests(ShapeKind::kSquare);
}

// ---- Disc-disc distance against an independent truth (any poses, degenerate ones included).

namespace {

// Distance from a point to a flat disc of radius a (pose q): in-plane overshoot and height.
double point_to_disc(const Eigen::Vector3d& p, const Pose& q, double a) {
  const Eigen::Vector3d l = q.r.transpose() * (p - q.x);
  return std::hypot(std::max(0.0, std::hypot(l.x(), l.y()) - a), l.z());
}

template <class F>
double golden_min(F f, double lo, double hi, int iterations) {
  constexpr double kInvPhi = 0.6180339887498949;
  double c = hi - kInvPhi * (hi - lo), d = lo + kInvPhi * (hi - lo);
  double fc = f(c), fd = f(d);
  double best = std::min({f(lo), f(hi), fc, fd});
  for (int i = 0; i < iterations; ++i) {
    if (fc < fd) {
      hi = d, d = c, fd = fc, c = hi - kInvPhi * (hi - lo), fc = f(c);
    } else {
      lo = c, c = d, fc = fd, d = lo + kInvPhi * (hi - lo), fd = f(d);
    }
    best = std::min({best, fc, fd});
  }
  return best;
}

// Truth: min over x in disc A of dist(x, disc B). dist(., B) is convex and so is its minimum
// over v at fixed u (a partial minimum of a convex function over a convex set): nested golden
// sections on convex functions find the global minimum, to 0.618^64 of the disc diameter
// (~1e-13 m) in the parameters, hence in the distance (1-Lipschitz). Shares no code with
// contact_normal.cpp (no rim search, no samples, no Newton).
double reference_distance(const Pose& a, const Pose& b, double r) {
  auto inner = [&](double u) {
    const double w = std::sqrt(std::max(0.0, r * r - u * u));
    return golden_min(
        [&](double v) { return point_to_disc(a.x + a.r * Eigen::Vector3d(u, v, 0.0), b, r); }, -w,
        w, 64);
  };
  return golden_min(inner, -r, r, 64);
}

struct PosePair {
  Pose a, b;
};

// Random pose pairs of field discs in five families: any orientation; near parallel (tilt
// 1e-9..0.3 rad, the rafted stack); exactly parallel (stacked, concentric, coincident);
// near-coplanar rim to rim; perpendicular and edge-on.
std::vector<PosePair> random_pose_pairs(double a, double reach, int count) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<PosePair> out;
  for (int i = 0; i < count; ++i) {
    PosePair p;
    p.a.r = random_rotation(rng);
    p.a.x = Eigen::Vector3d(u01(rng), u01(rng), u01(rng));
    const Eigen::Matrix3d& ra = p.a.r;
    const double az = 2.0 * 3.14159265358979323846 * u01(rng);
    const Eigen::Vector3d in_plane = std::cos(az) * ra.col(0) + std::sin(az) * ra.col(1);
    const int family = i % 5;
    if (family == 0) {
      p.b.r = random_rotation(rng);
      Eigen::Vector3d dir(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5);
      p.b.x = p.a.x + dir.normalized() * (2.0 * a + 1.5 * reach) * u01(rng);
    } else if (family == 1 || family == 2) {
      const double tilt = family == 1 ? std::pow(10.0, -9.0 + 8.5 * u01(rng)) : 0.0;
      const Eigen::Vector3d axis = (u01(rng) - 0.5) * ra.col(0) + (u01(rng) - 0.5) * ra.col(1);
      p.b.r = Eigen::AngleAxisd(tilt, axis.normalized()).toRotationMatrix() * ra;
      const double off = i % 25 == 2 ? 0.0 : 2.2 * a * u01(rng);  // some concentric
      const double up = i % 50 == 7 ? 0.0 : 1.2 * reach * (2.0 * u01(rng) - 1.0);
      p.b.x = p.a.x + off * in_plane + up * ra.col(2);
    } else if (family == 3) {
      const double tilt = 0.05 * u01(rng);
      const Eigen::Vector3d axis = (u01(rng) - 0.5) * ra.col(0) + (u01(rng) - 0.5) * ra.col(1);
      p.b.r = Eigen::AngleAxisd(tilt, axis.normalized()).toRotationMatrix() * ra;
      p.b.x = p.a.x + (2.0 * a + reach * u01(rng)) * in_plane +
              0.5 * reach * (2.0 * u01(rng) - 1.0) * ra.col(2);
    } else {
      // Perpendicular: B's axis in A's plane (edge-on when B's centre is in A's plane).
      p.b.r = Eigen::AngleAxisd(0.5 * 3.14159265358979323846, in_plane.cross(ra.col(2)))
                  .toRotationMatrix() *
              Eigen::AngleAxisd(az, ra.col(2)).toRotationMatrix() * ra;
      const double up = i % 10 == 4 ? 0.0 : (a + reach) * (2.0 * u01(rng) - 1.0);
      p.b.x = p.a.x + (2.2 * a * u01(rng)) * in_plane + up * ra.col(2);
    }
    out.push_back(p);
  }
  PosePair same;  // coincident
  same.a.x = same.b.x = Eigen::Vector3d(0.3, 0.2, 0.1);
  out.push_back(same);
  return out;
}

}  // namespace

TEST(Contacts, DiscCoreDistanceMatchesBruteForceTruth) {
  const Shape disc = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  const double a = disc.core_half_m, reach = 2.0 * disc.margin_m;
  int intersecting = 0, touching = 0;
  for (const PosePair& p : random_pose_pairs(a, reach, 3000)) {
    const double truth = reference_distance(p.a, p.b, a);
    const CorePair c = disc_core_distance(disc, p.a, p.b);
    // 1e-9 m: the truth is good to ~1e-13 m, the rim search to round-off (Newton to 1e-13 rad).
    if (truth < 1e-9) {
      ++intersecting;
      EXPECT_LT(c.distance_m, 1e-9) << "truth " << truth;
      continue;
    }
    ASSERT_FALSE(c.intersecting) << "truth " << truth;
    EXPECT_NEAR(c.distance_m, truth, 1e-9);
    // The pair lies on the cores and realises the distance.
    EXPECT_NEAR((c.on_b - c.on_a).norm(), c.distance_m, 1e-12);
    EXPECT_LT(point_to_disc(c.on_a, p.a, a), 1e-12);
    EXPECT_LT(point_to_disc(c.on_b, p.b, a), 1e-12);
    // The normal separates the cores: the plane through on_a normal to it has all of A
    // behind, all of B beyond (support functions in closed form). To 1e-9 m, plus a sin(tilt)
    // for nearly parallel discs: there a whole arc of pairs is optimal to round-off, and the
    // support of one disc along the other's axis varies by a sin(tilt) over its rim.
    const Eigen::Vector3d n = (c.on_b - c.on_a) / c.distance_m;
    const double sin_tilt = p.a.r.col(2).cross(p.b.r.col(2)).norm();
    const double tol = 1e-9 + (sin_tilt < 1e-6 ? a * sin_tilt : 0.0);
    EXPECT_LT(disc_support(p.a, a, n) - n.dot(c.on_a), tol);
    EXPECT_LT(n.dot(c.on_b) + disc_support(p.b, a, -n), tol);
    // contact_between: touching exactly when the cores are closer than the reach, with the
    // overlap and normal of this pair.
    const ContactGeometry g = contact_between(disc, {}, p.a, p.b);
    ASSERT_EQ(g.touching, truth < reach) << "truth " << truth;
    if (!g.touching) continue;
    ++touching;
    EXPECT_NEAR(g.overlap_m, reach - truth, 1e-9);
    EXPECT_GT(g.normal.dot(n), 1.0 - 1e-9);
  }
  EXPECT_GT(intersecting, 100);  // the degenerate families are exercised
  EXPECT_GT(touching, 500);
}

// A tilted disc B above a level disc A, offset so that B's rim dips lowest (the rim the
// search takes first) outside A's face, while A's rim point nearest B's plane lies under B's
// face: the second rim's closed form is the discs' distance (no rim is searched). Against the
// independent truth, and by hand: that point's height under B's plane.
TEST(Contacts, SecondRimClosedFormIsTheDiscDistance) {
  const Shape disc = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  const double a = disc.core_half_m, reach = 2.0 * disc.margin_m;
  for (const double tilt : {0.02, 0.1, 0.2}) {
    for (const double up : {0.12, 0.14, 0.16}) {
      Pose pa, pb;
      pb.x = Eigen::Vector3d(0.6, 0.05, up);
      pb.r = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()).toRotationMatrix();
      const Eigen::Vector3d nb = pb.r.col(2);
      // A's rim point nearest B's plane: along the plane's downhill direction (+x here).
      const Eigen::Vector3d d_in_plane = Eigen::Vector3d(nb.x(), nb.y(), 0.0).normalized();
      const double by_hand = nb.dot(pb.x - a * d_in_plane);
      const double truth = reference_distance(pa, pb, a);
      ASSERT_NEAR(truth, by_hand, 1e-9);
      const CorePair c = disc_core_distance(disc, pa, pb);
      EXPECT_NEAR(c.distance_m, truth, 1e-9);
      EXPECT_NEAR(c.on_a.z(), 0.0, 1e-15);  // the pair's point on A is on A's rim
      EXPECT_NEAR(std::hypot(c.on_a.x(), c.on_a.y()), a, 1e-12);
      const ContactGeometry g = contact_between(disc, {}, pa, pb);
      ASSERT_EQ(g.touching, truth < reach) << "tilt " << tilt << " up " << up;
      if (g.touching) {
        EXPECT_NEAR(g.overlap_m, reach - truth, 1e-9);
        EXPECT_GT(g.normal.dot(nb), 1.0 - 1e-12);  // along B's axis: A's point is under B's face
      }
    }
  }
}

TEST(Contacts, CrossedDiscsPushApart) {
  // B perpendicular to A, its centre 0.3 m above A's plane, its core crossing A's: the cores
  // intersect, so the pair separates along A's axis (the least way out: lift B's lowest rim
  // point, 0.3 - r below A's plane, out) with the reach and that depth (the plane-separation
  // rule alone would give 0.167 - 0.3 < 0, an attraction).
  const Shape disc = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  Pose a, b;
  b.r =
      Eigen::AngleAxisd(0.5 * 3.14159265358979323846, Eigen::Vector3d::UnitX()).toRotationMatrix();
  b.x = Eigen::Vector3d(0.1, 0.0, 0.3);
  const ContactGeometry g = contact_between(disc, {}, a, b);
  ASSERT_TRUE(g.touching);
  EXPECT_NEAR(g.overlap_m, 0.167 + (disc.core_half_m - 0.3), 1e-12);
  EXPECT_NEAR(g.normal.z(), 1.0, 1e-15);
}

TEST(Contacts, ParallelDiscStackActsAtTheLensCentroid) {
  // Two parallel discs, one on top of the other and offset: uniform pressure over the
  // overlap lens, whose centroid is the midpoint of the centres (the lens of two equal circles
  // is symmetric about both the centre line and its bisector).
  const Shape disc = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  Pose a, b;
  b.x = Eigen::Vector3d(0.3, 0.1, 0.16);
  const ContactGeometry g = contact_between(disc, {}, a, b);
  ASSERT_TRUE(g.touching);
  EXPECT_NEAR(g.overlap_m, 0.167 - 0.16, 1e-12);
  EXPECT_NEAR((g.point - 0.5 * b.x).norm(), 0.0, 1e-12);
  EXPECT_NEAR(g.normal.z(), 1.0, 1e-12);
  // Tilt B so its side towards +x comes down: the pressure (reach - local gap, linear across
  // the lens) grows towards +x and its centroid moves that way (a restoring torque). Truth: the
  // pressure centroid on a 1000 x 1000 grid over the lens (cell 0.8 mm: centroid to ~1e-5 m).
  b.r = Eigen::AngleAxisd(0.002, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const ContactGeometry t = contact_between(disc, {}, a, b);
  ASSERT_TRUE(t.touching);
  const double r = disc.core_half_m;
  const Eigen::Vector3d nb = b.r.col(2);
  double sp = 0, spx = 0, spy = 0;
  constexpr int kGrid = 1000;
  for (int i = 0; i < kGrid; ++i) {
    for (int j = 0; j < kGrid; ++j) {
      const double x = -r + 2 * r * (i + 0.5) / kGrid, y = -r + 2 * r * (j + 0.5) / kGrid;
      if (x * x + y * y > r * r) continue;
      if ((x - 0.3) * (x - 0.3) + (y - 0.1) * (y - 0.1) > r * r) continue;
      // Height of B's mid-plane over (x, y); A's is z = 0.
      const double z = b.x.z() - (nb.x() * (x - b.x.x()) + nb.y() * (y - b.x.y())) / nb.z();
      const double p = std::max(0.0, 0.167 - z);
      sp += p, spx += p * x, spy += p * y;
    }
  }
  EXPECT_GT(spx / sp, 0.155);  // the shift the check below resolves: 5 mm
  // 5-point Gauss across the lens strips (exact along them) and the exact pair's small weight:
  // measured 1.6e-4 m off the grid; 3e-4 m = 6 % of the shift.
  EXPECT_NEAR(t.point.x(), spx / sp, 3e-4);
  EXPECT_NEAR(t.point.y(), spy / sp, 3e-4);
}

namespace {

// The force point of face-to-face discs as computed before its closed-form rewrite (14 Dec
// 2026, docs/performance.md "The lens and the phase"): per-component divisions, the reach test
// on the distance, each strip's two half-lines by branches. Kept as the oracle the rewrite
// must reproduce to rounding (same quadrature, same blend).
Eigen::Vector3d previous_force_point(const Eigen::Vector3d& ca, const Eigen::Vector3d& na,
                                     const Eigen::Vector3d& cb, const Eigen::Vector3d& nb, double a,
                                     double reach, double overlap, const Eigen::Vector3d& exact) {
  constexpr double kPi = 3.14159265358979323846;
  const double w_face = std::clamp(
      (std::fabs(na.dot(nb)) - 0.8660254037844386) / (0.9396926207859084 - 0.8660254037844386), 0.0,
      1.0);
  if (w_face <= 0.0) return exact;
  Eigen::Vector3d n = (na.dot(nb) >= 0.0 ? Eigen::Vector3d(na + nb) : Eigen::Vector3d(na - nb));
  n.normalize();
  const Eigen::Vector3d d = cb - ca;
  if (d.dot(n) < 0.0) n = -n;
  const Eigen::Vector3d in_plane = d - d.dot(n) * n;
  const double dist = in_plane.norm();
  Eigen::Vector3d lens = exact;
  if (dist < 2.0 * a) {
    Eigen::Vector3d u;
    if (dist > 1e-12 * a) {
      u = in_plane / dist;
    } else {
      u = n.cross(std::fabs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
      u.normalize();
    }
    const Eigen::Vector3d v = n.cross(u);
    const Eigen::Vector3d m0 = 0.5 * (ca + cb);
    const double ina = 1.0 / n.dot(na), inb = 1.0 / n.dot(nb);
    const double g0 = (cb - m0).dot(nb) * inb - (ca - m0).dot(na) * ina;
    const double gs = -u.dot(nb) * inb + u.dot(na) * ina;
    const double gt = -v.dot(nb) * inb + v.dot(na) * ina;
    const double kW[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                          0.4786286704993665, 0.2369268850561891};
    const double kSinPsi[5] = {-0.9891603345918137, -0.7485188432979580, 0.0, 0.7485188432979580,
                               0.9891603345918137};
    const double kCosPsi[5] = {0.1468394785819229, 0.6631135206191221, 1.0, 0.6631135206191221,
                               0.1468394785819229};
    const double half_width = std::sqrt(std::max(0.0, a * a - 0.25 * dist * dist));
    double sum_w = 0.0, sum_wp = 0.0, sum_wps = 0.0, sum_wpt = 0.0, p_max = 0.0;
    const double inv_gs = gs != 0.0 ? 1.0 / gs : 0.0;
    for (int i = 0; i < 5; ++i) {
      const double t = half_width * kSinPsi[i];
      const double w = 0.5 * kPi * kW[i] * half_width * kCosPsi[i];
      const double len = std::max(0.0, std::sqrt(std::max(0.0, a * a - t * t)) - 0.5 * dist);
      const double p_t = reach - g0 - gt * t;
      const double zero = gs != 0.0 ? std::fabs(p_t * inv_gs) : 0.0;
      sum_w += 2.0 * w * len;
      for (double side : {1.0, -1.0}) {
        const double slope = gs * side;
        double lo = 0.0, hi = len;
        if (slope > 0.0) {
          hi = p_t > 0.0 ? std::min(len, zero) : 0.0;
        } else if (slope < 0.0) {
          lo = p_t > 0.0 ? 0.0 : zero;
        } else if (p_t <= 0.0) {
          hi = 0.0;
        }
        if (hi <= lo) continue;
        p_max = std::max(p_max, p_t - slope * (slope > 0.0 ? lo : hi));
        const double i0 = p_t * (hi - lo) - 0.5 * slope * (hi * hi - lo * lo);
        const double i1 =
            0.5 * p_t * (hi * hi - lo * lo) - slope / 3.0 * (hi * hi * hi - lo * lo * lo);
        sum_wp += w * i0;
        sum_wps += w * side * i1;
        sum_wpt += w * t * i0;
      }
    }
    const double w_exact = sum_w / 10.0 * std::max(0.0, overlap - p_max);
    const double total = sum_wp + w_exact;
    if (total > 0.0) lens = m0 + (sum_wps * u + sum_wpt * v + w_exact * (exact - m0)) / total;
  }
  return w_face >= 1.0 ? lens : Eigen::Vector3d(w_face * lens + (1.0 - w_face) * exact);
}

// A rotation about a random horizontal axis by an angle uniform in [0, max_rad].
Eigen::Matrix3d random_tilt(std::mt19937& rng, double max_rad) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Eigen::Vector3d axis(unit(rng), unit(rng), 0.0);
  const double angle = max_rad * 0.5 * (1.0 + unit(rng));
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

}  // namespace

// The closed-form force point (one reciprocal per quantity, branch-free half-lines) is the
// previous quadrature to rounding: 20 000 random pairs of touching discs with axes within 32
// degrees (the lens, the blend and the closest-pair point), crossed cores included, parallel
// and exactly level ones too (the g = 0 branch), on either side of each other.
TEST(Contacts, DiscForcePointIsThePreviousQuadratureToRounding) {
  const Shape disc = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  const double a = disc.core_half_m, reach = 2.0 * disc.margin_m;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto tilted = [&](double max_rad) { return random_tilt(rng, max_rad); };
  int lens = 0, blend = 0, crossed = 0;
  double worst = 0.0;
  for (int k = 0; k < 20000; ++k) {
    Pose pa, pb;
    pa.x = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    const int family = k % 4;  // 0: level pair, 1-3: tilts up to 8, 20, 32 degrees
    const double max_tilt = (family == 1 ? 8.0 : family == 2 ? 20.0 : 32.0) * M_PI / 180.0;
    if (family > 0) {
      pa.r = tilted(0.5 * max_tilt);
      pb.r = tilted(max_tilt);
    }
    const double side = k % 8 < 4 ? 1.0 : -1.0;
    pb.x = pa.x + pa.r * Eigen::Vector3d(0.9 * unit(rng), 0.9 * unit(rng),
                                         side * 0.18 * (0.5 + 0.5 * unit(rng)));
    const ContactGeometry g = contact_between(disc, {}, pa, pb);
    if (!g.touching) continue;
    const CorePair c = disc_core_distance(disc, pa, pb);
    const Eigen::Vector3d exact = 0.5 * (c.on_a + c.on_b);
    const Eigen::Vector3d na = pa.r.col(2), nb = pb.r.col(2);
    const Eigen::Vector3d point =
        disc_force_point(pa.x, pb.x - pa.x, na, nb, a, reach, g.overlap_m, exact);
    const Eigen::Vector3d truth =
        previous_force_point(pa.x, na, pb.x, nb, a, reach, g.overlap_m, exact);
    const double cos_ab = std::fabs(na.dot(nb));
    lens += cos_ab >= 0.9396926207859084;
    blend += cos_ab < 0.9396926207859084 && cos_ab > 0.8660254037844386;
    crossed += c.intersecting;
    worst = std::max(worst, (point - truth).norm());
    // Round-off of points within 2 m of the origin (the sums' order and the reciprocals
    // differ): measured below 1e-14 m on all but 2 pairs; 1.7e-13 m at most, at a 0.1 mm
    // overlap where the few strips still touching cancel in the centroid. 1e-12 m: ~6x that.
    ASSERT_LT((point - truth).norm(), 1e-12) << k << " cos " << cos_ab;
  }
  EXPECT_GT(lens, 3000);
  EXPECT_GT(blend, 200);
  EXPECT_GT(crossed, 100);
  RecordProperty("worst_m", std::to_string(worst));
  std::printf(
      "force point against the previous quadrature: worst %.3g m over %d lens, %d blend, "
      "%d crossed pairs\n",
      worst, lens, blend, crossed);
}

// The lens quadrature's strips in four AVX lanes (IsaChoice::kAuto on an AVX CPU) are the
// baseline code's bits: 40 000 force points of discs within 32 degrees (the lens and the blend),
// level pairs (the pressure slope g = 0 along every strip: its reciprocal infinite), concentric
// ones (the in-plane direction by hand), overlaps from none to past the reach (strips wholly,
// partly or not pressed), on either side; compared bit for bit, not to a tolerance.
TEST(Contacts, DiscForcePointAvxIsBitwiseTheBaseline) {
  const Shape disc = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  const double a = disc.core_half_m, reach = 2.0 * disc.margin_m;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto axis = [&](double max_rad) { return Eigen::Vector3d(random_tilt(rng, max_rad).col(2)); };
  int lens = 0, level = 0, concentric = 0, differ = 0;
  for (int k = 0; k < 40000; ++k) {
    const int family = k % 5;  // 0: level, 1: concentric and tilted, 2-4: tilts to 8, 20, 32 deg
    const double max_tilt = (family == 2 ? 8.0 : family == 3 ? 20.0 : 32.0) * M_PI / 180.0;
    const Eigen::Vector3d na = family == 0 ? Eigen::Vector3d::UnitZ() : axis(0.5 * max_tilt);
    const Eigen::Vector3d nb = family == 0 ? Eigen::Vector3d::UnitZ() : axis(max_tilt);
    const Eigen::Vector3d ca(300.0 * unit(rng), 2.0 * unit(rng), unit(rng));
    const double side = k % 10 < 5 ? 1.0 : -1.0;
    const Eigen::Vector3d up = side * 0.18 * (0.5 + 0.5 * unit(rng)) * (na + nb).normalized();
    const Eigen::Vector3d d =
        family == 1 ? up : Eigen::Vector3d(up + Eigen::Vector3d(unit(rng), unit(rng), 0.0));
    const double overlap = reach * (0.6 + 0.6 * unit(rng));
    const Eigen::Vector3d exact = ca + 0.5 * d + 0.1 * Eigen::Vector3d(unit(rng), unit(rng), 0.0);
    const Eigen::Vector3d vec =
        disc_force_point(ca, d, na, nb, a, reach, overlap, exact, IsaChoice::kAuto);
    const Eigen::Vector3d base =
        disc_force_point(ca, d, na, nb, a, reach, overlap, exact, IsaChoice::kBaseline);
    lens += std::fabs(na.dot(nb)) > 0.8660254037844386 && (vec - exact).norm() > 0.0;
    level += family == 0;
    concentric += family == 1;
    const bool same = std::memcmp(vec.data(), base.data(), sizeof(double) * 3) == 0;
    differ += !same;
    ASSERT_TRUE(same) << k << ": " << vec.transpose() << " against " << base.transpose();
  }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(lens, 20000);  // the strips ran (the point moved off `exact`)
  EXPECT_EQ(level, 8000);
  EXPECT_EQ(concentric, 8000);
  std::printf("force point, AVX strips against the baseline: %d lens points bitwise equal\n", lens);
}

// The whole disc narrow phase with its AVX kernels (the rim curves from the poses, the rim
// samples, the lens strips) is the baseline code's bits: 20 000 pose pairs of the five families
// (any orientation, near parallel, parallel, rim to rim, perpendicular) 300 m from the origin, as
// in the field strip, touching and apart; every field of the result compared bit for bit.
TEST(Contacts, DiscContactAvxIsBitwiseTheBaseline) {
  const Shape disc = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  const double a = disc.core_half_m, reach = 2.0 * disc.margin_m;
  const Eigen::Vector3d field(300.0, 1.5, 0.2);
  auto bits = [](const ContactGeometry& g) {
    const double v[9] = {g.overlap_m,  g.normal.x(),  g.normal.y(),
                         g.normal.z(), g.point.x(),   g.point.y(),
                         g.point.z(),  g.gap_lower_m, g.touching ? 1.0 : 0.0};
    std::vector<unsigned char> out(sizeof v);
    std::memcpy(out.data(), v, sizeof v);
    return out;
  };
  int touching = 0, apart = 0;
  for (PosePair p : random_pose_pairs(a, reach, 20000)) {
    p.a.x += field;
    p.b.x += field;
    const ContactGeometry vec = contact_between(disc, {}, p.a, p.b, IsaChoice::kAuto);
    const ContactGeometry base = contact_between(disc, {}, p.a, p.b, IsaChoice::kBaseline);
    ASSERT_TRUE(bits(vec) == bits(base))
        << "touching " << vec.touching << " / " << base.touching << ", overlap " << vec.overlap_m
        << " / " << base.overlap_m << ", point " << vec.point.transpose() << " / "
        << base.point.transpose();
    touching += vec.touching;
    apart += !vec.touching;
  }
  EXPECT_GT(touching, 4000);
  EXPECT_GT(apart, 4000);
  std::printf("disc contact, AVX kernels against the baseline: %d touching, %d apart, bitwise\n",
              touching, apart);
}

TEST(Contacts, DiscForcePointIsContinuousWhereTheFaceBlendStartsAndEnds) {
  // The force point blends from the lens centroid (axes within 20 degrees) to the closest
  // pair (beyond 30): a tilt change of 2e-9 rad at either end moves it by round-off only
  // (a hard switch at 30 degrees moved it 5.4 cm on the deepest of these poses).
  const Shape disc = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  int touching = 0;
  for (double degrees : {20.0, 30.0}) {
    const double tilt = degrees * 3.14159265358979323846 / 180.0;
    for (double x : {0.0, 0.2, 0.35}) {
      for (double up : {0.12, 0.18, 0.25, 0.3}) {
        Pose a, lo, hi;
        lo.x = hi.x = Eigen::Vector3d(x, 0.05, up);
        lo.r = Eigen::AngleAxisd(tilt - 1e-9, Eigen::Vector3d::UnitY()).toRotationMatrix();
        hi.r = Eigen::AngleAxisd(tilt + 1e-9, Eigen::Vector3d::UnitY()).toRotationMatrix();
        const ContactGeometry gl = contact_between(disc, {}, a, lo);
        const ContactGeometry gh = contact_between(disc, {}, a, hi);
        ASSERT_EQ(gl.touching, gh.touching);
        if (!gl.touching) continue;
        ++touching;
        EXPECT_LT((gl.point - gh.point).norm(), 1e-6) << degrees << " " << x << " " << up;
      }
    }
  }
  EXPECT_GE(touching, 10);
}

TEST(Contacts, FaceToFaceDiscStackHasNoSpuriousTorque) {
  expect_off_centre_stack_rests(ShapeKind::kDisc);
}

// Rafted pairs as in a real pile (field_mu0_H5.0_L80, docs/performance.md section 4): B above
// A within the reach, offset up to a diameter, tilted 2-25 degrees, so that each rim crosses
// the other disc's plane: no closed form applies and both rims go through the 16 samples and
// Newton (the Newton start and its large turns take cos/sin by angle addition from the
// tabulated samples). Against the nested golden-section truth (good to ~1e-13 m): 1e-12 m,
// a thousandth of the general test's tolerance (measured worst: 3e-16 m).
TEST(Contacts, RaftedTiltedPairsTakeTheSampledPathToTheTruth) {
  const Shape disc = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  const double a = disc.core_half_m, reach = 2.0 * disc.margin_m;
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int searched = 0;
  double worst = 0.0;
  for (int i = 0; i < 20000 && searched < 400; ++i) {
    Pose pa, pb;
    pa.r = random_rotation(rng);
    const double tilt = (2.0 + 23.0 * u01(rng)) * 3.14159265358979323846 / 180.0;
    const double az = 2.0 * 3.14159265358979323846 * u01(rng);
    const Eigen::Vector3d axis = std::cos(az) * pa.r.col(0) + std::sin(az) * pa.r.col(1);
    pb.r = Eigen::AngleAxisd(tilt, axis).toRotationMatrix() * pa.r;
    const double phi = 2.0 * 3.14159265358979323846 * u01(rng);
    const Eigen::Vector3d in_plane = std::cos(phi) * pa.r.col(0) + std::sin(phi) * pa.r.col(1);
    pb.x = pa.x + 2.0 * a * u01(rng) * in_plane + reach * u01(rng) * pa.r.col(2);
    // Each rim crosses the other's plane: |height of the centre| < a sin(tilt).
    const Eigen::Vector3d na = pa.r.col(2), nb = pb.r.col(2), d = pb.x - pa.x;
    const double amp = a * na.cross(nb).norm();
    if (!(std::fabs(d.dot(na)) < amp && std::fabs(d.dot(nb)) < amp)) continue;
    const double truth = reference_distance(pa, pb, a);
    if (truth < 1e-6) continue;  // intersecting cores: not the rim search
    ++searched;
    const CorePair c = disc_core_distance(disc, pa, pb);
    ASSERT_FALSE(c.intersecting);
    EXPECT_NEAR(c.distance_m, truth, 1e-12) << "tilt " << tilt;
    worst = std::max(worst, std::fabs(c.distance_m - truth));
    EXPECT_NEAR((c.on_b - c.on_a).norm(), c.distance_m, 1e-12);
    const ContactGeometry g = contact_between(disc, {}, pa, pb);
    ASSERT_EQ(g.touching, truth < reach);
    if (g.touching) {
      EXPECT_NEAR(g.overlap_m, reach - truth, 1e-12);
    }
  }
  EXPECT_GE(searched, 200);
  std::printf("rafted tilted pairs: %d searched, worst |distance - truth| %.3g m\n", searched,
              worst);
}

// Crossing cores (spawned overlapping, or driven through) are recognised only after the rim
// search has found the pair closer than the reach (contact_normal.cpp: the exact crossing test
// runs on touching pairs alone): every pair whose cores cross by the nested golden-section truth
// must still be touching, and take the crossing rule: the penetration depth's direction, reach
// + depth, the force point for the midpoint of the cores' extreme points (test_crossing.cpp
// checks the depth itself). Random orientations, B's centre within a / 2 of A's: most cross.
TEST(Contacts, CrossingCoresAreTouchingAfterTheRimSearch) {
  const Shape disc = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  const double a = disc.core_half_m, reach = 2.0 * disc.margin_m;
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int crossing = 0;
  for (int i = 0; i < 600; ++i) {
    Pose pa, pb;
    pa.r = random_rotation(rng);
    pb.r = random_rotation(rng);
    pa.x = Eigen::Vector3d(u01(rng), u01(rng), u01(rng));
    const Eigen::Vector3d dir(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5);
    pb.x = pa.x + dir.normalized() * 0.5 * a * u01(rng);
    // Clear crossings only (the truth is good to ~1e-13 m; a pair grazing at 1e-12 m is
    // either).
    if (!(reference_distance(pa, pb, a) < 1e-14)) continue;
    ++crossing;
    const ContactGeometry g = contact_between(disc, {}, pa, pb);
    ASSERT_TRUE(g.touching) << i;
    const Eigen::Vector3d na = pa.r.col(2);
    const CorePenetration pen = disc_core_penetration(a, pa, pb);
    EXPECT_GT(pen.depth_m, 0.0) << i;
    EXPECT_EQ(g.normal, pen.normal) << i;
    EXPECT_EQ(g.overlap_m, reach + pen.depth_m) << i;
    // The crossing rule's force point: from the extreme points' midpoint, not a closest pair.
    const Eigen::Vector3d d = pb.x - pa.x;
    EXPECT_EQ(g.point, disc_force_point(pa.x, d, na, pb.r.col(2), a, reach, g.overlap_m,
                                        Eigen::Vector3d(0.5 * (pen.on_a + pen.on_b))))
        << i;
  }
  EXPECT_GE(crossing, 300);
}

// The separation certificates' spin (contact_pass.cpp, simulation.cpp): rotation_chord_m is the
// largest displacement of a point within R of the centre, 2 R sin(theta / 2), for any turn and
// either sign of either quaternion; and no point within R moves farther (sampled points).
TEST(Contacts, RotationChordIsTheLargestDisplacementOfTheTurn) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> g;
  const double radius = 0.4165;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Quaterniond q_old =
        Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
    // Angles from 1e-9 rad to pi (both halves of the sine's range).
    const double theta =
        i % 2 == 0 ? 3.14159265358979323846 * u01(rng) : std::pow(10.0, -9.0 + 8.0 * u01(rng));
    const Eigen::Vector3d axis = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Quaterniond turn(Eigen::AngleAxisd(theta, axis));
    const Eigen::Quaterniond q_new = (turn * q_old).normalized();
    const double truth = 2.0 * radius * std::sin(0.5 * theta);
    const Eigen::Quaterniond minus_new(-q_new.w(), -q_new.x(), -q_new.y(), -q_new.z());
    const Eigen::Quaterniond minus_old(-q_old.w(), -q_old.x(), -q_old.y(), -q_old.z());
    // 1e-15 R absolute: the products of unit quaternions' components, a few ulp each.
    EXPECT_NEAR(rotation_chord_m(q_new, q_old, radius), truth, 1e-15 * radius) << theta;
    EXPECT_NEAR(rotation_chord_m(minus_new, q_old, radius), truth, 1e-15 * radius);
    EXPECT_NEAR(rotation_chord_m(q_new, minus_old, radius), truth, 1e-15 * radius);
    // Points within R of the centre, body frame p: world before r_old p, after r_new p.
    const Eigen::Matrix3d r_old = q_old.toRotationMatrix(), r_new = q_new.toRotationMatrix();
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d p =
          radius * std::cbrt(u01(rng)) * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      EXPECT_LE((r_new * p - r_old * p).norm(), truth + 1e-15 * radius);
    }
  }
}

// ContactGeometry::gap_lower_m of a disc pair found apart is a proven lower bound on the gap
// (core distance less the reach) at every exit of the narrow phase (slab test, closed form,
// rim search pruned or finished): against the nested golden-section truth (good to ~1e-13 m),
// never above it by more than 1e-12 m. And useful: where the truth's gap is below 5 cm (the
// pairs a pile re-tests), the bound is most of it (the rim search's bounds are tight at its
// closest pair, the slab test's where the discs are near parallel).
TEST(Contacts, DiscGapLowerBoundIsBelowTheTruthAndNearIt) {
  const Shape disc = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  const double a = disc.core_half_m, reach = 2.0 * disc.margin_m;
  int apart = 0, near = 0, tight = 0;
  double worst = -1.0;
  for (const PosePair& p : random_pose_pairs(a, reach, 6000)) {
    const ContactGeometry g = contact_between(disc, {}, p.a, p.b);
    if (g.touching) {
      EXPECT_EQ(g.gap_lower_m, 0.0);
      continue;
    }
    const double gap = reference_distance(p.a, p.b, a) - reach;
    ++apart;
    EXPECT_GE(g.gap_lower_m, 0.0);
    EXPECT_LE(g.gap_lower_m, gap + 1e-12) << "gap " << gap;
    worst = std::max(worst, g.gap_lower_m - gap);
    if (gap < 0.05) {
      ++near;
      tight += g.gap_lower_m >= 0.5 * gap ? 1 : 0;
    }
  }
  std::printf("apart %d, near %d, bound >= half the gap: %d, worst bound - gap %.3g m\n", apart,
              near, tight, worst);
  EXPECT_GE(apart, 1000);
  EXPECT_GE(near, 100);
  EXPECT_GE(tight, 0.8 * near);  // measured: 95 %
}

// A certificate made at pose 0 (gap_lower_m g0, offset d0 of B's centre from A's) and carried
// through small random rigid motions (each disc turns about its centre, B's centre moves;
// spin S = the sum of rotation_chord_m of the core over the steps, as the contact pass sums
// it): whenever g0 - |d - d0| - S exceeds the contact pass's eps, the exact distance (the rim
// search without cutoff, disc_core_distance) is no closer than that bound, so the pair is
// apart. When the certificate fails the narrow phase is asked again and, apart, gives the next
// certificate (the contact pass's rule). Motions drift B towards A so that many pairs come to
// touch (the bound is tested up to contact); in such slow relative motion most apart steps
// must be certified (a certificate that never fires would pass the first part).
TEST(Contacts, SeparationCertificateHoldsUnderSlowRigidMotion) {
  const Shape disc = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  const double a = disc.core_half_m, reach = 2.0 * disc.margin_m;
  const double eps = 1e-9 + 1e-9 * disc.bounding_radius_m();  // the contact pass's
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> gauss;
  long apart_steps = 0, certified = 0, touched = 0, renewed = 0;
  int pairs = 0;
  for (const PosePair& p0 : random_pose_pairs(a, reach, 3000)) {
    if (contact_between(disc, {}, p0.a, p0.b).touching) continue;
    ++pairs;
    Eigen::Quaterniond qa(p0.a.r), qb(p0.b.r);
    Eigen::Vector3d d = p0.b.x - p0.a.x;
    const Eigen::Vector3d xa = p0.a.x;
    // Per step: turns up to 2e-3 rad, a random shift up to 0.5 mm and a drift of 1 mm towards A.
    const Eigen::Vector3d drift = -1e-3 * d.normalized();
    double g0 = 0.0, spin = 0.0, s0 = 0.0;
    Eigen::Vector3d d0 = d;
    bool have = false;
    for (int step = 0; step < 60; ++step) {
      const Pose pa{xa, qa.toRotationMatrix()};
      const Pose pb{xa + d, qb.toRotationMatrix()};
      const CorePair exact = disc_core_distance(disc, pa, pb);
      const double gap = (exact.intersecting ? 0.0 : exact.distance_m) - reach;
      const double bound = g0 - (d - d0).norm() - (spin - s0);
      if (have && bound > eps) {
        ++certified;
        EXPECT_GE(gap, bound - 1e-12) << "pair " << pairs << " step " << step;
        EXPECT_GT(gap, 0.0);
      } else {
        const ContactGeometry g = contact_between(disc, {}, pa, pb);
        have = !g.touching;
        if (have) {
          g0 = g.gap_lower_m;
          d0 = d;
          s0 = spin;
          ++renewed;
        }
      }
      if (gap > 0.0) {
        ++apart_steps;
      } else {
        ++touched;
      }
      // The next pose.
      auto turn = [&](Eigen::Quaterniond& q) {
        const Eigen::Quaterniond old = q;
        const double angle = 2e-3 * u01(rng);
        const Eigen::Vector3d axis = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
        q = (Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized())) * q).normalized();
        spin += rotation_chord_m(q, old, a);
      };
      turn(qa);
      turn(qb);
      d += drift +
           5e-4 * u01(rng) * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    }
  }
  std::printf("%d pairs: %ld apart steps, %ld certified, %ld renewals, %ld touching steps\n", pairs,
              apart_steps, certified, renewed, touched);
  EXPECT_GE(pairs, 500);
  EXPECT_GE(touched, 1000);  // the motions reach contact: the bound is tested up to it
  EXPECT_GE(certified, 0.75 * apart_steps);  // measured: 91 %
}
