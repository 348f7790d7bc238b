// Work spread over threads in the transducer pipeline (transducers/threads.hpp): the thread
// count `--threads` sets, the parse following it, and analyses that do not depend on it.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <filesystem>
#include <vector>

#include "core/parallel.hpp"
#include "core/run_file.hpp"
#include "support/cli.hpp"
#include "transducers/pipeline.hpp"
#include "transducers/records.hpp"
#include "transducers/synth.hpp"
#include "transducers/threads.hpp"

using namespace wavetank::transducers;

namespace {

// omp_set_num_threads for one scope (worker_threads() follows it).
struct ThreadCount {
  int previous = omp_get_max_threads();
  explicit ThreadCount(int n) { omp_set_num_threads(n); }
  ~ThreadCount() { omp_set_num_threads(previous); }
};

}  // namespace

// worker_threads() is the count `--threads` sets (omp_set_num_threads), and the pipeline's
// parallel_ranges runs on that many threads: the calling one and threads - 1 started
// (core's parallel_ranges itself: tests/core/test_parallel.cpp).
TEST(Threads, WorkerThreadsFollowTheThreadsOption) {
  for (int threads : {1, 2, 3, 8}) {
    ThreadCount scope(threads);
    EXPECT_EQ(worker_threads(), std::size_t(threads));
    const std::size_t before = wavetank::threads_started();
    std::atomic<std::size_t> ranges{0};
    parallel_ranges(100, 1, [&](std::size_t, std::size_t) { ++ranges; });
    EXPECT_EQ(ranges, std::size_t(threads));
    EXPECT_EQ(wavetank::threads_started() - before, std::size_t(threads - 1));
  }
}

// The record's parse follows `--threads` (omp_set_num_threads, as the channel loop does): at
// one thread load_records starts no thread in the CSV parse, at two it does (the record is
// over the 1 MB of a two-half parse), and the records are the same.
TEST(Threads, RecordParseFollowsTheThreadCount) {
  wavetank::testing::ScratchDir dir;
  SynthOptions o;
  apply_table1_run(5, o);
  o.duration_s = 300;  // 30000 samples, over 1 MB (asserted below)
  o.sample_rate_hz = 100;
  o.out_dir = dir.file("run");
  o.calibration = wavetank::testing::source_path("calib/transducers.yaml");
  write_synthetic_run(o);
  const wavetank::RunSpec run = wavetank::read_run(o.out_dir);
  ASSERT_GE(std::filesystem::file_size(run.transducers->file), std::size_t(1) << 20);
  const std::size_t before = wavetank::threads_started();
  Records one, two;
  {
    ThreadCount scope(1);
    one = load_records(run, 0.0);
  }
  EXPECT_EQ(wavetank::threads_started(), before) << "the parse started a thread";
  {
    ThreadCount scope(2);
    two = load_records(run, 0.0);
  }
  EXPECT_GT(wavetank::threads_started(), before) << "the parse ran on one thread";
  EXPECT_EQ(one.time_s, two.time_s);
  EXPECT_EQ(one.head_m, two.head_m);
}

// A record long enough for every threaded step (two-half parse, per-channel calibration,
// steady-window blocks, refinement blocks and grid, harmonic-fit chunks) gives the same
// analysis, bit for bit, on 1, 2 and 3 threads.
TEST(Threads, AnalysisDoesNotDependOnTheThreadCount) {
  wavetank::testing::ScratchDir dir;
  SynthOptions o;
  apply_table1_run(5, o);
  o.duration_s = 900;  // 774 refinement blocks: three ranges of >= 256
  o.sample_rate_hz = 100;
  o.out_dir = dir.file("run");
  o.calibration = wavetank::testing::source_path("calib/transducers.yaml");
  write_synthetic_run(o);
  const wavetank::RunSpec run = wavetank::read_run(o.out_dir);
  std::vector<std::string> results;
  for (int threads : {1, 2, 3}) {
    ThreadCount scope(threads);
    results.push_back(analyze_run(run, {}).dump());
  }
  EXPECT_EQ(results[0], results[1]);
  EXPECT_EQ(results[0], results[2]);
  EXPECT_NE(results[0].find("frequency_hz"), std::string::npos);
}
