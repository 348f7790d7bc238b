#pragma once
// Drag and linear damping against the water's motion at the centre of buoyancy:
// form drag 0.5 rho C_f (width x mean submerged height) |u| u on the horizontal relative
// velocity, skin drag 0.5 rho C_s A_wet |u| u along the bottom, optional quadratic heave drag,
// and linear heave and pitch/roll damping as a fraction of critical (our reading of Table 4's
// "viscous damping coefficient 0.4"), all scaled by how wet the floe is.

#include <Eigen/Core>

#include "twin/buoyancy.hpp"
#include "twin/scene.hpp"

namespace wavetank::twin {

/// Per-scene constants of the drag model, derived once.
struct DragModel {
  double rho = 1000.0;
  double form_coefficient = 0.0, skin_coefficient = 0.0, vertical_coefficient = 0.0;
  double width_m = 0.0;  // frontal width of the rim (floe size)
  double footprint_area_m2 = 0.0;
  double floating_volume_m3 = 0.0;       // m / rho_w: the wet volume of a floe at rest
  double heave_damping_n_s_per_m = 0.0;  // 2 zeta sqrt(k_heave m)
  double pitch_damping_n_m_s = 0.0;      // 2 zeta sqrt(k_pitch I)
  bool any() const;
};

/// Builds the model from the scene and the floe's mass properties (columns give the
/// waterplane moment for the pitch stiffness).
DragModel make_drag_model(const Scene& scene, const Shape& shape, const MassProperties& mass,
                          const std::vector<Column>& columns);

/// Drag force and torque on a floe moving at v (centre) with angular velocity omega;
/// `k_omega` = wave number x angular frequency (the surface slope rate per unit elevation).
HydroLoad drag_load(const DragModel& model, const WetState& wet, const Pose& pose,
                    const Eigen::Vector3d& v, const Eigen::Vector3d& omega, double k_omega);

}  // namespace wavetank::twin
