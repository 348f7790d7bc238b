#pragma once
// Added mass (hydrodynamics.added_mass, off by default): the water a floe accelerates with it.
// Per world direction d (x surge, y sway, z heave) the added mass is m_a,d = C_a,d rho_w V with
// V the submerged volume of the current wet state, and the force is the Morison inertia term
// -m_a,d (a_floe,d - a_water,d). The a_floe part is implicit: the integrator divides the force
// by the effective mass m + m_a,d (Simulation::step); the a_water part is an explicit force
// m_a,d a_water,d. The momentum term v dm_a/dt of a changing wet volume is left out (the usual
// Morison-type simplification); translation only (no added inertia of rotation).

#include <Eigen/Core>

#include "twin/buoyancy.hpp"
#include "twin/scene.hpp"

namespace wavetank::twin {

struct AddedMassModel {
  Eigen::Vector3d coefficient = Eigen::Vector3d::Zero();  // C_a for x, y, z
  double water_density_kg_m3 = 1000.0;
  bool any() const { return (coefficient.array() > 0.0).any(); }
};

AddedMassModel make_added_mass_model(const HydroSpec& hydro);

/// Added mass per direction (kg) of a floe in this wet state (zero out of the water).
inline Eigen::Vector3d added_mass_kg(const AddedMassModel& m, const WetState& wet) {
  return m.water_density_kg_m3 * wet.volume_m3 * m.coefficient;
}

/// Inverse effective mass 1 / (m + m_a) per direction: what the integrator's kicks divide by.
inline Eigen::Vector3d inverse_effective_mass(double mass_kg, const Eigen::Vector3d& m_a) {
  return (Eigen::Vector3d::Constant(mass_kg) + m_a).cwiseInverse();
}

/// The explicit part of the inertia force, m_a a_water, for the added mass `m_a`.
inline Eigen::Vector3d added_mass_water_force(const Eigen::Vector3d& m_a, const WetState& wet) {
  return {m_a.x() * wet.water.ax_m_per_s2, 0.0, m_a.z() * wet.water.az_m_per_s2};
}

}  // namespace wavetank::twin
