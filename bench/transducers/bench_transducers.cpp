// Kernels of `wavetank waves` on an 8-channel, 100 Hz record (Table-1 run 5 wave): CSV
// parsing, calibration load, steady window, frequency refinement, harmonic fit, array k fit,
// pressure -> surface, and the whole analysis. Records are synthesized once per length.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>

#include "core/csv.hpp"
#include "core/run_file.hpp"
#include "transducers/array_fit.hpp"
#include "transducers/pipeline.hpp"
#include "transducers/records.hpp"
#include "transducers/spectral.hpp"
#include "transducers/statistics.hpp"
#include "transducers/synth.hpp"

using namespace wavetank;
using namespace wavetank::transducers;

namespace {

// One synthetic run per record length (s), in metres (no calibration file needed).
const std::string& run_dir(int seconds) {
  static std::map<int, std::string> dirs;
  auto it = dirs.find(seconds);
  if (it != dirs.end()) return it->second;
  SynthOptions o;
  apply_table1_run(5, o);
  o.units = "metre";
  o.quantum = 0.0;
  o.duration_s = seconds;
  o.sample_rate_hz = 100.0;
  o.ramp_s = 20.0;
  o.out_dir =
      (std::filesystem::temp_directory_path() / ("wavetank-bench-" + std::to_string(seconds)))
          .string();
  write_synthetic_run(o);
  return dirs[seconds] = o.out_dir;
}

void BM_ParseCsv(benchmark::State& state) {
  const std::string file = run_dir(int(state.range(0))) + "/transducers.csv";
  const auto bytes = std::filesystem::file_size(file);
  for (auto _ : state) benchmark::DoNotOptimize(read_csv(file));
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(bytes));
}

void BM_LoadRecords(benchmark::State& state) {
  const RunSpec run = read_run(run_dir(int(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(load_records(run, 0.1));
}

void BM_RefineFrequency(benchmark::State& state) {
  const Records rec = load_records(read_run(run_dir(int(state.range(0)))), 0.1);
  ChannelViews views(rec.head_m.begin(), rec.head_m.end());
  const std::size_t begin = rec.samples() / 10, end = rec.samples() * 9 / 10;
  for (auto _ : state)
    benchmark::DoNotOptimize(refine_frequency_hz(views, rec.time_s, begin, end, 0.8601));
}

void BM_SteadyWindow(benchmark::State& state) {
  const Records rec = load_records(read_run(run_dir(int(state.range(0)))), 0.1);
  ChannelViews views(rec.head_m.begin(), rec.head_m.end());
  for (auto _ : state) benchmark::DoNotOptimize(find_steady_window(views, rec.dt_s, 0.86, 0.1, 8));
}

void BM_FitHarmonics(benchmark::State& state) {
  const Records rec = load_records(read_run(run_dir(int(state.range(0)))), 0.1);
  ChannelViews views(rec.head_m.begin(), rec.head_m.end());
  for (auto _ : state)
    benchmark::DoNotOptimize(fit_harmonics(views, rec.time_s, 0, rec.samples(), 0.86, 3));
}

void BM_ArrayFit(benchmark::State& state) {
  ArraySetup s;
  s.water_depth_m = 0.515;
  for (int j = 0; j < 8; ++j) {
    const double x = 12.0 + 0.2 * j;
    s.channels.push_back({x, 0.175, 0.5 * std::polar(0.02, 3.2 * x), 1e-9});
  }
  for (auto _ : state) benchmark::DoNotOptimize(fit_wave_number(s, 3.2, 0.3));
}

void BM_PressureToElevation(benchmark::State& state) {
  const Records rec = load_records(read_run(run_dir(int(state.range(0)))), 0.1);
  CutoffPolicy policy;
  policy.max_frequency_hz = 3.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(pressure_to_elevation(rec.head_m[0], rec.dt_s, 0.515, 0.175, policy));
  }
}

void BM_AnalyzeRun(benchmark::State& state) {
  const RunSpec run = read_run(run_dir(int(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(analyze_run(run, {}));
}

}  // namespace

// Record lengths: 2 minutes (a tank run) and 1 hour (the speed case, 35 MB).
BENCHMARK(BM_ParseCsv)->Arg(120)->Arg(3600)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LoadRecords)->Arg(120)->Arg(3600)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RefineFrequency)->Arg(120)->Arg(3600)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SteadyWindow)->Arg(120)->Arg(3600)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitHarmonics)->Arg(120)->Arg(3600)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ArrayFit)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PressureToElevation)->Arg(120)->Arg(3600)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalyzeRun)->Arg(120)->Arg(3600)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
