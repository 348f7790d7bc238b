#include "core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

namespace wavetank {
namespace {

std::atomic<std::size_t> started{0};

}  // namespace

void parallel_ranges(std::size_t count, std::size_t min_per_range, std::size_t threads,
                     const std::function<void(std::size_t, std::size_t)>& work) {
  const std::size_t most =
      std::max<std::size_t>(1, count / std::max<std::size_t>(1, min_per_range));
  const std::size_t ranges = std::min(std::max<std::size_t>(1, threads), most);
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
  std::vector<std::thread> workers;
  workers.reserve(ranges - 1);
  for (std::size_t r = 1; r < ranges; ++r) {
    try {
      workers.emplace_back([&run, r] {
        ++started;
        run(r);
      });
    } catch (const std::system_error&) {
      run(r);  // no thread to be had: this one does it
    }
  }
  run(0);
  for (auto& t : workers) t.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

void run_both(std::size_t threads, const std::function<void()>& first,
              const std::function<void()>& second) {
  parallel_ranges(2, 1, threads, [&](std::size_t from, std::size_t to) {
    for (std::size_t i = from; i < to; ++i) i == 0 ? first() : second();
  });
}

std::size_t threads_started() { return started.load(); }

}  // namespace wavetank
