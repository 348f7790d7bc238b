#pragma once
// Tangential contact: a linear spring on the accumulated tangential displacement (per-pair
// history) with a dashpot, capped by Coulomb's limit mu |F_n| (Cundall-Strack). Only run when
// the floe friction is non-zero.

#include <Eigen/Core>

namespace wavetank::twin {

struct TangentialLaw {
  double stiffness_n_per_m = 0.0;
  double damping_ratio = 0.0;
  double friction = 0.0;

  /// Tangential force on B (A gets the opposite). `spring` is the pair's history (updated):
  /// kept in the tangent plane of `normal`, grown by the tangential relative velocity of B
  /// with respect to A times dt, and truncated when the contact slips.
  Eigen::Vector3d force(Eigen::Vector3d& spring, const Eigen::Vector3d& normal,
                        const Eigen::Vector3d& relative_velocity, double normal_force_n,
                        double effective_mass_kg, double dt_s) const;
};

}  // namespace wavetank::twin
