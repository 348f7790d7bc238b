#include "twin/contact_friction.hpp"

#include <cmath>

namespace wavetank::twin {

Eigen::Vector3d TangentialLaw::force(Eigen::Vector3d& spring, const Eigen::Vector3d& n,
                                     const Eigen::Vector3d& v_rel, double f_n, double m_eff,
                                     double dt) const {
  // Rotate the history into the current tangent plane, keeping its length.
  const double before = spring.norm();
  spring -= spring.dot(n) * n;
  const double after = spring.norm();
  if (after > 0.0) spring *= before / after;
  const Eigen::Vector3d v_t = v_rel - v_rel.dot(n) * n;
  spring += v_t * dt;
  const double c = 2.0 * damping_ratio * std::sqrt(stiffness_n_per_m * m_eff);
  Eigen::Vector3d f = -stiffness_n_per_m * spring - c * v_t;
  const double limit = friction * std::fabs(f_n);
  const double magnitude = f.norm();
  if (magnitude > limit) {
    f *= magnitude > 0.0 ? limit / magnitude : 0.0;
    spring = -f / stiffness_n_per_m;  // sliding: the spring holds exactly the Coulomb force
  }
  return f;
}

}  // namespace wavetank::twin
