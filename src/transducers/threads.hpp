#pragma once
// The number of threads the transducer pipeline spreads its work over (`--threads`), and
// core's parallel_ranges on that many: contiguous ranges of indices, one a thread, whose
// results do not depend on the number (core/parallel.hpp).

#include <cstddef>
#include <functional>

#include "core/parallel.hpp"

namespace wavetank::transducers {

/// The threads work may be spread over: omp_get_max_threads() (`--threads N`, OMP_NUM_THREADS;
/// by default one a core). The CSV parse of the records is given it too.
std::size_t worker_threads();

/// wavetank::parallel_ranges(count, min_per_range, worker_threads(), work).
inline void parallel_ranges(std::size_t count, std::size_t min_per_range,
                            const std::function<void(std::size_t, std::size_t)>& work) {
  wavetank::parallel_ranges(count, min_per_range, worker_threads(), work);
}

}  // namespace wavetank::transducers
