#include "transducers/threads.hpp"

#include <omp.h>

#include <algorithm>

namespace wavetank::transducers {

std::size_t worker_threads() { return std::size_t(std::max(1, omp_get_max_threads())); }

}  // namespace wavetank::transducers
