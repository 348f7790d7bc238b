#include "core/cpu.hpp"

namespace wavetank {
namespace {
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
}  // namespace

bool cpu_has_avx() {
  static const bool has = ask_cpu_for_avx();
  return has;
}

bool cpu_has_avx2() {
  static const bool has = ask_cpu_for_avx2();
  return has;
}

}  // namespace wavetank
