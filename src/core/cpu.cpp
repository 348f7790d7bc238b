#include "core/cpu.hpp"

namespace wavetank {
namespace {
bool ask_cpu_for_avx() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx");
#else
  return false;
#endif
}
}  // namespace

bool cpu_has_avx() {
  static const bool has = ask_cpu_for_avx();
  return has;
}

}  // namespace wavetank
