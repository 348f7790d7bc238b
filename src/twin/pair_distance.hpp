#pragma once
// The contact pass's first sweep over the listed pairs: each pair's nearest-image offset, the
// distance test against the reach, and the separation-certificate check, keeping only the pairs
// the narrow phase must see. Compiled twice, for baseline x86-64 and for AVX2 (four pairs per
// instruction, the positions loaded per floe and transposed), chosen once at run time; both do the
// same IEEE operations (-, x, +, /, compares, selects; no FMA) in the same order per pair, so the
// same bits (tested: FloeOrder.PairSweepAvx2IsBitwiseTheBaseline).

#include <cstdint>

#include <Eigen/Core>

#include "core/cpu.hpp"
#include "twin/broad_phase.hpp"
#include "twin/periodic.hpp"

namespace wavetank::twin {

using ::wavetank::IsaChoice;  // core/cpu.hpp, for sweep_pairs' ISA argument

/// A pair the narrow phase must see: the offset of j from i (nearest image) and its pair index.
struct NearPair {
  Eigen::Vector3d d;
  std::uint32_t p;
};

/// A separation certificate: the offset d0 of j from i when the narrow phase proved the pair
/// apart by a gap g0, and budget = g0 - eps + S0 with S0 the floes' spin sums then (0: none).
struct PairCertificate {
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  double budget = 0.0;
};

struct PairSweep {
  const PairFloes* floes = nullptr;  // the pair list's (i, j)
  long p_begin = 0, p_end = 0;       // the pairs [p_begin, p_end)
  const Eigen::Vector3d* x = nullptr;
  double width_m = 0.0;
  bool periodic = false;
  double reach2_m2 = 0.0;  // within reach: |d|^2 < reach2
  // Certificates indexed like the pair list, and the floes' spin sums; nullptr: none. A pair
  // within reach is certified apart when room = budget - (spin[i] + spin[j]) > 0 and
  // |d - d0|^2 < room^2.
  const PairCertificate* certs = nullptr;
  const double* spin = nullptr;
};

struct PairSweepCounts {
  long kept = 0;       // pairs written to `out`: within reach and not certified
  long certified = 0;  // pairs within reach certified apart
};

/// Writes to out (room for p_end - p_begin entries) the pairs within reach that no certificate
/// proves apart, in pair order.
PairSweepCounts sweep_pairs(const PairSweep& s, NearPair* out, IsaChoice isa = IsaChoice::kAuto);

/// True when sweep_pairs' kAuto runs the AVX2 loop (x86-64 CPU with AVX2; the answer of the
/// first call, kept).
bool pair_sweep_has_avx2();

}  // namespace wavetank::twin
