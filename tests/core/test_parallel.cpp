// Work spread over threads (core/parallel.hpp): ranges, errors, two tasks, and the thread count
// obeyed.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/parallel.hpp"

using wavetank::parallel_ranges;
using wavetank::run_both;
using wavetank::threads_started;

TEST(Parallel, RangesCoverEveryIndexOnceInOrder) {
  for (std::size_t threads : {0u, 1u, 2u, 3u, 8u}) {
    for (std::size_t count : {0u, 1u, 5u, 100u, 1001u}) {
      std::vector<std::atomic<int>> seen(count);
      std::atomic<std::size_t> ranges{0};
      parallel_ranges(count, 10, threads, [&](std::size_t from, std::size_t to) {
        EXPECT_LT(from, to);
        ++ranges;
        for (std::size_t i = from; i < to; ++i) ++seen[i];
      });
      for (std::size_t i = 0; i < count; ++i) ASSERT_EQ(seen[i], 1) << i;
      // At most one range a thread (0 counts as 1), none shorter than 10 indices (but a
      // single one).
      EXPECT_LE(ranges,
                std::max<std::size_t>(
                    1, std::min<std::size_t>(std::max<std::size_t>(1, threads), count / 10)));
    }
  }
}

// The calling thread takes the first range, the others one thread each; at one thread (or 0)
// no thread is started and everything runs on the caller.
TEST(Parallel, ThreadCountIsObeyed) {
  const std::thread::id caller = std::this_thread::get_id();
  for (std::size_t threads : {0u, 1u}) {
    const std::size_t before = threads_started();
    parallel_ranges(1000, 1, threads, [&](std::size_t, std::size_t) {
      EXPECT_EQ(std::this_thread::get_id(), caller);
    });
    run_both(
        threads, [&] { EXPECT_EQ(std::this_thread::get_id(), caller); },
        [&] { EXPECT_EQ(std::this_thread::get_id(), caller); });
    EXPECT_EQ(threads_started(), before) << threads << " threads";
  }
  const std::size_t before = threads_started();
  std::vector<std::thread::id> ids(3);
  parallel_ranges(3, 1, 3, [&](std::size_t from, std::size_t to) {
    for (std::size_t i = from; i < to; ++i) ids[i] = std::this_thread::get_id();
  });
  EXPECT_EQ(ids[0], caller);
  EXPECT_NE(ids[1], caller);
  EXPECT_NE(ids[2], caller);
  EXPECT_NE(ids[1], ids[2]);
  EXPECT_EQ(threads_started(), before + 2);
}

// The error of the first range that threw is the one rethrown (what a single pass meets
// first), also when later ranges fail too.
TEST(Parallel, FirstRangesErrorIsRethrown) {
  try {
    parallel_ranges(400, 1, 4, [&](std::size_t from, std::size_t to) {
      for (std::size_t i = from; i < to; ++i) {
        if (i == 150 || i == 250 || i == 390) throw std::runtime_error(std::to_string(i));
      }
    });
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "150");
  }
}

// run_both: both tasks run (side by side at two threads, in order at one); the first's error
// wins over the second's, the second's is rethrown when the first ran through.
TEST(Parallel, RunBothRunsBothAndRethrowsTheFirstError) {
  for (std::size_t threads : {1u, 2u}) {
    std::atomic<int> ran{0};
    run_both(
        threads, [&] { ++ran; }, [&] { ++ran; });
    EXPECT_EQ(ran, 2) << threads;
    const auto fail = [](const char* what) { throw std::runtime_error(what); };
    try {
      run_both(
          threads, [&] { fail("first"); }, [&] { fail("second"); });
      FAIL() << "expected an exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "first") << threads;
    }
    try {
      run_both(
          threads, [&] { ++ran; }, [&] { fail("second"); });
      FAIL() << "expected an exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "second") << threads;
    }
    EXPECT_EQ(ran, 3) << threads;
  }
}
