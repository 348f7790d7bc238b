// Kernels of the twin's hot loop: narrow-phase contact of a stacked and a rim-to-rim pair,
// the footprint quadrature of one floe, and a whole step of a tank strip.

#include <benchmark/benchmark.h>

#include "core/run_file.hpp"
#include "twin/buoyancy.hpp"
#include "twin/contact_normal.hpp"
#include "twin/simulation.hpp"
#include "twin/twin.hpp"

using namespace wavetank::twin;

static void BM_ContactStacked(benchmark::State& state) {
  const Shape s = Shape::make(ShapeKind::kSquare, 0.05, 0.006);
  const auto samples = core_boundary_samples(s, 16);
  Pose a, b;
  b.x = Eigen::Vector3d(0.01, 0.005, 0.0059);
  for (auto _ : state) benchmark::DoNotOptimize(contact_between(s, samples, a, b));
}
BENCHMARK(BM_ContactStacked);

static void BM_ContactRimToRim(benchmark::State& state) {
  const Shape s = Shape::make(ShapeKind::kDisc, 1.0, 0.167);
  const auto samples = core_boundary_samples(s, 16);
  Pose a, b;
  b.x = Eigen::Vector3d(0.99, 0.1, 0.02);
  b.r = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (auto _ : state) benchmark::DoNotOptimize(contact_between(s, samples, a, b));
}
BENCHMARK(BM_ContactRimToRim);

static void BM_WetState(benchmark::State& state) {
  const Shape s = Shape::make(ShapeKind::kSquare, 0.05, 0.006);
  const auto columns = footprint_columns(s, static_cast<int>(state.range(0)));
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
