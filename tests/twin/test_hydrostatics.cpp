// Floating equilibrium (Archimedes, by an independent GSL integral of the solid's sections),
// a stack of N floes, and the heave natural period against the analytic value.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "archimedes.hpp"
#include "floe_experiments.hpp"
#include "twin/simulation.hpp"

using namespace wavetank::twin;
using namespace wavetank::twin::testing;

namespace {

void run_until(Simulation& sim, double t_s) {
  while (sim.time_s() < t_s) sim.step();
}

// A 1 m, 0.167 m field floe of `kind` with its quadrature's columns, and the field wave it
// floats in (A 1.5 m, 0.14 Hz, deep water) in `theory`: the set-up of the column-loop tests.
struct FieldFloeInWave {
  FieldFloeInWave(ShapeKind kind, WaveTheory theory, int quadrature)
      : shape(Shape::make(kind, 1.0, 0.167)),
        columns(footprint_columns(shape, quadrature)),
        arrays(columns),
        extent(column_extent(columns)),
        wave(spec(kind, theory), std::numeric_limits<double>::infinity(), 9.81) {}
  static WaveSpec spec(ShapeKind kind, WaveTheory theory) {
    Scene sc = basin(kind, 1.0, 0.167);
    sc.wave.amplitude_m = 1.5;
    sc.wave.frequency_hz = 0.14;
    sc.wave.theory = theory;
    return sc.wave;
  }
  Shape shape;
  std::vector<Column> columns;
  ColumnArrays arrays;
  ColumnExtent extent;
  WaveField wave;
};

}  // namespace

TEST(Hydrostatics, SettledDraftOfEachShapeIsArchimedes) {
  struct Case {
    ShapeKind kind;
    double size, thickness;
  };
  for (const Case c : {Case{ShapeKind::kSphere, 0.05, 0.05}, Case{ShapeKind::kDisc, 1.0, 0.167},
                       Case{ShapeKind::kSquare, 0.05, 0.006}}) {
    Scene s = basin(c.kind, c.size, c.thickness);
    Simulation sim(s);
    // Dropped 30 % of the thickness too high; damping (40 % of critical) settles it.
    sim.add_floe({0, 0, 0.3 * c.thickness}, Eigen::Vector3d::Zero(),
                 Eigen::Quaterniond::Identity());
    sim.compute_forces();
    run_until(sim, 40.0 * std::sqrt(c.thickness / 9.81) + 2.0);
    const Shape& shape = sim.shape();
    const double draft = shape.margin_m - sim.floes().x[0].z();
    const double truth = archimedes_draft(shape, sim.derived().mass.mass_kg, 1000.0);
    // The column model resolves the rounded rim's sections with 4 Gauss points: the waterline
    // cuts the rim, where the discrete columns approximate the section area to ~0.5 % for the
    // plates (mostly flat core) and ~0.6 % for the sphere (all rim): tolerances 0.3 % / 1 %.
    const double tol = c.kind == ShapeKind::kSphere ? 1e-2 : 3e-3;
    EXPECT_NEAR(draft / truth, 1.0, tol) << "shape " << static_cast<int>(c.kind);
    EXPECT_LT(sim.floes().v[0].norm(), 1e-4);  // at rest
  }
}

TEST(Hydrostatics, StackOfFloesFloatsAtTheArchimedesDepth) {
  for (int n : {2, 4}) {
    Scene s = basin(ShapeKind::kSquare, 0.05, 0.006);
    s.floes.collision_time_s.reset();
    s.floes.stiffness_n_per_m = 2.0e4;  // stiff: overlaps ~ load / k < 1e-5 m
    // A buoyant floe pinned under others is unstable to sliding out sideways; friction holds
    // the stack as it holds a real one.
    s.floes.friction = 0.5;
    Simulation sim(s);
    const double d = 0.006;
    for (int k = 0; k < n; ++k) {
      sim.add_floe({0, 0, -0.5 * d + k * d * 1.0001 + 0.3 * d}, Eigen::Vector3d::Zero(),
                   Eigen::Quaterniond::Identity());
    }
    sim.compute_forces();
    run_until(sim, 4.0);
    const Shape& shape = sim.shape();
    const double m = sim.derived().mass.mass_kg;
    const double v_floe = sim.derived().mass.volume_m3;
    // Archimedes for the stack: n m = rho_w (full floes below + the partial one).
    const double wet_volume = n * m / 1000.0;
    const int full = static_cast<int>(std::floor(wet_volume / v_floe));
    const double partial = archimedes_draft(shape, (wet_volume - full * v_floe) * 1000.0, 1000.0);
    const double bottom_truth = -(full * d + partial);
    const double bottom = sim.floes().x[0].z() - shape.margin_m;
    // Each contact overlaps by its load / k (< 1.5e-5 m here) and the column model is
    // good to 0.5 % of a draft (test above): 6e-5 m covers both for four floes.
    EXPECT_NEAR(bottom, bottom_truth, 6e-5) << n << " floes";
    for (int k = 0; k < n; ++k) EXPECT_LT(sim.floes().v[k].norm(), 1e-3);
  }
}

TEST(Hydrostatics, HeavePeriodIsAnalytic) {
  // Density 500: the waterline sits on the mid-plane, where every column crosses it and the
  // waterplane is the whole footprint: omega^2 = rho_w g A / m (added mass off; with it:
  // test_added_mass.cpp).
  for (ShapeKind kind : {ShapeKind::kDisc, ShapeKind::kSquare}) {
    Scene s = basin(kind, 0.5, 0.1, 500.0);
    inviscid(s);
    Simulation sim(s);
    const double a0 = 0.005;  // 10 % of the half thickness: stays on the linear stretch
    sim.add_floe({0, 0, a0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
    sim.compute_forces();
    const double area = column_area_m2(sim, s.hydro.quadrature);
    const double omega = std::sqrt(1000.0 * 9.81 * area / sim.derived().mass.mass_kg);
    const double period = 2 * 3.14159265358979323846 / omega;
    const std::vector<double> up_crossings = heave_up_crossings(sim, 10.5 * period);
    ASSERT_GE(up_crossings.size(), 9u);
    const double measured =
        (up_crossings.back() - up_crossings.front()) / (up_crossings.size() - 1);
    // Velocity Verlet's phase error is (omega dt)^2 / 24 ~ 1e-4 at the auto step.
    EXPECT_NEAR(measured / period, 1.0, 1e-3);
    // And the analytic waterplane area is the footprint (quadrature converged to 1e-4).
    EXPECT_NEAR(area / sim.shape().footprint_area_m2(), 1.0, 1e-4);
  }
}

TEST(Hydrostatics, FloeOutOfWaterFeelsNoWater) {
  Scene s = basin(ShapeKind::kSquare, 0.05, 0.006);
  Simulation sim(s);
  sim.add_floe({0, 0, 0.5}, {0.3, 0, 0}, Eigen::Quaterniond::Identity());
  sim.compute_forces();
  const double m = sim.derived().mass.mass_kg;
  EXPECT_DOUBLE_EQ(sim.floes().f[0].x(), 0.0);
  EXPECT_DOUBLE_EQ(sim.floes().f[0].z(), -m * 9.81);
}

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same_bits(const WetState& a, const WetState& b) {
  return same_bits(a.volume_m3, b.volume_m3) && same_bits(a.wetted_area_m2, b.wetted_area_m2) &&
         same_bits(a.centre.x(), b.centre.x()) && same_bits(a.centre.y(), b.centre.y()) &&
         same_bits(a.centre.z(), b.centre.z()) && same_bits(a.water.u_m_per_s, b.water.u_m_per_s) &&
         same_bits(a.water.az_m_per_s2, b.water.az_m_per_s2);
}

}  // namespace

// Floes deep enough that every column end is under the surface skip the surface per column
// (below_surface): the state is bitwise the full quadrature's, for floes level and tilted,
// linear and second-order waves (the inline and the general surface), and the bound never
// claims a floe with a column end above the water.
TEST(Hydrostatics, SubmergedSkipIsBitwiseTheQuadrature) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  long skipped = 0, partly = 0;
  for (WaveTheory theory : {WaveTheory::kLinear, WaveTheory::kStokes2}) {
    for (int quadrature = 1; quadrature <= 3; ++quadrature) {
      const FieldFloeInWave w(ShapeKind::kDisc, theory, quadrature);
      const Shape& shape = w.shape;
      const ColumnArrays& arrays = w.arrays;
      const ColumnExtent& extent = w.extent;
      const WaveField& wave = w.wave;
      for (int n = 0; n < 3000; ++n) {
        const double t = 30.0 + 20.0 * u(rng);
        const double x = 300.0 * u(rng);
        Pose p;
        // From a floe's size below the surface to just under it, level and tilted.
        p.x = Eigen::Vector3d(x, 0.0, wave.elevation(x, t) - 0.6 + 0.5 * u(rng));
        p.r = Eigen::AngleAxisd(0.5 * u(rng), Eigen::Vector3d(u(rng), u(rng), 0.0).normalized())
                  .toRotationMatrix();
        const WetState full = wet_state(shape, arrays, p, wave, t);
        const WetState fast = wet_state(shape, arrays, p, wave, t, &extent);
        ASSERT_TRUE(same_bits(full, fast)) << "n " << n;
        const bool skip =
            below_surface(extent, p.x, p.r(2, 2), wave.local(x, t, shape.bounding_radius_m()));
        if (skip) {
          // Whole under water: the columns' exact volume.
          ASSERT_NEAR(full.volume_m3, mass_properties(shape, 1.0).volume_m3, 1e-14);
          ++skipped;
        } else if (full.volume_m3 < mass_properties(shape, 1.0).volume_m3 * (1.0 - 1e-12)) {
          ++partly;
        }
      }
    }
  }
  EXPECT_GT(skipped, 3000);
  EXPECT_GT(partly, 1000);
}

// The quadrature's column loop built for AVX (four columns per instruction, chosen at run time)
// gives the same bits as the x86-64 baseline build: every shape, quadrature 1-3, the inline and
// the general surface (linear, second order), floes partly wet, whole under water, level,
// tilted and on edge (flat columns).
TEST(Hydrostatics, AvxColumnLoopIsBitwiseTheBaseline) {
  if (!column_loop_has_avx()) GTEST_SKIP() << "this CPU has no AVX: only the baseline loop runs";
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  long partly = 0, compared = 0;
  for (ShapeKind kind : {ShapeKind::kDisc, ShapeKind::kSquare, ShapeKind::kSphere}) {
    for (WaveTheory theory : {WaveTheory::kLinear, WaveTheory::kStokes2}) {
      for (int quadrature = 1; quadrature <= 3; ++quadrature) {
        const FieldFloeInWave w(kind, theory, quadrature);
        const Shape& shape = w.shape;
        const ColumnArrays& arrays = w.arrays;
        const ColumnExtent& extent = w.extent;
        const WaveField& wave = w.wave;
        for (int n = 0; n < 1000; ++n) {
          const double t = 30.0 + 20.0 * u(rng);
          const double x = 300.0 * u(rng);
          Pose p;
          p.x = Eigen::Vector3d(x, 0.0, wave.elevation(x, t) - 0.1 + 0.4 * u(rng));
          // Level to 1.2 rad, and every tenth on its edge (the body axis horizontal).
          const double tilt = n % 10 == 0 ? 0.5 * 3.141592653589793 : 1.2 * u(rng);
          p.r = Eigen::AngleAxisd(tilt, Eigen::Vector3d(u(rng), u(rng), 0.0).normalized())
                    .toRotationMatrix();
          const WaveInstant now = wave.instant(t);
          for (const ColumnExtent* e : {static_cast<const ColumnExtent*>(nullptr), &extent}) {
            const WetState fast = wet_state(IsaChoice::kAuto, shape, arrays, p, wave, now, e);
            const WetState base = wet_state(IsaChoice::kBaseline, shape, arrays, p, wave, now, e);
            ASSERT_TRUE(same_bits(fast, base)) << "n " << n << " quadrature " << quadrature;
            ++compared;
          }
          const WetState w = wet_state(shape, arrays, p, wave, t);
          partly +=
              w.volume_m3 > 0.0 && w.volume_m3 < mass_properties(shape, 1.0).volume_m3 * 0.999;
        }
      }
    }
  }
  EXPECT_EQ(compared, 36000);
  EXPECT_GT(partly, 5000);
}
