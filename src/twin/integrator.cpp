#include "twin/integrator.hpp"

#include <algorithm>
#include <cmath>

namespace wavetank::twin {
namespace {
// A floe in a pile is squeezed by contacts above and below: its translational contact mode
// sees about twice the pair stiffness over its own mass (k / m_eff with m_eff = m / 2).
constexpr double kContactModeFactor = 2.0;
}  // namespace

StabilityLimit stability_limit(const StabilityInputs& in) {
  StabilityLimit s;
  auto consider = [&](double omega, double zeta, const char* name) {
    if (!(omega > 0)) return;
    const double dt = 2.0 / omega * (std::sqrt(1.0 + zeta * zeta) - zeta);
    if (s.dt_limit_s == 0.0 || dt < s.dt_limit_s) {
      s.dt_limit_s = dt;
      s.omega_max_rad_per_s = omega;
      s.limited_by = name;
    }
  };
  if (in.contact_stiffness_n_per_m > 0 && in.mass_kg > 0) {
    consider(std::sqrt(kContactModeFactor * in.contact_stiffness_n_per_m / in.mass_kg),
             in.contact_damping_ratio, "contact");
    const double lever2 = in.bounding_radius_m * in.bounding_radius_m;
    if (in.inertia_lateral_kg_m2 > 0) {
      consider(std::sqrt(kContactModeFactor * in.contact_stiffness_n_per_m * lever2 /
                         in.inertia_lateral_kg_m2),
               in.contact_damping_ratio, "contact rocking");
    }
  }
  if (in.hydrostatic_stiffness_n_per_m > 0 && in.mass_kg > 0) {
    const double omega = std::sqrt(in.hydrostatic_stiffness_n_per_m / in.mass_kg);
    const double zeta = in.hydro_damping_n_s_per_m / (2.0 * in.mass_kg * omega);
    consider(omega, zeta, "hydrostatic");
  }
  return s;
}

Eigen::Quaterniond rotate(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega, double dt) {
  const double angle = omega.norm() * dt;
  if (angle == 0.0) return q;
  const Eigen::Quaterniond step(Eigen::AngleAxisd(angle, omega.normalized()));
  return (step * q).normalized();
}

Eigen::Vector3d angular_velocity(const Eigen::Matrix3d& r, const Eigen::Vector3d& l,
                                 double inv_lateral, double inv_axial) {
  Eigen::Vector3d body = r.transpose() * l;
  body.x() *= inv_lateral;
  body.y() *= inv_lateral;
  body.z() *= inv_axial;
  return r * body;
}

}  // namespace wavetank::twin
