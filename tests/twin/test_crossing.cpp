// Crossed plate cores (docs/twin.md "Crossed cores"): the contact feels reach + the cores'
// penetration depth along its direction. Checked against independent truth (the least overlap
// over a dense lattice of directions refined by a compass search, sharing no code with
// core_penetration.cpp), for continuity as the cores begin to cross, and for the energy: a disc
// driven through another with no damping comes back with no more energy than it brought (the
// previous rule, A's axis with max(reach - |h|, 0.2 reach), gave back 1.13-1.76 times it).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "floe_experiments.hpp"
#include "plate_poses.hpp"
#include "scene_helpers.hpp"
#include "twin/contact_normal.hpp"
#include "twin/core_penetration.hpp"
#include "twin/simulation.hpp"
#include "twin/twin.hpp"

using namespace wavetank::twin;
using namespace wavetank::twin::testing;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Largest extent of a core along the unit `n`: a flat disc of radius `size`, or a flat square
// of half side `size` (body x-y plane).
double support(const Pose& q, ShapeKind kind, double size, const Eigen::Vector3d& n) {
  return kind == ShapeKind::kDisc ? disc_support(q, size, n) : square_support(q, size, n);
}

// The overlap of the two cores' projections on n (A's extent past B's start).
double overlap_along(const Pose& a, const Pose& b, ShapeKind kind, double size,
                     const Eigen::Vector3d& n) {
  return support(a, kind, size, n) + support(b, kind, size, -n);
}

// Truth for discs: the least overlap over 40 000 lattice directions, each of the best 12 (and
// the plates' 4 axes) refined by a compass search on the sphere (steps from 0.02 rad halved to
// 1e-12 rad): the minimum to ~1e-12 m wherever the lattice lands in its basin (the overlap is
// smooth but at the axes).
double least_disc_overlap(const Pose& a, const Pose& b, double r) {
  auto f = [&](const Eigen::Vector3d& n) { return overlap_along(a, b, ShapeKind::kDisc, r, n); };
  constexpr int kLattice = 40000;
  std::vector<std::pair<double, Eigen::Vector3d>> best;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < kLattice; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / kLattice, rho = std::sqrt(1.0 - z * z);
    const Eigen::Vector3d n(rho * std::cos(golden * k), rho * std::sin(golden * k), z);
    best.emplace_back(f(n), n);
  }
  std::partial_sort(best.begin(), best.begin() + 12, best.end(),
                    [](const auto& x, const auto& y) { return x.first < y.first; });
  best.resize(12);
  for (const Pose* q : {&a, &b}) {
    for (const double s : {1.0, -1.0}) {
      const Eigen::Vector3d n = s * q->r.col(2);
      best.emplace_back(f(n), n);
    }
  }
  double least = std::numeric_limits<double>::infinity();
  for (auto [value, n] : best) {
    for (double step = 0.02; step > 1e-12;) {
      const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
      bool moved = false;
      for (const Eigen::Vector3d& t : {u, Eigen::Vector3d(-u), v, Eigen::Vector3d(-v)}) {
        const Eigen::Vector3d m = (n + step * t).normalized();
        const double fm = f(m);
        if (fm < value) {
          value = fm;
          n = m;
          moved = true;
          break;
        }
      }
      if (!moved) step *= 0.5;
    }
    least = std::min(least, value);
  }
  return least;
}

// Truth for squares: A - B is the convex hull of the 16 differences of the cores' corners; the
// origin inside, the least overlap over directions is its distance to the hull's boundary, the
// least over the hull's facets (brute force: every plane through three of the 16 points with all
// 16 on one side). +infinity-free: returns -1 when the origin is outside (the cores apart).
double least_square_overlap(const Pose& a, const Pose& b, double h) {
  std::vector<Eigen::Vector3d> pts;
  for (const double sa : {-h, h}) {
    for (const double ta : {-h, h}) {
      for (const double sb : {-h, h}) {
        for (const double tb : {-h, h}) {
          pts.push_back(a.x + a.r * Eigen::Vector3d(sa, ta, 0.0) -
                        (b.x + b.r * Eigen::Vector3d(sb, tb, 0.0)));
        }
      }
    }
  }
  double least = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(pts.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (int k = j + 1; k < n; ++k) {
        Eigen::Vector3d m = (pts[j] - pts[i]).cross(pts[k] - pts[i]);
        if (m.norm() < 1e-9) continue;
        m.normalize();
        double lo = 0.0, hi = 0.0;
        for (const Eigen::Vector3d& p : pts) {
          lo = std::min(lo, m.dot(p - pts[i]));
          hi = std::max(hi, m.dot(p - pts[i]));
        }
        if (lo < -1e-12 && hi > 1e-12) continue;  // not a facet
        const double plane = m.dot(pts[i]);       // the facet's offset along m
        // Outward normal: the points lie below the plane along it.
        const double outward = hi <= 1e-12 ? plane : -plane;
        if (outward < 0.0) return -1.0;  // a facet with the origin outside it
        least = std::min(least, outward);
      }
    }
  }
  return least;
}

// Is the point on the flat core (within `tol`)?
bool on_core(const Pose& q, ShapeKind kind, double size, const Eigen::Vector3d& p, double tol) {
  const Eigen::Vector3d local = q.r.transpose() * (p - q.x);
  if (std::fabs(local.z()) > tol) return false;
  if (kind == ShapeKind::kDisc) return std::hypot(local.x(), local.y()) <= size + tol;
  return std::fabs(local.x()) <= size + tol && std::fabs(local.y()) <= size + tol;
}

// Random pairs of field plates, B's centre within `spread` of A's: most cross. The depth is the
// truth's to 1e-9 m; the normal gives that depth; the points lie on the cores, the normal's
// depth apart. Apart discs: the depth is minus their distance.
void check_against_truth(ShapeKind kind) {
  const Shape shape = Shape::make(kind, 1.0, 0.167);
  const double size = shape.core_half_m;
  std::mt19937_64 rng(kind == ShapeKind::kDisc ? 5 : 6);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int crossed = 0, apart = 0, faces = 0;
  double worst = 0.0;
  for (int i = 0; i < 300; ++i) {
    Pose a, b;
    a.r = random_rotation(rng);
    b.r = random_rotation(rng);
    if (i % 10 == 0) b.r = a.r * Eigen::AngleAxisd(0.5 * kPi, Eigen::Vector3d::UnitX());
    if (i % 10 == 1) b.r = a.r * Eigen::AngleAxisd(1e-4 * u01(rng), Eigen::Vector3d::UnitY());
    a.x = Eigen::Vector3d(u01(rng), u01(rng), u01(rng));
    const Eigen::Vector3d dir(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5);
    b.x = a.x + dir.normalized() * 1.2 * size * u01(rng);
    const CorePenetration pen = kind == ShapeKind::kDisc ? disc_core_penetration(size, a, b)
                                                         : square_core_penetration(size, a, b);
    const double truth = kind == ShapeKind::kDisc ? least_disc_overlap(a, b, size)
                                                  : least_square_overlap(a, b, size);
    const Eigen::Vector3d& n = pen.normal;
    ASSERT_NEAR(n.norm(), 1.0, 1e-14) << i;
    ASSERT_NEAR(overlap_along(a, b, kind, size, n), pen.depth_m, 1e-13) << i;
    if (truth > 0.0) {
      ++crossed;
      ASSERT_NEAR(pen.depth_m, truth, 1e-9) << i;
      worst = std::max(worst, std::fabs(pen.depth_m - truth));
      ASSERT_NEAR((pen.on_a - pen.on_b).dot(n), pen.depth_m, 1e-12) << i;
      ASSERT_TRUE(on_core(a, kind, size, pen.on_a, 1e-12)) << i;
      ASSERT_TRUE(on_core(b, kind, size, pen.on_b, 1e-12)) << i;
      faces += std::fabs(std::fabs(n.dot(a.r.col(2))) - 1.0) < 1e-12 ||
               std::fabs(std::fabs(n.dot(b.r.col(2))) - 1.0) < 1e-12;
    } else if (kind == ShapeKind::kDisc) {
      ++apart;
      ASSERT_NEAR(pen.depth_m, -disc_core_distance(shape, a, b).distance_m, 1e-9) << i;
    }
  }
  EXPECT_GE(crossed, 100);
  EXPECT_GE(faces, 5);
  if (kind == ShapeKind::kDisc) {
    EXPECT_GE(apart, 30);
  }
  std::printf("%s: %d crossed (%d along a face normal), %d apart; worst |depth - truth| %.3g m\n",
              kind == ShapeKind::kDisc ? "discs" : "squares", crossed, faces, apart, worst);
}

}  // namespace

TEST(Crossing, DiscPenetrationIsTheLeastOverlapOverAllDirections) {
  check_against_truth(ShapeKind::kDisc);
}

TEST(Crossing, SquarePenetrationIsTheLeastOverlapOverAllDirections) {
  check_against_truth(ShapeKind::kSquare);
}

// B, tilted, moved down through A in steps of 10 um from rims apart to cores well crossed: the
// overlap (a signed distance's complement: 1-Lipschitz in a translation) never moves by more
// than the step (at the first crossing the previous rule jumped by |h|). The direction may
// turn at once only where two ways out tie (the depth is a least value over directions: the
// potential has a kink there, no jump): the old direction's depth at the new pose is the new
// one's within two steps.
TEST(Crossing, ContactIsContinuousAsTheCoresBeginToCross) {
  for (const ShapeKind kind : {ShapeKind::kDisc, ShapeKind::kSquare}) {
    const Shape shape = Shape::make(kind, 1.0, 0.167);
    const double reach = shape.thickness_m(), size = shape.core_half_m;
    const auto samples = core_boundary_samples(shape, 16);
    for (const double tilt_deg : {30.0, 60.0, 90.0}) {
      Pose a, b;
      b.r = Eigen::AngleAxisd(tilt_deg * kPi / 180.0, Eigen::Vector3d(1.0, 0.3, 0.0).normalized())
                .toRotationMatrix();
      const double step = 1e-5;
      double last_overlap = -1.0, worst_jump = 0.0, deepest = 0.0;
      Eigen::Vector3d last_normal = Eigen::Vector3d::Zero();
      int turns = 0;
      for (double z = 0.65; z > 0.0; z -= step) {
        b.x = Eigen::Vector3d(0.1, 0.05, z);
        const ContactGeometry g = contact_between(shape, samples, a, b);
        if (!g.touching) {
          ASSERT_LT(last_overlap, 0.0) << "the contact ended while moving in";
          continue;
        }
        if (last_overlap >= 0.0) {
          worst_jump = std::max(worst_jump, std::fabs(g.overlap_m - last_overlap));
          if ((g.normal - last_normal).norm() > 0.05 && g.overlap_m > reach) {
            ++turns;
            const double old_way = reach + overlap_along(a, b, kind, size, last_normal);
            EXPECT_NEAR(old_way, g.overlap_m, 2.0 * step) << tilt_deg << " z " << z;
          }
        }
        last_overlap = g.overlap_m;
        last_normal = g.normal;
        deepest = std::max(deepest, g.overlap_m);
      }
      ASSERT_GT(deepest, 2.0 * reach) << tilt_deg;
      // 1-Lipschitz; the squares' sampled closest pair before crossing carries its refinement's
      // error (golden section to 2.5e-5 of a sample spacing: ~3e-6 m).
      EXPECT_LE(worst_jump, kind == ShapeKind::kDisc ? step * (1.0 + 1e-6) : step + 1e-5)
          << tilt_deg;
      std::printf(
          "%s at %.0f deg: deepest %.3f m, largest overlap change %.3g m per %.0e m, "
          "%d turns at a tie\n",
          kind == ShapeKind::kDisc ? "disc" : "square", tilt_deg, deepest, worst_jump, step, turns);
    }
  }
}

// A rim dipping just below the other disc's face, over it, between two piercings: the rim
// search's samples straddle both and its Newton may stop at the dip's bottom, reporting a small
// distance for crossed cores (found in the drop below: B tilted 39 deg, its lowest rim point
// 0.8-3 mm under A's face, felt 0.166-0.164 m instead of 0.168-0.170 m). Every such pose
// crossed: reach + depth.
TEST(Crossing, ARimDippingJustBelowTheOtherFaceIsCrossed) {
  const Shape disc = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  const double r = disc.core_half_m, reach = disc.thickness_m();
  int poses = 0;
  for (double tilt_deg = 5.0; tilt_deg <= 85.0; tilt_deg += 2.0) {
    for (const double dip : {1e-6, 1e-4, 8e-4, 3e-3, 1e-2}) {
      Pose a, b;
      const double t = tilt_deg * kPi / 180.0;
      b.r = Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX()).toRotationMatrix();
      // B's lowest rim point, (0.1, -0.25, -dip), under A's face.
      b.x = Eigen::Vector3d(0.1, r * std::cos(t) - 0.25, r * std::sin(t) - dip);
      const ContactGeometry g = contact_between(disc, {}, a, b);
      const CorePenetration pen = disc_core_penetration(r, a, b);
      ASSERT_TRUE(disc_core_distance(disc, a, b).intersecting) << tilt_deg << " " << dip;
      ASSERT_TRUE(g.touching) << tilt_deg << " " << dip;
      EXPECT_GT(pen.depth_m, 0.0) << tilt_deg << " " << dip;
      EXPECT_EQ(g.overlap_m, reach + pen.depth_m) << tilt_deg << " " << dip;
      ++poses;
    }
  }
  EXPECT_EQ(poses, 41 * 5);
}

// A field disc (Table 4's stiffness, e = 1: no dashpot) in air driven at 9 and 11 m/s onto a
// fixed flat one, tilted and 0.1 m off centre, so deep that the cores cross for 100-170 steps:
// the contact gives back the energy it took, to 0.5 %, at a step of 0.3 ms (the scene's auto
// step, 3.6 ms, adds its own error of up to ~1 % at these speeds). Tilts of 75 and 90 degrees:
// nearer the face the lens force point makes energy of its own (docs/twin.md "Crossed cores").
// The previous crossing rule gave back 1.127 of it edge-on at 7 m/s.
TEST(Crossing, ADiscDrivenThroughAnotherGivesBackTheEnergyItBrought) {
  for (const double tilt_deg : {75.0, 90.0}) {
    for (const double speed : {9.0, 11.0}) {
      const DropEnergy e = drop_energy(ShapeKind::kDisc, tilt_deg, speed, 3e-4);
      ASSERT_GT(e.crossed_steps, 50) << tilt_deg << " " << speed;
      EXPECT_EQ(e.crossed_contacts, e.crossed_steps);  // one pair: crossed iff beyond the reach
      std::printf("tilt %.0f deg at %.0f m/s: %d steps crossed, energy after / before %.5f\n",
                  tilt_deg, speed, e.crossed_steps, e.ratio);
      EXPECT_NEAR(e.ratio, 1.0, 0.005) << tilt_deg << " " << speed;
    }
  }
}

// The run's JSON counts the pair contact-steps whose cores crossed (contacts.crossed_contact_steps)
// and reports their depth past the thickness; a run whose plates never cross counts none.
TEST(Crossing, TheRunReportsItsCrossedContactSteps) {
  for (const double speed : {9.0, 1.0}) {
    Scene s = basin(ShapeKind::kDisc, 1.0, 0.167);
    dry(s);
    s.floes.collision_time_s.reset();
    s.floes.stiffness_n_per_m = 1.67e5;
    s.floes.restitution = 1.0;
    s.run.duration_s = 1.0;
    PlacedFloe fixed, moving;
    fixed.fixed = true;
    moving.x_m = 0.1;
    moving.z_m = 0.7;
    moving.vz_m_per_s = -speed;
    moving.tilt_rad = 0.5 * kPi;  // edge-on
    s.supply.placed = {fixed, moving};
    SimulationOptions o;
    o.threads = 1;
    const nlohmann::json j = simulate(s, o);
    const long crossed = j["contacts"]["crossed_contact_steps"].get<long>();
    const double deepest = j["contacts"]["max_overlap_fraction_of_thickness"].get<double>();
    if (speed > 5.0) {
      EXPECT_GT(crossed, 5) << speed;
      EXPECT_GT(deepest, 1.0) << speed;
    } else {
      EXPECT_EQ(crossed, 0) << speed;
      EXPECT_LT(deepest, 1.0) << speed;
    }
    std::printf("%.0f m/s edge-on: %ld crossed contact-steps of %ld steps, deepest %.3f d\n", speed,
                crossed, j["steps"].get<long>(), deepest);
  }
}
