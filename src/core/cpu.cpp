#include "core/cpu.hpp"

#include <time.h>

namespace wavetank {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
bool ask_cpu_for_avx() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx");
}
bool ask_cpu_for_avx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
}
#else
bool ask_cpu_for_avx() { return false; }
bool ask_cpu_for_avx2() { return false; }
#endif

double process_cpu_s() {
  timespec t{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace wavetank
