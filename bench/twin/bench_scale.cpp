// The twin at scale (issue 7): time per step of a field-like disc cover against the floe count,
// 1e3 .. 1e6 floes, and the memory each floe costs. bench/twin/scaling.sh runs one process per
// floe count (clean RSS) and plots the result.
//
// The cover: the field parameters of sample_data/scenes/field_mu0_H3.0_L80.scene.yaml (1 m
// discs 0.167 m thick, Table 4 stiffness, H = 3 m, 80 m waves, drag on the bottom layer), its
// feeder replaced by an initial cover of C0 = 0.8 in three layers over a periodic 3.75 m strip
// whose length grows with the floe count (9 floes per 1.118 m row spacing), and the wave ramp
// removed so that the floes move from the first step (the neighbour list is rebuilt as often as
// in a running field case). After a warm-up the benchmark times a fixed number of steps, so the
// neighbour-list rebuilds the motion triggers are amortised in the time per step.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "twin/broad_phase.hpp"
#include "twin/scene.hpp"
#include "twin/simulation.hpp"

using namespace wavetank::twin;

namespace {

constexpr int kCoverLayers = 3;
constexpr double kCoverConcentration = 0.8;
constexpr int kWarmupSteps = 5;
// Timed steps: about 3e6 floe-steps, at least 30 (the list is rebuilt every 20-30 steps in
// these waves, so even the largest cover pays its rebuilds), at most 1000.
long timed_steps(long floes) { return std::clamp(3'000'000L / floes, 30L, 1000L); }

// Resident set size of this process from /proc/self/statm, bytes.
double rss_bytes() {
  std::ifstream in("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  in >> pages_total >> pages_resident;
  return static_cast<double>(pages_resident) * 4096.0;
}

Scene field_cover(long floes) {
  Scene s = read_scene(std::string(WAVETANK_SOURCE_DIR) +
                       "/sample_data/scenes/field_mu0_H3.0_L80.scene.yaml");
  const double spacing = s.floes.size_m / std::sqrt(kCoverConcentration);
  const int across = static_cast<int>(std::floor(s.domain.width_m / spacing));
  const long rows = std::max(1L, floes / (across * kCoverLayers));
  s.supply.feeder = false;
  s.supply.initial_concentration = kCoverConcentration;
  s.supply.initial_layers = kCoverLayers;
  s.supply.initial_x_from_m = 1.0;
  // Half a spacing of slack so that floor() in the placement gives exactly `rows` rows.
  s.supply.initial_x_to_m = 1.0 + (static_cast<double>(rows) + 0.5) * spacing;
  s.domain.barrier_x_m = s.supply.initial_x_to_m + 1.0;
  s.wave.ramp_periods = 0.0;
  return s;
}

void BM_FieldCover(benchmark::State& state) {
  const Scene scene = field_cover(state.range(0));
  const double rss_before = rss_bytes();
  Simulation sim(scene);
  sim.place_initial_cover();
  const auto n = static_cast<double>(sim.floes().size());
  sim.compute_forces();
  for (int k = 0; k < kWarmupSteps; ++k) sim.step();
  const long rebuilds_before = sim.neighbour_rebuilds();
  for (auto _ : state) sim.step();
  const double rss_after = rss_bytes();
  const long rebuilds = sim.neighbour_rebuilds() - rebuilds_before;
  // One rebuild of a fresh list on the final positions, timed alone.
  const double reach = 2.0 * sim.shape().bounding_radius_m();
  BroadPhase broad(reach, 0.15 * reach, scene.domain.width_m, true);
  const auto start = std::chrono::steady_clock::now();
  broad.rebuild(sim.floes().x);
  const double rebuild_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  state.counters["floes"] = n;
  state.counters["pairs_per_floe"] = static_cast<double>(broad.pairs().size()) / n;
  state.counters["contacts_per_floe"] = static_cast<double>(sim.last_stats().contacts) / n;
  state.counters["rebuilds"] = static_cast<double>(rebuilds);
  state.counters["rebuild_ms"] = 1e3 * rebuild_s;
  state.counters["dt_ms"] = 1e3 * sim.derived().dt_s;
  state.counters["rss_bytes_per_floe"] = (rss_after - rss_before) / n;
  state.counters["floe_steps_per_s"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate);
}

// One benchmark per floe count, each with its own fixed step count.
const bool kRegistered = [] {
  for (long floes : {1'000L, 3'000L, 10'000L, 30'000L, 100'000L, 300'000L, 1'000'000L}) {
    benchmark::RegisterBenchmark("BM_FieldCover", BM_FieldCover)
        ->Arg(floes)
        ->Iterations(timed_steps(floes))
        ->MeasureProcessCPUTime()
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
