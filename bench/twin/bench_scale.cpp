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
// neighbour-list rebuilds the motion triggers are amortised in the time per step. Times are
// wall ("Time") and process CPU ("CPU"); run with OMP_NUM_THREADS=1 for the one-core curve.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "core/cpu.hpp"
#include "twin/broad_phase.hpp"
#include "twin/scene.hpp"
#include "twin/simulation.hpp"

using namespace wavetank::twin;

namespace {

constexpr int kCoverLayers = 3;
constexpr double kCoverConcentration = 0.8;
// Every floe count is timed over the same window of simulated time, steps 20 to 50 (0.05 to
// 0.12 s at dt = 2.4 ms), so the cover is in the same state (contacts per floe, neighbour-list
// rebuilds: the list is rebuilt every 10-15 steps in these waves) whatever its size; small
// covers are repeated (--benchmark_repetitions) rather than run longer.
constexpr int kWarmupSteps = 20;
constexpr int kTimedSteps = 30;
constexpr int kRebuildRepeats = 3;
// The early window sees few rebuilds (the floes start at rest); the smallest cover then runs
// on to 2.5 s simulated, where the cover moves with the waves, to count the steps per rebuild
// there: bench/twin/scaling.sh amortises the rebuild time with that interval at every size.
constexpr long kIntervalCoverFloes = 1000;
constexpr int kIntervalSteps = 1000;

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
  // A rebuild of the list on the final positions, timed alone (process CPU time, the median
  // of three: the first fills a fresh list, the others reuse its storage as the simulation's).
  const double reach = 2.0 * sim.shape().bounding_radius_m();
  BroadPhase broad(reach, 0.15 * reach, scene.domain.width_m, true);
  std::vector<double> rebuild_cpu_s;
  for (int k = 0; k < kRebuildRepeats; ++k) {
    const double start = wavetank::process_cpu_s();
    broad.rebuild(sim.floes().x);
    rebuild_cpu_s.push_back(wavetank::process_cpu_s() - start);
  }
  std::sort(rebuild_cpu_s.begin(), rebuild_cpu_s.end());
  const double rebuild_s = rebuild_cpu_s[kRebuildRepeats / 2];
  state.counters["floes"] = n;
  state.counters["pairs_per_floe"] = static_cast<double>(broad.pairs().size()) / n;
  state.counters["contacts_per_floe"] = static_cast<double>(sim.last_stats().contacts) / n;
  state.counters["rebuilds"] = static_cast<double>(rebuilds);
  state.counters["rebuild_cpu_ms"] = 1e3 * rebuild_s;
  state.counters["dt_ms"] = 1e3 * sim.derived().dt_s;
  state.counters["rss_bytes_per_floe"] = (rss_after - rss_before) / n;
  state.counters["floe_steps_per_s"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate);
  if (state.range(0) <= kIntervalCoverFloes) {
    const long before = sim.neighbour_rebuilds();
    for (int k = 0; k < kIntervalSteps; ++k) sim.step();
    state.counters["steps_per_rebuild_moving"] =
        kIntervalSteps / std::max(1.0, static_cast<double>(sim.neighbour_rebuilds() - before));
  }
}

// One benchmark per floe count, each with its own fixed step count.
const bool kRegistered = [] {
  for (long floes : {1'000L, 3'000L, 10'000L, 30'000L, 100'000L, 300'000L, 1'000'000L}) {
    benchmark::RegisterBenchmark("BM_FieldCover", BM_FieldCover)
        ->Arg(floes)
        ->Iterations(kTimedSteps)
        ->MeasureProcessCPUTime()
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
