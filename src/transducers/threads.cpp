#include "transducers/threads.hpp"

#include <omp.h>

#include <algorithm>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

namespace wavetank::transducers {

std::size_t worker_threads() { return std::size_t(std::max(1, omp_get_max_threads())); }

void parallel_ranges(std::size_t count, std::size_t min_per_range,
                     const std::function<void(std::size_t, std::size_t)>& work) {
  const std::size_t most =
      std::max<std::size_t>(1, count / std::max<std::size_t>(1, min_per_range));
  const std::size_t ranges = std::min(worker_threads(), most);
  if (ranges <= 1) {
    if (count > 0) work(0, count);
    return;
  }
  const auto bound = [&](std::size_t r) { return count * r / ranges; };
  std::vector<std::exception_ptr> errors(ranges);
  const auto run = [&](std::size_t r) {
    try {
      work(bound(r), bound(r + 1));
    } catch (...) {
      errors[r] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(ranges - 1);
  for (std::size_t r = 1; r < ranges; ++r) {
    try {
      threads.emplace_back(run, r);
    } catch (const std::system_error&) {
      run(r);  // no thread to be had: this one does it
    }
  }
  run(0);
  for (auto& t : threads) t.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace wavetank::transducers
