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

}  // namespace wavetank
