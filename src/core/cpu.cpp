#include "core/cpu.hpp"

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

}  // namespace wavetank
