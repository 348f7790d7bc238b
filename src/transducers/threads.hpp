#pragma once
// The channels, blocks or chunks of a long record spread over threads: contiguous ranges of
// indices, one range a thread. Each index's work is done the same way whichever thread runs
// it, and sums over indices stay with the caller (in index order), so results do not depend on
// the number of threads.

#include <cstddef>
#include <functional>

namespace wavetank::transducers {

/// The threads work may be spread over: omp_get_max_threads() (`--threads N`, OMP_NUM_THREADS;
/// by default one a core).
std::size_t worker_threads();

/// Runs work(begin, end) on contiguous ranges covering [0, count) in order, one a thread (at
/// most worker_threads() of them, none shorter than min_per_range; the calling thread takes the
/// first), and returns when all are done. Rethrows the exception of the first range that threw,
/// so a loop that throws at its first bad index throws what a single pass would.
void parallel_ranges(std::size_t count, std::size_t min_per_range,
                     const std::function<void(std::size_t, std::size_t)>& work);

}  // namespace wavetank::transducers
