#pragma once
// What the CPU the process runs on can do, asked once. The twin's vectorised loops (the
// quadrature's columns, the disc rim's samples, the contact pass's pair sweep) are compiled
// twice, for baseline x86-64 and for AVX or AVX2, with element-wise IEEE operations only, so
// both give the same bits; this picks one. And the process's own CPU time, for the costs the
// commands report beside their wall times.

namespace wavetank {

/// What the CPU says (GCC / Clang's __builtin_cpu_supports; false off x86-64): asked anew on
/// every call, so call cpu_has_avx / cpu_has_avx2 instead.
bool ask_cpu_for_avx();
bool ask_cpu_for_avx2();

/// True on an x86-64 CPU with AVX, false elsewhere: the answer of the first call, kept. Inline,
/// so the per-pair and per-floe kernels that choose by it read the kept answer without a call.
inline bool cpu_has_avx() {
  static const bool has = ask_cpu_for_avx();
  return has;
}

/// The same for AVX2.
inline bool cpu_has_avx2() {
  static const bool has = ask_cpu_for_avx2();
  return has;
}

/// Which build of such a loop to run: kAuto the vector one the CPU can run (AVX or AVX2, as
/// the loop asks), kBaseline always the x86-64 baseline one. Both give the same bits; the
/// choice exists for the tests that show it.
enum class IsaChoice { kAuto, kBaseline };

/// Whether a loop with an AVX build runs it for `isa`: kAuto on a CPU with AVX.
inline bool runs_avx(IsaChoice isa) { return isa == IsaChoice::kAuto && cpu_has_avx(); }

/// CPU time of this process, all its threads, s (CLOCK_PROCESS_CPUTIME_ID): on a shared machine
/// the wall time also holds the waits for a core.
double process_cpu_s();

}  // namespace wavetank
