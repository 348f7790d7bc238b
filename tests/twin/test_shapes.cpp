// Shapes: exact volume and inertia against independent truth (closed forms in the limits,
// Monte Carlo integration of the swept solid otherwise); footprint quadrature volume.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "twin/shapes.hpp"

using namespace wavetank::twin;

namespace {
constexpr double kPi = 3.14159265358979323846;

// Signed inside test of the swept solid (independent of shapes.cpp: distance to the core).
bool inside(const Shape& s, double x, double y, double z) {
  double dx = 0, dy = 0;
  if (s.kind == ShapeKind::kSquare) {
    dx = std::max(0.0, std::fabs(x) - s.core_half_m);
    dy = std::max(0.0, std::fabs(y) - s.core_half_m);
  } else {
    const double rho = std::hypot(x, y);
    dx = std::max(0.0, rho - s.core_half_m);
  }
  return dx * dx + dy * dy + z * z <= s.margin_m * s.margin_m;
}

struct Moments {
  double volume, ixx, izz, volume_sigma;
};

Moments monte_carlo(const Shape& s, int samples) {
  std::mt19937_64 rng(7);
  const double ext = s.bounding_radius_m() + 1e-9;
  std::uniform_real_distribution<double> u(-ext, ext), w(-s.margin_m, s.margin_m);
  const double box = 4 * ext * ext * 2 * s.margin_m;
  double hits = 0, sxx = 0, szz = 0;
  for (int i = 0; i < samples; ++i) {
    const double x = u(rng), y = u(rng), z = w(rng);
    if (!inside(s, x, y, z)) continue;
    hits += 1;
    sxx += y * y + z * z;
    szz += x * x + y * y;
  }
  const double p = hits / samples;
  return {box * p, box * sxx / samples, box * szz / samples,
          box * std::sqrt(p * (1 - p) / samples)};
}

}  // namespace

TEST(Shapes, SphereMatchesClosedForm) {
  const Shape s = Shape::make(ShapeKind::kSphere, 0.2, 0.0);
  const MassProperties m = mass_properties(s, 900.0);
  const double r = 0.1;
  EXPECT_NEAR(m.volume_m3, 4.0 / 3.0 * kPi * r * r * r, 1e-15);
  // Round-off only: closed forms on both sides.
  EXPECT_NEAR(m.inertia_axial_kg_m2, 0.4 * m.mass_kg * r * r, 1e-14);
  EXPECT_NEAR(m.inertia_lateral_kg_m2, 0.4 * m.mass_kg * r * r, 1e-14);
}

TEST(Shapes, DiscAndSquareVolumesArePappusAndSlabSums) {
  const double d = 0.167, big = 1.0;
  const Shape disc = Shape::make(ShapeKind::kDisc, big, d);
  const double r = d / 2, a = big / 2 - r;
  // Pappus: cylinder + outer half torus (area pi r^2 / 2 at centroid a + 4 r / (3 pi)).
  const double pappus = kPi * a * a * d + 2 * kPi * (a + 4 * r / (3 * kPi)) * kPi * r * r / 2;
  EXPECT_NEAR(mass_properties(disc, 1.0).volume_m3, pappus, 1e-14);
  const Shape sq = Shape::make(ShapeKind::kSquare, 0.05, 0.006);
  const double rs = 0.003, as = 0.022;
  const double slab =
      8 * as * as * rs + 4 * 2 * as * kPi * rs * rs / 2 + 4.0 / 3.0 * kPi * rs * rs * rs;
  EXPECT_NEAR(mass_properties(sq, 1.0).volume_m3, slab, 1e-18);
  // The paper's field floe weighs 118 kg (PHYSICS.md s. 6; a flat cylinder is 118.0 kg, the
  // rounded rim removes a little).
  EXPECT_NEAR(mass_properties(disc, 900.0).mass_kg, 118.0, 12.0);
}

TEST(Shapes, InertiaAgreesWithMonteCarlo) {
  for (ShapeKind kind : {ShapeKind::kDisc, ShapeKind::kSquare}) {
    const Shape s = Shape::make(kind, 0.05, 0.012);
    const MassProperties m = mass_properties(s, 1.0);
    const Moments mc = monte_carlo(s, 4000000);
    // 5 sigma of the Monte Carlo estimate (binomial error of the hit fraction, relative).
    const double rel = 5.0 * mc.volume_sigma / mc.volume;
    EXPECT_NEAR(m.volume_m3, mc.volume, 5.0 * mc.volume_sigma);
    EXPECT_NEAR(m.inertia_lateral_kg_m2 / mc.ixx, 1.0, 2 * rel);
    EXPECT_NEAR(m.inertia_axial_kg_m2 / mc.izz, 1.0, 2 * rel);
  }
}

TEST(Shapes, FootprintColumnsCarryTheVolumeAndArea) {
  for (ShapeKind kind : {ShapeKind::kSphere, ShapeKind::kDisc, ShapeKind::kSquare}) {
    const Shape s = Shape::make(kind, 0.05, 0.006);
    for (int n = 1; n <= 5; ++n) {
      double v = 0, area = 0;
      for (const Column& c : footprint_columns(s, n)) {
        v += c.area_m2 * c.height_m;
        area += c.area_m2;
      }
      // The rim heights are rescaled so the volume is exact to round-off.
      EXPECT_NEAR(v / mass_properties(s, 1.0).volume_m3, 1.0, 1e-12);
      // Gauss rules: the footprint area converges exponentially; from 3 points it is within
      // 1e-3 (the sphere, all rim, is the slowest: 7e-4 at n = 3).
      if (n >= 3) {
        EXPECT_NEAR(area / s.footprint_area_m2(), 1.0, 1e-3)
            << static_cast<int>(kind) << " n=" << n;
      }
    }
  }
}

TEST(Shapes, ClosestPointOnCore) {
  const Shape sq = Shape::make(ShapeKind::kSquare, 0.05, 0.006);
  const Eigen::Vector3d q = closest_on_core(sq, {0.1, 0.01, 0.3});
  EXPECT_DOUBLE_EQ(q.x(), 0.022);
  EXPECT_DOUBLE_EQ(q.y(), 0.01);
  EXPECT_DOUBLE_EQ(q.z(), 0.0);
  const Shape disc = Shape::make(ShapeKind::kDisc, 1.0, 0.2);
  const Eigen::Vector3d p = closest_on_core(disc, {3.0, 4.0, -1.0});
  EXPECT_NEAR(p.norm(), 0.4, 1e-15);
  EXPECT_NEAR(p.x() / p.y(), 0.75, 1e-15);
}

// The support function against the solid itself: the farthest of many boundary points of the
// core along the direction, plus the margin (the swept sphere's reach in every direction).
TEST(Shapes, SupportIsTheFarthestSurfacePointAlongTheDirection) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (const ShapeKind kind : {ShapeKind::kSphere, ShapeKind::kDisc, ShapeKind::kSquare}) {
    const Shape s = Shape::make(kind, 0.05, 0.006);
    const std::vector<Eigen::Vector3d> boundary = core_boundary_samples(s, 4000);
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      double farthest = -1e9;
      for (const Eigen::Vector3d& p : boundary) farthest = std::max(farthest, p.dot(dir));
      const double truth = farthest + s.margin_m;
      EXPECT_GE(s.support_m(dir), truth - 1e-12) << static_cast<int>(kind);
      EXPECT_NEAR(s.support_m(dir), truth, 1e-6) << static_cast<int>(kind);  // sample spacing
    }
    EXPECT_NEAR(s.support_m(Eigen::Vector3d::UnitX()), 0.025, 1e-15);  // half the size
  }
}
