// Kernels of the twin's hot loop: narrow-phase contact of a stacked and a rim-to-rim pair,
// the footprint quadrature of one floe, and a whole step of a tank strip.

#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>
#include "core/run_file.hpp"

#include "twin/broad_phase.hpp"
#include "twin/buoyancy.hpp"
#include "twin/contact_normal.hpp"
#include "twin/drag.hpp"
#include "twin/face_contact.hpp"
#include "twin/floe_order.hpp"
#include "twin/granular.hpp"
#include "twin/hooke_history.hpp"
#include "twin/integrator.hpp"
#include "twin/simulation.hpp"
#include "twin/twin.hpp"
#include "waves/dispersion.hpp"

using namespace wavetank::twin;

// Narrow phase of one pair: floe a at the origin, b at `position` turned by `turn`.
static void contact_loop(benchmark::State& state, const Shape& s, const Eigen::Vector3d& position,
                         const Eigen::AngleAxisd& turn = Eigen::AngleAxisd::Identity()) {
  const auto samples = core_boundary_samples(s, 16);
  Pose a, b;
  b.x = position;
  b.r = turn.toRotationMatrix();
  for (auto _ : state) benchmark::DoNotOptimize(contact_between(s, samples, a, b));
}

static void BM_ContactStacked(benchmark::State& state) {
  contact_loop(state, Shape::make(ShapeKind::kSquare, 0.05, 0.006),
               Eigen::Vector3d(0.01, 0.005, 0.0059));
}
BENCHMARK(BM_ContactStacked);

static void BM_ContactRimToRim(benchmark::State& state) {
  contact_loop(state, Shape::make(ShapeKind::kDisc, 1.0, 0.167), Eigen::Vector3d(0.99, 0.1, 0.02),
               Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()));
}
BENCHMARK(BM_ContactRimToRim);

static void BM_WetState(benchmark::State& state) {
  const Shape s = Shape::make(ShapeKind::kSquare, 0.05, 0.006);
  const ColumnArrays columns(footprint_columns(s, static_cast<int>(state.range(0))));
  WaveSpec w;
  w.amplitude_m = 0.02;
  w.frequency_hz = 0.86;
  const WaveField field(w, 0.515, 9.81);
  Pose p;
  p.x = Eigen::Vector3d(0.3, 0, -0.002);
  double t = 10.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(wet_state(s, columns, p, field, t));
    t += 1e-4;
  }
}
BENCHMARK(BM_WetState)->Arg(1)->Arg(2)->Arg(3);

// A field disc (quadrature 2, the field scenes') in the field wave, slightly tilted.
struct FieldDisc {
  Shape s = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  std::vector<Column> cols = footprint_columns(s, 2);
  ColumnArrays columns{cols};
  ColumnExtent extent = column_extent(cols);
  WaveField field{[] {
                    WaveSpec w;
                    w.amplitude_m = 1.5;
                    w.frequency_hz = 0.14;
                    return w;
                  }(),
                  std::numeric_limits<double>::infinity(), 9.81};
  Pose p = [] {
    Pose pose;
    pose.r = Eigen::AngleAxisd(0.05, Eigen::Vector3d(0.6, 0.8, 0.0)).toRotationMatrix();
    return pose;
  }();
};

// The field disc with the dry / submerged bounds on as in the simulation: range 0 floats at
// the surface (the column loop with the surface inline), range 1 is 0.3 m under it (the pile's
// lower layers: the submerged skip).
static void BM_WetStateFieldDisc(benchmark::State& state) {
  FieldDisc f;
  double t = 100.0;
  const double depth = state.range(0) == 0 ? 0.0 : 0.3;
  for (auto _ : state) {
    f.p.x = Eigen::Vector3d(10.0, 1.0, f.field.elevation(10.0, t) - depth);
    benchmark::DoNotOptimize(wet_state(f.s, f.columns, f.p, f.field, t, &f.extent));
    t += 3e-3;
  }
}
BENCHMARK(BM_WetStateFieldDisc)->Arg(0)->Arg(1);

// The same floe at the surface with the ramp made once (the WaveInstant form the step can use)
// and the column loop's two builds: range 0 the run-time choice (AVX where the CPU has it), 1
// the x86-64 baseline (SSE2) build; the same bits (docs/performance.md section 4).
static void BM_WetStateFieldDiscIsa(benchmark::State& state) {
  FieldDisc f;
  const IsaChoice isa = state.range(0) == 0 ? IsaChoice::kAuto : IsaChoice::kBaseline;
  double t = 100.0;
  for (auto _ : state) {
    const WaveInstant now = f.field.instant(t);
    f.p.x = Eigen::Vector3d(10.0, 1.0, f.field.elevation(10.0, t));
    benchmark::DoNotOptimize(wet_state(isa, f.s, f.columns, f.p, f.field, now, &f.extent));
    t += 3e-3;
  }
}
BENCHMARK(BM_WetStateFieldDiscIsa)->Arg(0)->Arg(1);

// The local surface at a floe (once per floe and step): range 0 the library's cos / sin of
// the phase (a field without the phase table), 1 the phase table the simulation builds
// (the node's cos / sin by the series, the instant's time part by angle addition; docs/
// performance.md section 4 "The lens and the phase").
static void BM_LocalSurface(benchmark::State& state) {
  FieldDisc f;
  if (state.range(0) == 1) f.field.tabulate_phase(-300.0, 900.0);
  const WaveInstant now = f.field.instant(100.0);
  double x = 10.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.field.local(x, now, 0.5));
    x += 0.37;
    if (x > 600.0) x -= 590.0;
  }
}
BENCHMARK(BM_LocalSurface)->Arg(0)->Arg(1);

// The force point of a face-to-face pair (the lens pressure centroid): B 0.15 m above A,
// offset 0.3 m and tilted 3 degrees, so the pressure is clipped across part of the lens.
static void BM_DiscForcePoint(benchmark::State& state) {
  const Shape s = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  const Eigen::Vector3d ca(300.0, 1.0, 0.0), d(0.3, 0.1, 0.15);
  const Eigen::Vector3d na = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d nb =
      Eigen::AngleAxisd(0.052, Eigen::Vector3d(0.6, 0.8, 0.0)).toRotationMatrix().col(2);
  const Eigen::Vector3d exact = ca + 0.5 * d;
  double overlap = 0.017;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        disc_force_point(ca, d, na, nb, s.core_half_m, 2.0 * s.margin_m, overlap, exact));
    overlap = overlap < 0.02 ? overlap + 1e-7 : 0.017;
  }
}
BENCHMARK(BM_DiscForcePoint);

// The face-to-face join of the same stacked pair (contact.face join, face_contact.hpp) on top
// of its closest pair.
static void BM_FaceJoin(benchmark::State& state) {
  const Shape s = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  Pose a, b;
  a.x = Eigen::Vector3d(300.0, 1.0, 0.0);
  b.x = a.x + Eigen::Vector3d(0.3, 0.1, 0.15);
  b.r = Eigen::AngleAxisd(0.052, Eigen::Vector3d(0.6, 0.8, 0.0)).toRotationMatrix();
  const ContactGeometry closest = closest_contact(s, {}, a, b);
  for (auto _ : state) {
    ContactGeometry g = closest;
    join_face_contact(s, a, b, g);
    benchmark::DoNotOptimize(g);
  }
}
BENCHMARK(BM_FaceJoin);

static void BM_TankStep(benchmark::State& state) {
  wavetank::RunSpec run;
  run.id = "bench";
  run.water_depth_m = 0.515;
  run.barrier_x_m = 15.0;
  Scene scene = scene_from_run(run, 0.025, 0.86, Fidelity::kDefault);
  scene.domain.width_m *= static_cast<double>(state.range(0));
  Simulation sim(scene);
  sim.place_initial_cover();
  sim.compute_forces();
  for (int i = 0; i < 2000; ++i) sim.step();  // past the ramp's first contacts
  for (auto _ : state) sim.step();
  state.counters["floes"] = static_cast<double>(sim.floes().size());
  state.counters["floe_steps_per_s"] = benchmark::Counter(
      static_cast<double>(sim.floes().size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_TankStep)->Arg(1)->Arg(8)->Unit(benchmark::kMicrosecond);

// One step of a field cover with the hydrodynamic loads every `range(0)` steps
// (hydrodynamics.every_steps; docs/twin.md "Field cases at speed"): 1 m discs of Table 4 in
// three layers at C 0.8 over 100 m of a 3.75 m periodic strip (801 floes, one thread: below
// the parallel threshold) in the H 2.5 m, lambda 100 m deep-water wave, the field scenes' water
// (bottom-layer drag, quadrature 2) and near step (dt_safety 0.4); timed after 500 steps.
static void BM_FieldStepHeldHydro(benchmark::State& state) {
  Scene scene;
  scene.name = "bench_field";
  scene.domain.x_min_m = 0.0;
  scene.domain.barrier_x_m = 200.0;
  scene.domain.width_m = 3.75;
  scene.domain.sides = SideBoundary::kPeriodic;
  scene.domain.water_depth_m = std::numeric_limits<double>::infinity();
  scene.wave.amplitude_m = 1.25;
  scene.wave.frequency_hz = 1.0 / std::sqrt(2.0 * wavetank::waves::kPi * 100.0 / 9.81);
  scene.wave.ramp_periods = 0.0;
  scene.floes.shape = ShapeKind::kDisc;
  scene.floes.size_m = 1.0;
  scene.floes.thickness_m = 0.167;
  scene.floes.density_kg_m3 = 900.0;
  scene.floes.friction = 0.35;
  scene.floes.restitution = 0.25;
  scene.floes.collision_time_s.reset();
  scene.floes.stiffness_n_per_m = 167000.0;
  scene.supply.initial_concentration = 0.8;
  scene.supply.initial_x_from_m = 90.0;
  scene.supply.initial_x_to_m = 190.0;
  scene.supply.initial_layers = 3;
  scene.hydro.drag_on = DragOn::kBottomLayer;
  scene.hydro.quadrature = 2;
  scene.hydro.every_steps = static_cast<int>(state.range(0));
  scene.run.dt_safety = 0.4;
  Simulation sim(scene);
  sim.place_initial_cover();
  sim.compute_forces();
  for (int i = 0; i < 500; ++i) sim.step();
  for (auto _ : state) sim.step();
  state.counters["floes"] = static_cast<double>(sim.floes().size());
  state.counters["floe_steps_per_s"] = benchmark::Counter(
      static_cast<double>(sim.floes().size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_FieldStepHeldHydro)->Arg(1)->Arg(4)->Arg(8)->Unit(benchmark::kMicrosecond);

// ---- Kernels listed in issue 7: narrow phase per shape pair, contact forces, hydrodynamics,
// integrator, broad phase, and the granular engine of the LAMMPS peer benchmark.

static void BM_ContactSpheres(benchmark::State& state) {
  contact_loop(state, Shape::make(ShapeKind::kSphere, 1.0, 1.0), Eigen::Vector3d(0.95, 0.1, 0.05));
}
BENCHMARK(BM_ContactSpheres);

static void BM_ContactDiscsStacked(benchmark::State& state) {
  contact_loop(state, Shape::make(ShapeKind::kDisc, 1.0, 0.167), Eigen::Vector3d(0.3, 0.1, 0.16));
}
BENCHMARK(BM_ContactDiscsStacked);

// Field discs in random poses: `touching` pairs with the cores closer than the reach (any
// orientation: mostly the general, non-parallel case), or pairs the caller's bounding-sphere
// test passes that do not touch (the early-out). 64 poses cycled.
static void disc_pose_loop(benchmark::State& state, bool touching) {
  const Shape s = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  const double bound = 2.0 * s.bounding_radius_m();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-bound, bound);
  const auto samples = core_boundary_samples(s, 16);
  std::vector<Pose> a, b;
  while (a.size() < 64) {
    Pose p, q;
    p.r = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
    q.r = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
    q.x = Eigen::Vector3d(u(rng), u(rng), u(rng));
    if (q.x.norm() >= bound) continue;
    if (contact_between(s, samples, p, q).touching != touching) continue;
    a.push_back(p);
    b.push_back(q);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(contact_between(s, samples, a[i], b[i]));
    i = (i + 1) & 63;
  }
}
static void BM_ContactDiscsGeneral(benchmark::State& state) { disc_pose_loop(state, true); }
BENCHMARK(BM_ContactDiscsGeneral);
static void BM_ContactDiscsEarlyOut(benchmark::State& state) { disc_pose_loop(state, false); }
BENCHMARK(BM_ContactDiscsEarlyOut);

// A rafted pair: the upper disc tilted 3 degrees on the lower one (face to face, not parallel).
static void BM_ContactDiscsTiltedStack(benchmark::State& state) {
  contact_loop(state, Shape::make(ShapeKind::kDisc, 1.0, 0.167), Eigen::Vector3d(0.3, 0.1, 0.16),
               Eigen::AngleAxisd(0.05, Eigen::Vector3d(0.6, 0.8, 0.0)));
}
BENCHMARK(BM_ContactDiscsTiltedStack);

// A rafted pair offset by more than the core radius, the upper disc tilted so that its rim
// dips lowest outside the lower one's face: the lower rim's closed form gives the distance
// (before: the upper rim's 16 samples and Newton first).
static void BM_ContactDiscsOffsetStack(benchmark::State& state) {
  contact_loop(state, Shape::make(ShapeKind::kDisc, 1.0, 0.167), Eigen::Vector3d(0.6, 0.05, 0.14),
               Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()));
}
BENCHMARK(BM_ContactDiscsOffsetStack);

// Rafted pairs as in a real pile (docs/performance.md section 4, session 7): B above A within
// the reach, tilted 2-25 degrees, each rim crossing the other disc's plane (no closed form:
// the 16 samples and Newton), offset up to a diameter plus extra_off_m, the cores' distance in
// [min_m, max_m) (not intersecting).
static void rafted_tilted_pairs(double extra_off_m, double min_m, double max_m,
                                std::vector<Pose>& lower, std::vector<Pose>& upper) {
  const Shape s = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  const double a = s.core_half_m, reach = 2.0 * s.margin_m, pi = wavetank::waves::kPi;
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  while (lower.size() < 64) {
    Pose p, q;
    const double tilt = (2.0 + 23.0 * u01(rng)) * pi / 180.0, az = 2.0 * pi * u01(rng);
    q.r = Eigen::AngleAxisd(tilt, Eigen::Vector3d(std::cos(az), std::sin(az), 0.0))
              .toRotationMatrix();
    const double phi = 2.0 * pi * u01(rng), off = (2.0 * a + extra_off_m) * u01(rng);
    q.x = Eigen::Vector3d(off * std::cos(phi), off * std::sin(phi), reach * u01(rng));
    const double amp = a * std::sin(tilt);
    if (!(std::fabs(q.x.z()) < amp && std::fabs(q.x.dot(q.r.col(2))) < amp)) continue;
    const CorePair c = disc_core_distance(s, p, q);
    if (c.intersecting || c.distance_m < min_m || c.distance_m >= max_m) continue;
    lower.push_back(p);
    upper.push_back(q);
  }
}
static void rafted_loop(benchmark::State& state, double extra_off_m, double min_m, double max_m) {
  const Shape s = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  std::vector<Pose> lower, upper;
  rafted_tilted_pairs(extra_off_m, min_m, max_m, lower, upper);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(contact_between(s, {}, lower[i], upper[i]));
    i = (i + 1) & 63;
  }
}
// Cores touching (64 poses cycled).
static void BM_ContactDiscsRaftedTilted(benchmark::State& state) {
  rafted_loop(state, 0.0, 1e-6, 0.167);
}
BENCHMARK(BM_ContactDiscsRaftedTilted);
// Such poses apart: offset up to a diameter plus two reaches, the cores 1-2 reaches apart
// (session 8: most are settled from the first rim's least sample by the convexity bound,
// before any Newton).
static void BM_ContactDiscsRaftedApart(benchmark::State& state) {
  rafted_loop(state, 2.0 * 0.167, 0.167, 0.334);
}
BENCHMARK(BM_ContactDiscsRaftedApart);

static void BM_ContactSquaresEdge(benchmark::State& state) {
  contact_loop(state, Shape::make(ShapeKind::kSquare, 0.05, 0.006),
               Eigen::Vector3d(0.0495, 0.01, 0.001),
               Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
}
BENCHMARK(BM_ContactSquaresEdge);

static void BM_NormalPlusTangentialForce(benchmark::State& state) {
  NormalLaw n;
  n.stiffness_n_per_m = 1.67e5;
  n.damping_ratio = 0.4;
  TangentialLaw t;
  t.stiffness_n_per_m = 2.0 / 7.0 * 1.67e5;
  t.damping_ratio = 0.4;
  t.friction = 0.35;
  Eigen::Vector3d spring(1e-4, 0, 0);
  const Eigen::Vector3d normal = Eigen::Vector3d(0.1, 0.2, 1.0).normalized();
  const Eigen::Vector3d v_rel(0.05, -0.02, 0.01);
  for (auto _ : state) {
    const double f = n.force(1e-3, 0.01, 60.0);
    benchmark::DoNotOptimize(t.force(spring, normal, v_rel, f, 60.0, 3e-3));
  }
}
BENCHMARK(BM_NormalPlusTangentialForce);

static void BM_BuoyancyAndDrag(benchmark::State& state) {
  Scene scene;
  scene.floes.shape = ShapeKind::kDisc;
  scene.floes.size_m = 1.0;
  scene.floes.thickness_m = 0.167;
  scene.wave.amplitude_m = 1.25;
  scene.wave.frequency_hz = 0.125;
  const Shape s = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  const auto cols = footprint_columns(s, 2);
  const ColumnArrays columns(cols);
  const MassProperties mass = mass_properties(s, 900.0);
  const DragModel drag = make_drag_model(scene, s, mass, cols);
  const WaveField field(scene.wave, std::numeric_limits<double>::infinity(), 9.81);
  Pose p;
  p.x = Eigen::Vector3d(10.0, 1.0, 0.0);
  double t = 100.0;
  for (auto _ : state) {
    const WetState wet = wet_state(s, columns, p, field, t);
    benchmark::DoNotOptimize(buoyancy_load(wet, p, 1000.0, 9.81, true));
    benchmark::DoNotOptimize(
        drag_load(drag, wet, p, Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d::Zero(), 0.05));
    t += 3e-3;
  }
}
BENCHMARK(BM_BuoyancyAndDrag);

static void BM_IntegratorRotate(benchmark::State& state) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const Eigen::Matrix3d r = q.toRotationMatrix();
  const Eigen::Vector3d l(0.3, -0.1, 0.2);
  for (auto _ : state) {
    const Eigen::Vector3d w = angular_velocity(r, l, 1.0 / 12.0, 1.0 / 20.0);
    q = rotate(q, w, 3e-3);
    benchmark::DoNotOptimize(q);
  }
}
BENCHMARK(BM_IntegratorRotate);

// Width of the field strip of the broad-phase and sort kernels.
constexpr double kStripWidthM = 3.75;

// n floe centres at random in a 3.75 m wide strip at concentration 0.8 (1 m floes).
static std::vector<Eigen::Vector3d> random_strip(long n) {
  const double width = kStripWidthM, length = static_cast<double>(n) / (0.8 * width);
  std::vector<Eigen::Vector3d> x(static_cast<std::size_t>(n));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.0, length), uy(0.0, width), uz(-0.1, 0.1);
  for (auto& p : x) p = Eigen::Vector3d(ux(rng), uy(rng), uz(rng));
  return x;
}

// Floes in a 600 m x 3.75 m strip at concentration 0.8: one rebuild of the Verlet list.
static void BM_BroadPhaseRebuild(benchmark::State& state) {
  const long n = state.range(0);
  const double width = kStripWidthM;
  const std::vector<Eigen::Vector3d> x = random_strip(n);
  BroadPhase broad(1.0, 0.15, width, true);
  for (auto _ : state) broad.rebuild(x);
  state.counters["pairs"] = static_cast<double>(broad.pairs().size());
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_BroadPhaseRebuild)->Arg(6000)->Arg(60000)->Unit(benchmark::kMicrosecond);

// The spatial sort of the floes (floe_order.hpp) as the simulation does it every
// kSortEverySteps steps: the order of random floes in a field strip and the permutation of the
// per-floe arrays (positions, velocities, angular momenta, forces, torques, half-step scratch,
// angular velocities: 8 vectors; the quaternions, rotations, flags and ids), from creation order.
static void BM_FloeSort(benchmark::State& state) {
  const long n = state.range(0);
  const double width = kStripWidthM;
  const std::vector<Eigen::Vector3d> x = random_strip(n);
  std::vector<std::vector<Eigen::Vector3d>> vectors(8, x);
  std::vector<Eigen::Quaterniond> q(x.size(), Eigen::Quaterniond::Identity());
  std::vector<Eigen::Matrix3d> r(x.size(), Eigen::Matrix3d::Identity());
  std::vector<unsigned char> flags(x.size(), 0);
  std::vector<std::uint32_t> id(x.size()), order;
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<Eigen::Vector3d> pos = x;  // unsorted again
    state.ResumeTiming();
    spatial_order(pos, 1.15, width, true, order);
    apply_order(pos, order);
    for (auto& v : vectors) apply_order(v, order);
    apply_order(q, order);
    apply_order(r, order);
    for (int k = 0; k < 3; ++k) apply_order(flags, order);
    apply_order(id, order);
    benchmark::DoNotOptimize(pos.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_FloeSort)->Arg(6000)->Arg(60000)->Unit(benchmark::kMicrosecond);

// One Hooke/history pair in contact (the peer benchmark's law, hooke_history.hpp).
static void BM_HookeHistoryPair(benchmark::State& state) {
  HookeHistoryLaw law{2.0e4, 2.0 / 7.0 * 2.0e4, 161.4, 80.7, 0.5};
  double shear[3] = {1e-4, 0, 0};
  double dz = 0.99;
  for (auto _ : state) {
    benchmark::DoNotOptimize(hooke_history_contact<true>(law, 0.05, 0.02, dz, 0.0029 + dz * dz, 1.0,
                                                         0.01, 0.0, -0.02, 0.003, 0.0, 0.001, 0.5,
                                                         5e-4, shear));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_HookeHistoryPair);

// A granular step on a compressed pile: spheres on a cubic lattice of spacing 0.99 d
// (every lattice neighbour in contact) resting on the floor, with friction.
static void BM_GranularStep(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  Scene s;
  s.domain.x_min_m = 0.0;
  s.domain.barrier_x_m = side * 0.99;
  s.domain.width_m = side * 0.99;
  s.domain.periodic_x = true;
  s.domain.floor = true;
  s.domain.floor_friction = 0.5;
  s.floes.shape = ShapeKind::kSphere;
  s.floes.size_m = 1.0;
  s.floes.density_kg_m3 = 6.0 / wavetank::waves::kPi;
  s.floes.friction = 0.5;
  s.contact.law = ContactLawKind::kHookeHistory;
  s.contact = {ContactLawKind::kHookeHistory, 2.0e4, 2.0 / 7.0 * 2.0e4, 161.4, 80.7, 0.1};
  s.run.dt_s = 5e-4;
  s.run.gravity_m_per_s2 = 1.0;
  GranularSystem sys(s);
  for (int k = 0; k < 10; ++k) {
    for (int i = 0; i < side; ++i) {
      for (int j = 0; j < side; ++j) sys.add_particle(0.99 * i, 0.99 * j, 0.495 + 0.99 * k);
    }
  }
  sys.setup();
  for (auto _ : state) sys.step();
  state.counters["particles"] = static_cast<double>(sys.particles().size());
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      static_cast<double>(sys.particles().size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_GranularStep)->Arg(20)->Arg(40)->Unit(benchmark::kMicrosecond);

// BM_TankStep's strip 8 wide with the separation certificates off (0) and on (1, the default:
// the narrow phase skipped for the pairs they prove apart; docs/performance.md section 4,
// "Separation certificates"), with the pairs skipped and sent to the narrow phase a step.
static void BM_TankStepCertificates(benchmark::State& state) {
  wavetank::RunSpec run;
  run.id = "bench";
  run.water_depth_m = 0.515;
  run.barrier_x_m = 15.0;
  Scene scene = scene_from_run(run, 0.025, 0.86, Fidelity::kDefault);
  scene.domain.width_m *= 8.0;
  Simulation sim(scene);
  sim.use_separation_certificates(state.range(0) == 1);
  sim.place_initial_cover();
  sim.compute_forces();
  for (int i = 0; i < 2000; ++i) sim.step();  // past the ramp's first contacts
  double skipped = 0.0, narrow = 0.0;
  for (auto _ : state) {
    sim.step();
    skipped += static_cast<double>(sim.last_stats().certified_apart);
    narrow += static_cast<double>(sim.last_stats().narrow_phase_calls);
  }
  state.counters["floes"] = static_cast<double>(sim.floes().size());
  state.counters["skipped"] = benchmark::Counter(skipped, benchmark::Counter::kAvgIterations);
  state.counters["narrow"] = benchmark::Counter(narrow, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_TankStepCertificates)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The contact pass's sweep over the listed pairs (pair_distance.hpp): baseline x86-64 (0) and
// AVX2 when the CPU has it (1). 2,000 floes in a periodic strip 3.75 m wide and 40 m long,
// three layers; the pairs listed within 1.15 reach (the skin), so about two thirds are within
// reach, as on the rafted pile; two thirds of those hold a certificate (docs/performance.md
// section 4, "The contact pass's own cost").
static void BM_PairSweep(benchmark::State& state) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double width = 3.75, reach = 0.5;
  const long n = 2000;
  std::vector<Eigen::Vector3d> x(n);
  for (auto& p : x) p = Eigen::Vector3d(40.0 * u(rng), width * u(rng), 0.6 * (u(rng) - 0.5));
  std::sort(x.begin(), x.end(),
            [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.x() < b.x(); });
  std::vector<PairFloes> floes;
  std::vector<PairCertificate> certs;
  for (long i = 0; i < n; ++i) {
    for (long j = i + 1; j < n && x[j].x() - x[i].x() < 1.15 * reach; ++j) {
      Eigen::Vector3d d = x[j] - x[i];
      d.y() -= width * std::round(d.y() / width);
      if (d.norm() >= 1.15 * reach) continue;
      floes.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
      PairCertificate c;
      c.d = d;
      c.budget = u(rng) < 2.0 / 3.0 ? 0.01 : 0.0;
      certs.push_back(c);
    }
  }
  const std::vector<double> spin(n, 0.0);
  PairSweep s;
  s.floes = floes.data();
  s.p_end = static_cast<long>(floes.size());
  s.x = x.data();
  s.width_m = width;
  s.periodic = true;
  s.reach2_m2 = reach * reach;
  s.certs = certs.data();
  s.spin = spin.data();
  std::vector<NearPair> out(floes.size());
  const IsaChoice isa = state.range(0) == 1 ? IsaChoice::kAuto : IsaChoice::kBaseline;
  PairSweepCounts c;
  for (auto _ : state) {
    c = sweep_pairs(s, out.data(), isa);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["pairs"] = static_cast<double>(floes.size());
  state.counters["kept"] = static_cast<double>(c.kept);
  state.counters["certified"] = static_cast<double>(c.certified);
  state.counters["avx2"] = state.range(0) == 1 && pair_sweep_has_avx2() ? 1.0 : 0.0;
}
BENCHMARK(BM_PairSweep)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
