#pragma once
// Time stepping: velocity Verlet for translation; for rotation the angular momentum (world
// frame) is kicked like a velocity and the orientation quaternion is advanced by the exact
// rotation exp(omega dt) with omega = R I^-1 R^T L. The stable step comes from the stiffest
// oscillator in the scene: contact (translational and rocking) and hydrostatic heave/pitch.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace wavetank::twin {

struct StabilityInputs {
  double contact_stiffness_n_per_m = 0.0;
  double contact_damping_ratio = 0.0;
  double mass_kg = 0.0;
  double inertia_lateral_kg_m2 = 0.0;
  double inertia_axial_kg_m2 = 0.0;
  double bounding_radius_m = 0.0;
  double rocking_stiffness_factor = 1.0;  // the face law's (face_contact.hpp kJoinRockingFactor)
  double hydrostatic_stiffness_n_per_m = 0.0;  // rho_w g A_footprint
  double hydro_damping_n_s_per_m = 0.0;
};

struct StabilityLimit {
  double dt_limit_s = 0.0;  // 2 / omega_max x (sqrt(1 + zeta^2) - zeta): the Verlet bound
  double omega_max_rad_per_s = 0.0;
  const char* limited_by = "";  // "contact", "contact rocking" or "hydrostatic"
};

/// Stability limit of velocity Verlet for the scene's stiffest mode.
StabilityLimit stability_limit(const StabilityInputs& in);

/// The floe's hydrostatic heave frequency sqrt(rho_w g A / m) (0 without buoyancy): one of the
/// modes stability_limit considers, and the scale of the held hydrodynamics' bound.
double heave_omega_rad_per_s(const StabilityInputs& in);

/// Mean rebound ratio of a head-on binary collision as this integrator computes it: the 1-D
/// relative motion (effective mass m_eff, spring k, dashpot 2 zeta sqrt(k m_eff) acting on the
/// predicted velocity, force only while the overlap is positive) stepped with velocity Verlet
/// at dt, averaged over `phases` first-touch times spread uniformly over one step.
double discrete_restitution(double stiffness_n_per_m, double effective_mass_kg, double zeta,
                            double dt_s, int phases = 64);

/// The damping ratio for which discrete_restitution equals `restitution` at this dt (the
/// integrator's rebound is biased low by O((dt / t_c)^2): 6 % at 15 steps per collision for
/// e = 0.25). Returns the analytic zeta when e is 0 or 1, or when no ratio in [0, 1] matches.
double calibrated_damping_ratio(double restitution, double stiffness_n_per_m,
                                double effective_mass_kg, double dt_s);

/// Advances orientation q by the rotation with angular velocity omega (world) over dt.
Eigen::Quaterniond rotate(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega, double dt_s);

/// World angular velocity from world angular momentum for an axisymmetric body (inline: the
/// drift and pair loops call it per floe and pair).
inline Eigen::Vector3d angular_velocity(const Eigen::Matrix3d& r, const Eigen::Vector3d& l,
                                        double inverse_lateral, double inverse_axial) {
  Eigen::Vector3d body = r.transpose() * l;
  body.x() *= inverse_lateral;
  body.y() *= inverse_lateral;
  body.z() *= inverse_axial;
  return r * body;
}

}  // namespace wavetank::twin
