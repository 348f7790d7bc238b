// The plates' contact is one potential (src/twin/face_contact.hpp): the force and torques the
// geometry reports are the exact gradient of its felt distance, checked against central
// differences of the felt distance itself; and the join's shape.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "floe_experiments.hpp"
#include "plate_poses.hpp"
#include "scene_helpers.hpp"
#include "twin/contact_normal.hpp"
#include "twin/face_contact.hpp"
#include "twin/shapes.hpp"
#include "twin/simulation.hpp"
#include "twin/twin.hpp"

namespace wavetank::twin {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Felt {
  bool touching = false;
  double distance_m = 0.0;  // G = reach - overlap
};

Felt felt(const Shape& shape, const std::vector<Eigen::Vector3d>& samples, const Pose& a,
          const Pose& b) {
  const ContactGeometry g = contact_between(shape, samples, a, b, IsaChoice::kAuto, FaceLaw::kJoin);
  return {g.touching, 2.0 * shape.margin_m - g.overlap_m};
}

// A pose turned by `angle` about the world axis `axis` through its centre.
Pose turned(const Pose& p, int axis, double angle) {
  Pose q = p;
  q.r = Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)).toRotationMatrix() * p.r;
  return q;
}

Pose moved(const Pose& p, int axis, double step) {
  Pose q = p;
  q.x += step * Eigen::Vector3d::Unit(axis);
  return q;
}

// Central differences of G over the 12 coordinates (A's and B's translations and turns), at
// steps h and 2h; false where they disagree (a kink of G between: a tie of two closest pairs,
// the edge of a clamp), so the pose says nothing about the gradient.
bool finite_gradient(const Shape& shape, const std::vector<Eigen::Vector3d>& samples, const Pose& a,
                     const Pose& b, double h, double (&out)[12]) {
  for (int k = 0; k < 12; ++k) {
    const bool on_b = k >= 6, turn = (k % 6) >= 3;
    const int axis = k % 3;
    auto at = [&](double s) {
      const Pose& p = on_b ? b : a;
      const Pose q = turn ? turned(p, axis, s) : moved(p, axis, s);
      const Felt f = on_b ? felt(shape, samples, a, q) : felt(shape, samples, q, b);
      return f;
    };
    const Felt p1 = at(h), m1 = at(-h), p2 = at(2 * h), m2 = at(-2 * h);
    if (!(p1.touching && m1.touching && p2.touching && m2.touching)) return false;
    const double d1 = (p1.distance_m - m1.distance_m) / (2 * h);
    const double d2 = (p2.distance_m - m2.distance_m) / (4 * h);
    if (std::fabs(d1 - d2) > 1e-6) return false;
    out[k] = d1;
  }
  return true;
}

struct Case {
  Pose a, b;
};

// Plate pairs in contact: stacked near-parallel (tilt 0-25 degrees, offsets up to a diameter),
// tilted at any angle, and crossed.
std::vector<Case> cases(const Shape& shape, std::mt19937_64& rng, int count) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double size = shape.core_half_m + shape.margin_m, reach = 2.0 * shape.margin_m;
  std::vector<Case> out;
  while (static_cast<int>(out.size()) < count) {
    Case c;
    const int kind = static_cast<int>(out.size()) % 3;
    if (kind == 0) {
      const double tilt = 25.0 * kDeg * 0.5 * (1.0 + u(rng));
      const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), 0.0).normalized();
      c.b.r = Eigen::AngleAxisd(tilt, axis).toRotationMatrix() *
              Eigen::AngleAxisd(kDeg * 180 * u(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      c.b.x = Eigen::Vector3d(size * u(rng), size * u(rng), reach * (0.9 + 0.1 * u(rng)));
    } else {
      c.b.r = testing::random_rotation(rng);
      c.b.x = Eigen::Vector3d(u(rng), u(rng), u(rng)) * (kind == 1 ? 1.5 : 0.5) * size;
    }
    if (contact_between(shape, core_boundary_samples(shape, 16), c.a, c.b, IsaChoice::kAuto,
                        FaceLaw::kJoin)
            .touching) {
      out.push_back(c);
    }
  }
  return out;
}

void expect_gradient(ShapeKind kind) {
  const Shape shape = Shape::make(kind, 1.0, 0.167);
  const std::vector<Eigen::Vector3d> samples = core_boundary_samples(shape, 16);
  std::mt19937_64 rng(kind == ShapeKind::kDisc ? 11 : 12);
  const std::vector<Case> all = cases(shape, rng, 600);
  int checked = 0, face = 0;
  double worst = 0.0;
  for (const Case& c : all) {
    double fd[12];
    // The squares' closest pair is refined by golden section (its distance good to ~1e-11 m):
    // a longer step keeps that noise out of the differences.
    const double h = kind == ShapeKind::kDisc ? 1e-6 : 1e-4;
    if (!finite_gradient(shape, samples, c.a, c.b, h, fd)) continue;
    const ContactGeometry g =
        contact_between(shape, samples, c.a, c.b, IsaChoice::kAuto, FaceLaw::kJoin);
    const Eigen::Vector3d push_a = -g.push;
    for (int k = 0; k < 3; ++k) {
      const double err[4] = {fd[k] - push_a[k], fd[3 + k] - g.turn_a[k], fd[6 + k] - g.push[k],
                             fd[9 + k] - g.turn_b[k]};
      for (double e : err) worst = std::max(worst, std::fabs(e));
    }
    ++checked;
    // The reference term has weight where the drop is below the join.
    face += (g.point - 0.5 * (c.a.x + c.b.x)).norm() < 0.5 * shape.core_half_m;
  }
  EXPECT_GT(checked, 500) << "most poses are smooth";
  EXPECT_GT(face, checked / 20) << "the face term is exercised";
  EXPECT_LT(worst, 2e-6) << "force and torques are the felt distance's gradient";
}

TEST(FaceContact, TheDiscsForceAndTorquesAreTheGradientOfOneFeltDistance) {
  expect_gradient(ShapeKind::kDisc);
}

TEST(FaceContact, TheSquaresForceAndTorquesAreTheGradientOfOneFeltDistance) {
  expect_gradient(ShapeKind::kSquare);
}

TEST(FaceContact, TheJoinIsSmoothAndNeverFeelsMoreThanTheClosestPair) {
  const double s1 = 0.04;
  double last = 0.0;
  for (int i = 0; i <= 2000; ++i) {
    const double s = 1.5 * s1 * i / 2000.0;
    const FaceJoin j = face_join(s, s1);
    const double q = 1e-9;
    if (s < s1 * (1 - 1e-6)) {
      EXPECT_NEAR(j.per_join, (face_join(s, s1 + q).psi - face_join(s, s1 - q).psi) / (2 * q),
                  1e-6);
    }
    EXPECT_LE(j.psi, s + 1e-18);
    EXPECT_GE(j.psi, last - 1e-18);  // monotone
    last = j.psi;
    const double h = 1e-7;
    if (s > h && std::fabs(s - s1) > h) {
      EXPECT_NEAR(j.slope, (face_join(s + h, s1).psi - face_join(s - h, s1).psi) / (2 * h), 1e-6);
    }
  }
  EXPECT_EQ(face_join(0.0, s1).slope, 0.0);
  EXPECT_EQ(face_join(s1, s1).slope, 1.0);
  EXPECT_NEAR(face_join(s1 * (1 - 1e-9), s1).slope, 1.0, 1e-8);  // C1 at the end of the join
}

TEST(FaceContact, ParallelPlatesFeelTheirGapAtTheReferencePoints) {
  for (ShapeKind kind : {ShapeKind::kDisc, ShapeKind::kSquare}) {
    const Shape shape = Shape::make(kind, 1.0, 0.167);
    const std::vector<Eigen::Vector3d> samples = core_boundary_samples(shape, 16);
    const double reach = 2.0 * shape.margin_m;
    for (double offset : {0.0, 0.2, 0.5}) {
      Pose a, b;
      b.x = Eigen::Vector3d(offset, 0.1 * offset, reach - 0.01);
      const ContactGeometry g =
          contact_between(shape, samples, a, b, IsaChoice::kAuto, FaceLaw::kJoin);
      ASSERT_TRUE(g.touching);
      EXPECT_NEAR(g.overlap_m, 0.01, 1e-12);
      EXPECT_NEAR((g.push - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
      // The force through the midpoint of the centres: no torque about it.
      const Eigen::Vector3d mid = 0.5 * (a.x + b.x);
      const Eigen::Vector3d about_mid =
          g.turn_a + g.turn_b + (a.x - mid).cross(-g.push) + (b.x - mid).cross(g.push);
      EXPECT_NEAR(about_mid.norm(), 0.0, 1e-12);
      EXPECT_NEAR((g.turn_b - (Eigen::Vector3d(mid.x(), mid.y(), 0) - b.x).cross(g.push)).norm(),
                  0.0, 1e-9);
    }
  }
}

// A field plate (Table 4's stiffness, e = 1: no dashpot) landing tilted 5-45 degrees, 0.1 m off
// centre, at 1-11 m/s onto a fixed flat one (floe_experiments.hpp, the drop of build/release/
// drop_energy): it gives back the energy it brought, within 0.5 % at a step of 0.1 ms (the
// integrator's error at the joins and the squares' edges: 0.7 % at 0.3 ms, 2 % once). The lens
// and sample centroids the force acted at until session 14 gave back up to 1.6x (discs) and
// 1.8x (squares) of it, and some drops lost 17 % (docs/twin.md).
TEST(FaceContact, APlateLandingTiltedGivesBackTheEnergyItBrought) {
  for (const ShapeKind kind : {ShapeKind::kDisc, ShapeKind::kSquare}) {
    double lo = 1.0, hi = 1.0;
    for (const double tilt_deg : {5.0, 10.0, 20.0, 30.0, 45.0}) {
      for (const double speed : {1.0, 3.0, 7.0, 11.0}) {
        const testing::DropEnergy e =
            testing::drop_energy(kind, tilt_deg, speed, 1e-4, FaceLaw::kJoin);
        ASSERT_GT(e.ratio, 0.0) << "still touching after 1 s";
        EXPECT_NEAR(e.ratio, 1.0, 5e-3) << tilt_deg << " deg at " << speed << " m/s";
        lo = std::min(lo, e.ratio);
        hi = std::max(hi, e.ratio);
      }
    }
    std::printf("%s: energy after / before %.4f-%.4f\n",
                kind == ShapeKind::kDisc ? "discs" : "squares", lo, hi);
  }
}

// Friction only takes energy: 200 frictional landings (mu 0.35, e = 1: no dashpot) of a field
// disc tilted 0-30 degrees about a random axis, 0.4 m off centre at most, at 1-11 m/s with a
// sideways part, dt 0.1 ms: none leaves with more than 0.5 % above what it brought (measured: at
// most 0.9993; at 0.3 ms one that crossed cores read 1.0054, the step's error). The centroid
// law, contact.face centroid, returns up to 2.7x here (measured, docs/twin.md).
TEST(FaceContact, FrictionalLandingsOnlyLoseEnergy) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    // One draw per statement: the order of the draws is the code's, not the compiler's.
    testing::Landing landing;
    landing.friction = 0.35;
    const double tilt = 15.0 * kDeg * (1.0 + u(rng));
    const double ax = u(rng), ay = u(rng);
    const double v = 6.0 + 5.0 * u(rng);
    const double x = 0.4 * u(rng), y = 0.4 * u(rng);
    const double vx = 0.5 * v * u(rng), vy = 0.5 * v * u(rng);
    landing.orientation =
        Eigen::Quaterniond(Eigen::AngleAxisd(tilt, Eigen::Vector3d(ax, ay, 0.0).normalized()));
    landing.offset_m = {x, y, 0.7};
    landing.velocity_m_per_s = {vx, vy, -v};
    const testing::DropEnergy e =
        testing::landing_energy(ShapeKind::kDisc, landing, 1e-4, FaceLaw::kJoin);
    ASSERT_GT(e.ratio, 0.0) << "still touching after 1 s, trial " << trial;
    worst = std::max(worst, e.ratio);
  }
  std::printf("frictional landings: energy after / before at most %.4f\n", worst);
  EXPECT_LT(worst, 1.005);
}

// The off-centre floe of Contacts.FaceToFace*StackHasNoSpuriousTorque under the join: it tilts
// until the force point is under its centre, by less than 0.26 degrees, and does not slide.
TEST(FaceContact, AFloeRestingOffCentreNeitherTipsNorSlides) {
  for (const ShapeKind kind : {ShapeKind::kDisc, ShapeKind::kSquare}) {
    const testing::Resting r = testing::rest_off_centre(kind, FaceLaw::kJoin);
    EXPECT_GT(r.axis_z, 0.99999);
    EXPECT_NEAR(r.x_m, 0.015, 1e-4);
  }
}

// The scene key: `contact.face` is join by default, `centroid` on request, reported in
// settings.contact_face (the law in force: `point` for spheres); the join's stiffer rocking halves
// the rocking mode's share of the step rule (kJoinRockingFactor: the step 1 / sqrt(2) of the point
// law's where rocking sets it, as for every plate); another value is refused naming the field.
TEST(FaceContact, TheSceneChoosesTheFaceLawAndTheRunSaysWhich) {
  const std::string base =
      "name: t\ndomain: {x_min_m: -2, barrier_x_m: 2, width_m: 4, sides: periodic, "
      "water_depth_m: 10}\nwave: {amplitude_m: 0, frequency_hz: 1}\nfloes: {shape: SHAPE, "
      "size_m: 1, thickness_m: 0.167, density_kg_m3: 900, stiffness_n_per_m: 167000}\n"
      "supply: {placed: [{position_m: [0, 0, 0]}]}\nrun: {duration_s: 0.05, dt_safety: 0.4}\n";
  SimulationOptions o;
  o.threads = 1;
  for (const char* shape : {"disc", "square", "sphere"}) {
    std::string scene = base;
    scene.replace(scene.find("SHAPE"), 5, shape);
    const Scene d = parse_scene(scene, "t.scene.yaml");
    EXPECT_EQ(d.contact.face, FaceLaw::kJoin);
    const bool sphere = std::string(shape) == "sphere";
    const nlohmann::json join = simulate(d, o);
    // The law in force: a sphere has no face, so it reports the point law under either key.
    EXPECT_EQ(join["settings"]["contact_face"], sphere ? "point" : "join") << shape;
    const Scene c = parse_scene(scene + "contact: {face: centroid}\n", "t.scene.yaml");
    EXPECT_EQ(c.contact.face, FaceLaw::kCentroid);
    const nlohmann::json centroid = simulate(c, o);
    EXPECT_EQ(centroid["settings"]["contact_face"], sphere ? "point" : "centroid") << shape;
    EXPECT_EQ(parse_scene(scene + "contact: {face: join}\n", "t.scene.yaml").contact.face,
              FaceLaw::kJoin);
    const double ratio = join["settings"]["dt_limit_s"].get<double>() /
                         centroid["settings"]["dt_limit_s"].get<double>();
    ASSERT_EQ(centroid["settings"]["dt_limited_by"], "contact rocking") << shape;
    // Spheres keep the point law (no face), so their step does not move.
    EXPECT_NEAR(ratio, sphere ? 1.0 : 1.0 / std::sqrt(kJoinRockingFactor), 1e-12) << shape;
  }
  try {
    std::string scene = base;
    scene.replace(scene.find("SHAPE"), 5, "disc");
    parse_scene(scene + "contact: {face: lens}\n", "t.scene.yaml");
    FAIL() << "contact.face: lens accepted";
  } catch (const wavetank::InputError& e) {
    EXPECT_EQ(e.field().rfind("contact.face", 0), 0u) << e.field();
  }
}

}  // namespace
}  // namespace wavetank::twin
