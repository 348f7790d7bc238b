#include "twin/pose_jitter.hpp"

#include <cmath>

#include "waves/dispersion.hpp"

namespace wavetank::twin {

PoseJitter draw_pose_jitter(const SupplySpec& supply, std::mt19937_64& rng) {
  PoseJitter p;
  if (supply.heave_jitter_m > 0) {
    std::uniform_real_distribution<double> heave(-supply.heave_jitter_m, supply.heave_jitter_m);
    p.heave_m = heave(rng);
  }
  if (supply.tilt_jitter_rad > 0) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    // Uniform over the disc: the radius as the square root of a uniform draw.
    const double angle = supply.tilt_jitter_rad * std::sqrt(unit(rng));
    const double azimuth = 2.0 * waves::kPi * unit(rng);
    p.tilt = Eigen::AngleAxisd(angle, Eigen::Vector3d(std::cos(azimuth), std::sin(azimuth), 0.0));
  }
  return p;
}

}  // namespace wavetank::twin
