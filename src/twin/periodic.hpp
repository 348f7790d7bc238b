#pragma once
// The nearest image across a strip periodic in y, in the one exact form the broad phase, its
// rebuild check and the contact pass's pair sweep share (pair_distance.cpp's AVX2 loop does the
// same operations lane by lane): results do not depend on which of them computed an offset.

#include <Eigen/Core>

#include <cmath>

namespace wavetank::twin {

/// std::round(t) for the wrapped offsets of periodic sides (|t| < 1.5 but for round-off): the
/// same value, zero's sign included, without the libm call; anything else falls back.
inline double round_offset(double t) {
  if (t >= 0.5) return t < 1.5 ? 1.0 : std::round(t);
  if (t <= -0.5) return t > -1.5 ? -1.0 : std::round(t);
  return std::copysign(0.0, t);
}

/// The nearest image of the offset d on a strip periodic in y of width `width` (d itself when
/// not `periodic`): d.y - width x round(d.y / width).
inline Eigen::Vector3d min_image(Eigen::Vector3d d, double width, bool periodic) {
  if (!periodic) return d;
  // |d.y| < width / 2 exactly when the rounded quotient is below 1/2 in size (width / 2 is
  // exact and the division rounds monotonically, with more than 2^-54 to spare below 1/2):
  // the usual case, no wrap, without the division. Past it the quotient is at least 1/2 in
  // size, so round_offset's zero branch (whose sign could differ from a plain 0) is not taken.
  if (std::fabs(d.y()) < 0.5 * width) return d;
  d.y() -= width * round_offset(d.y() / width);
  return d;
}

}  // namespace wavetank::twin
