#include "twin/pair_distance.hpp"

#include <cmath>

#include "core/cpu.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define WAVETANK_PAIR_AVX2 1
#endif

namespace wavetank::twin {

// The AVX2 loop reads and writes these as four doubles each.
static_assert(sizeof(NearPair) == 32, "NearPair: d at 0, p at 24, 4 bytes of padding");
static_assert(sizeof(PairCertificate) == 32, "PairCertificate: d at 0, budget at 24");
static_assert(sizeof(Eigen::Vector3d) == 24 && sizeof(PairFloes) == 8, "packed arrays");

namespace {

// One pair, as the baseline loop does it: the offset and its slot always written, the count
// advanced when the pair is kept (no branch on the distance).
inline bool certified_apart(const PairSweep& s, long p, const Eigen::Vector3d& d) {
  const PairCertificate& cert = s.certs[p];
  const PairFloes f = s.floes[p];
  const double room = cert.budget - (s.spin[f.i] + s.spin[f.j]);
  return room > 0.0 && (d - cert.d).squaredNorm() < room * room;
}

inline void sweep_one(const PairSweep& s, long p, NearPair* out, PairSweepCounts& c) {
  const PairFloes f = s.floes[p];
  const Eigen::Vector3d d = min_image(s.x[f.j] - s.x[f.i], s.width_m, s.periodic);
  out[c.kept].d = d;
  out[c.kept].p = static_cast<std::uint32_t>(p);
  const bool within = d.squaredNorm() < s.reach2_m2;
  const bool certified = within && s.certs != nullptr && certified_apart(s, p, d);
  c.certified += certified ? 1 : 0;
  c.kept += (within && !certified) ? 1 : 0;
}

PairSweepCounts sweep_baseline(const PairSweep& s, NearPair* out) {
  PairSweepCounts c;
  // The distance test of every pair without branches, then the certificates of those within
  // reach, compacting in place.
  long within = 0;
  for (long p = s.p_begin; p < s.p_end; ++p) {
    const PairFloes f = s.floes[p];
    const Eigen::Vector3d d = min_image(s.x[f.j] - s.x[f.i], s.width_m, s.periodic);
    out[within].d = d;
    out[within].p = static_cast<std::uint32_t>(p);
    within += d.squaredNorm() < s.reach2_m2 ? 1 : 0;
  }
  if (s.certs == nullptr) {
    c.kept = within;
    return c;
  }
  for (long q = 0; q < within; ++q) {
    if (certified_apart(s, out[q].p, out[q].d)) {
      ++c.certified;
    } else {
      out[c.kept++] = out[q];
    }
  }
  return c;
}

#ifdef WAVETANK_PAIR_AVX2
// Four pairs an iteration: the positions loaded per floe, (x, y) as one 128-bit load and z
// alone, and transposed (on this AMD EPYC the vgatherdpd form of the same loop took 1.7x the
// time for 45 fewer instructions per iteration: docs/performance.md), the nearest
// image by the same operations as min_image (a lane with |d.y / width| >= 1.5 or NaN goes
// through min_image itself), the squared distances and the certificates' closures summed in
// min_image's and squaredNorm's order ((x^2 + y^2) + z^2), the four (d, p) rows transposed
// and stored one after the other, each advancing the count when kept.
template <bool kPeriodic, bool kCertify>
[[gnu::target("avx2")]] PairSweepCounts sweep_avx2(const PairSweep& s, NearPair* out) {
  // Locals: the stores to out could alias s's members for the compiler. Vector3d is three
  // packed doubles; no deref of s.x: it is null for a strip without floes (and no pairs).
  const double* const xb = reinterpret_cast<const double*>(s.x);
  const PairFloes* const floes = s.floes;
  const PairCertificate* const certs = s.certs;
  const double* const spin = s.spin;
  const long p_end = s.p_end;
  double* o = reinterpret_cast<double*>(out);
  long certified_count = 0;
  const __m256d reach2 = _mm256_set1_pd(s.reach2_m2);
  const __m256d width = _mm256_set1_pd(s.width_m);
  const __m256d half_width = _mm256_set1_pd(0.5 * s.width_m);
  const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
  const __m256d one = _mm256_set1_pd(1.0), minus_one = _mm256_set1_pd(-1.0);
  const __m256d half = _mm256_set1_pd(0.5), minus_half = _mm256_set1_pd(-0.5);
  const __m256d one_and_half = _mm256_set1_pd(1.5);
  const __m256d zero = _mm256_setzero_pd();
  const __m256i lane = _mm256_setr_epi64x(0, 1, 2, 3);
  long p = s.p_begin;
  for (; p + 4 <= p_end; p += 4) {
    const double* const a0 = xb + 3 * static_cast<long>(floes[p].i);
    const double* const a1 = xb + 3 * static_cast<long>(floes[p + 1].i);
    const double* const a2 = xb + 3 * static_cast<long>(floes[p + 2].i);
    const double* const a3 = xb + 3 * static_cast<long>(floes[p + 3].i);
    const double* const b0 = xb + 3 * static_cast<long>(floes[p].j);
    const double* const b1 = xb + 3 * static_cast<long>(floes[p + 1].j);
    const double* const b2 = xb + 3 * static_cast<long>(floes[p + 2].j);
    const double* const b3 = xb + 3 * static_cast<long>(floes[p + 3].j);
    const __m256d dxy01 = _mm256_sub_pd(
        _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(b0)), _mm_loadu_pd(b1), 1),
        _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(a0)), _mm_loadu_pd(a1), 1));
    const __m256d dxy23 = _mm256_sub_pd(
        _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(b2)), _mm_loadu_pd(b3), 1),
        _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(a2)), _mm_loadu_pd(a3), 1));
    __m256d dx = _mm256_permute4x64_pd(_mm256_unpacklo_pd(dxy01, dxy23), 0xd8);
    __m256d dy = _mm256_permute4x64_pd(_mm256_unpackhi_pd(dxy01, dxy23), 0xd8);
    const __m256d zb =
        _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadh_pd(_mm_load_sd(b0 + 2), b1 + 2)),
                             _mm_loadh_pd(_mm_load_sd(b2 + 2), b3 + 2), 1);
    const __m256d za =
        _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadh_pd(_mm_load_sd(a0 + 2), a1 + 2)),
                             _mm_loadh_pd(_mm_load_sd(a2 + 2), a3 + 2), 1);
    __m256d dz = _mm256_sub_pd(zb, za);
    if constexpr (kPeriodic) {
      const __m256d wrap = _mm256_cmp_pd(_mm256_and_pd(dy, abs_mask), half_width, _CMP_NLT_UQ);
      const __m256d q = _mm256_div_pd(dy, width);
      const __m256d far =
          _mm256_and_pd(wrap, _mm256_cmp_pd(_mm256_and_pd(q, abs_mask), one_and_half, _CMP_NLT_UQ));
      const __m256d n =
          _mm256_or_pd(_mm256_and_pd(_mm256_cmp_pd(q, half, _CMP_GE_OQ), one),
                       _mm256_and_pd(_mm256_cmp_pd(q, minus_half, _CMP_LE_OQ), minus_one));
      dy = _mm256_blendv_pd(dy, _mm256_sub_pd(dy, _mm256_mul_pd(width, n)), wrap);
      if (_mm256_movemask_pd(far) != 0) {
        alignas(32) double ys[4];
        _mm256_store_pd(ys, dy);
        for (int l = 0; l < 4; ++l) {
          const PairFloes f = floes[p + l];
          ys[l] = min_image(s.x[f.j] - s.x[f.i], s.width_m, true).y();
        }
        dy = _mm256_load_pd(ys);
      }
    }
    const __m256d r2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)),
                                     _mm256_mul_pd(dz, dz));
    int keep = _mm256_movemask_pd(_mm256_cmp_pd(r2, reach2, _CMP_LT_OQ));
    if constexpr (kCertify) {
      // Four certificates (d0, budget), transposed to d0.x, d0.y, d0.z, budget.
      const double* const cb = reinterpret_cast<const double*>(certs + p);
      const __m256d c0 = _mm256_loadu_pd(cb), c1 = _mm256_loadu_pd(cb + 4);
      const __m256d c2 = _mm256_loadu_pd(cb + 8), c3 = _mm256_loadu_pd(cb + 12);
      const __m256d u0 = _mm256_unpacklo_pd(c0, c1), u1 = _mm256_unpackhi_pd(c0, c1);
      const __m256d u2 = _mm256_unpacklo_pd(c2, c3), u3 = _mm256_unpackhi_pd(c2, c3);
      const __m256d cx = _mm256_permute2f128_pd(u0, u2, 0x20);
      const __m256d cy = _mm256_permute2f128_pd(u1, u3, 0x20);
      const __m256d cz = _mm256_permute2f128_pd(u0, u2, 0x31);
      const __m256d budget = _mm256_permute2f128_pd(u1, u3, 0x31);
      const __m256d spin_sum =
          _mm256_add_pd(_mm256_setr_pd(spin[floes[p].i], spin[floes[p + 1].i], spin[floes[p + 2].i],
                                       spin[floes[p + 3].i]),
                        _mm256_setr_pd(spin[floes[p].j], spin[floes[p + 1].j], spin[floes[p + 2].j],
                                       spin[floes[p + 3].j]));
      const __m256d room = _mm256_sub_pd(budget, spin_sum);
      const __m256d ex = _mm256_sub_pd(dx, cx), ey = _mm256_sub_pd(dy, cy);
      const __m256d ez = _mm256_sub_pd(dz, cz);
      const __m256d e2 = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(ex, ex), _mm256_mul_pd(ey, ey)),
                                       _mm256_mul_pd(ez, ez));
      const int certified = keep & _mm256_movemask_pd(_mm256_and_pd(
                                       _mm256_cmp_pd(room, zero, _CMP_GT_OQ),
                                       _mm256_cmp_pd(e2, _mm256_mul_pd(room, room), _CMP_LT_OQ)));
      certified_count += __builtin_popcount(static_cast<unsigned>(certified));
      keep &= ~certified;
    }
    // Rows (d.x, d.y, d.z, p): p in the low 32 bits of the fourth double, as NearPair lays it.
    const __m256d pv = _mm256_castsi256_pd(_mm256_add_epi64(_mm256_set1_epi64x(p), lane));
    const __m256d t0 = _mm256_unpacklo_pd(dx, dy), t1 = _mm256_unpackhi_pd(dx, dy);
    const __m256d t2 = _mm256_unpacklo_pd(dz, pv), t3 = _mm256_unpackhi_pd(dz, pv);
    _mm256_storeu_pd(o, _mm256_permute2f128_pd(t0, t2, 0x20));
    o += 4 * (keep & 1);
    _mm256_storeu_pd(o, _mm256_permute2f128_pd(t1, t3, 0x20));
    o += 4 * ((keep >> 1) & 1);
    _mm256_storeu_pd(o, _mm256_permute2f128_pd(t0, t2, 0x31));
    o += 4 * ((keep >> 2) & 1);
    _mm256_storeu_pd(o, _mm256_permute2f128_pd(t1, t3, 0x31));
    o += 4 * ((keep >> 3) & 1);
  }
  PairSweepCounts c;
  c.kept = (o - reinterpret_cast<double*>(out)) / 4;
  c.certified = certified_count;
  for (; p < s.p_end; ++p) sweep_one(s, p, out, c);
  return c;
}

#endif

}  // namespace

bool pair_sweep_has_avx2() {
#ifdef WAVETANK_PAIR_AVX2
  return cpu_has_avx2();
#else
  return false;
#endif
}

PairSweepCounts sweep_pairs(const PairSweep& s, NearPair* out, IsaChoice isa) {
#ifdef WAVETANK_PAIR_AVX2
  if (isa == IsaChoice::kAuto && pair_sweep_has_avx2()) {
    const bool certify = s.certs != nullptr;
    if (s.periodic)
      return certify ? sweep_avx2<true, true>(s, out) : sweep_avx2<true, false>(s, out);
    return certify ? sweep_avx2<false, true>(s, out) : sweep_avx2<false, false>(s, out);
  }
#endif
  (void)isa;
  return sweep_baseline(s, out);
}

}  // namespace wavetank::twin
