#pragma once
// Buoyancy and Froude-Krylov force by quadrature over the floe's footprint: each column's
// submerged fraction under the local wave surface gives its wetted volume V_q; the force is
// rho_w V (g z^ + a_w) at the centre of buoyancy (a_w at that centre: floes are small next to
// the wavelength), which also gives the restoring torque. Floes out of the water feel nothing.

#include <Eigen/Core>

#include <vector>

#include "twin/contact_normal.hpp"
#include "twin/shapes.hpp"
#include "twin/wave_field.hpp"

namespace wavetank::twin {

struct WetState {
  double volume_m3 = 0.0;                            // submerged volume
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // centre of buoyancy (world)
  double wetted_area_m2 = 0.0;                       // footprint area of wetted columns
  waves::Kinematics water;                           // water motion at the centre of buoyancy
};

struct HydroLoad {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // about the floe centre
};

/// Submerged volume, centre of buoyancy and wetted area of a floe at `pose`; the water motion
/// at the centre is filled in when the floe is wet. Spheres use world-vertical columns.
WetState wet_state(const Shape& shape, const std::vector<Column>& columns, const Pose& pose,
                   const WaveField& wave, double t_s);

/// Buoyancy (+ Froude-Krylov when `froude_krylov`) from a wet state.
HydroLoad buoyancy_load(const WetState& wet, const Pose& pose, double water_density_kg_m3,
                        double gravity_m_per_s2, bool froude_krylov);

}  // namespace wavetank::twin
