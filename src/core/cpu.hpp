#pragma once
// What the CPU the process runs on can do, asked once. The twin's vectorised loops (the
// quadrature's columns, the disc rim's samples, the contact pass's pair sweep) are compiled
// twice, for baseline x86-64 and for AVX or AVX2, with element-wise IEEE operations only, so
// both give the same bits; this picks one.

namespace wavetank {

/// True on an x86-64 CPU with AVX (GCC / Clang's __builtin_cpu_supports), false elsewhere;
/// the answer of the first call, kept.
bool cpu_has_avx();

/// The same for AVX2.
bool cpu_has_avx2();

/// Which build of such a loop to run: kAuto the vector one the CPU can run (AVX or AVX2, as
/// the loop asks), kBaseline always the x86-64 baseline one. Both give the same bits; the
/// choice exists for the tests that show it.
enum class IsaChoice { kAuto, kBaseline };

}  // namespace wavetank
