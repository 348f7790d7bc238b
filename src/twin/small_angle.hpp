#pragma once
// cos and sin of a small angle (and e^u of a small u) by their Taylor series, for the hot loops
// that turn by small angles (the local wave surface across a floe, a floe's rotation over one
// step): no library call, no branch, and vectorisable.

namespace wavetank::twin {

/// cos u and sin u to the u^8 and u^9 terms: the truncation is below u^10 / 10!, i.e. under an
/// ulp for |u| <= 0.05 and 3e-10 at |u| = 0.5. The last terms multiply by 1 / 8! and 1 / 9!
/// (a division costs ~15 cycles; the difference is far below an ulp of the result).
inline void small_angle_cos_sin(double u, double& c, double& s) {
  constexpr double kInv8 = 1.0 / 40320.0, kInv9 = 1.0 / 362880.0;
  const double u2 = u * u;
  c = 1.0 - u2 * (0.5 - u2 * (1.0 / 24.0 - u2 * (1.0 / 720.0 - u2 * kInv8)));
  s = u * (1.0 - u2 * (1.0 / 6.0 - u2 * (1.0 / 120.0 - u2 * (1.0 / 5040.0 - u2 * kInv9))));
}

/// e^u to the u^9 term, for |u| <= 0.1 (the deep-water profile e^{kz} near the surface): the
/// truncation is below u^10 / 10! = 3e-17 relative there, i.e. within an ulp of std::exp.
inline double small_exp(double u) {
  constexpr double kInv7 = 1.0 / 5040.0, kInv8 = 1.0 / 40320.0, kInv9 = 1.0 / 362880.0;
  return 1.0 +
         u * (1.0 +
              u * (0.5 +
                   u * (1.0 / 6.0 +
                        u * (1.0 / 24.0 +
                             u * (1.0 / 120.0 +
                                  u * (1.0 / 720.0 + u * (kInv7 + u * (kInv8 + u * kInv9))))))));
}

}  // namespace wavetank::twin
