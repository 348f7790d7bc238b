#pragma once
// Work spread over threads: contiguous ranges of indices, one range a thread (the channels,
// blocks or chunks of a long record; the halves of a CSV parse). Each index's work is done the
// same way whichever thread runs it, and sums over indices stay with the caller (in index
// order), so results do not depend on the number of threads. The number is the caller's: the
// transducer pipeline passes `--threads` (transducers::worker_threads()).

#include <cstddef>
#include <functional>

namespace wavetank {

/// Runs work(begin, end) on contiguous ranges covering [0, count) in order, one a thread (at
/// most `threads` of them, 0 counting as 1, none shorter than min_per_range; the calling thread
/// takes the first), and returns when all are done. Rethrows the exception of the first range
/// that threw, so a loop that throws at its first bad index throws what a single pass would.
/// Where no thread can be had, the calling thread runs the range itself.
void parallel_ranges(std::size_t count, std::size_t min_per_range, std::size_t threads,
                     const std::function<void(std::size_t, std::size_t)>& work);

/// Runs `first` and `second` to completion: side by side (`second` on a thread of its own) when
/// `threads` is 2 or more, else one after the other on the calling thread. Rethrows the
/// exception of `first`, else that of `second` (parallel_ranges over the two).
void run_both(std::size_t threads, const std::function<void()>& first,
              const std::function<void()>& second);

/// Threads parallel_ranges and run_both have started in this process so far: for tests that
/// check that a thread count is obeyed (none is started at one thread).
std::size_t threads_started();

}  // namespace wavetank
