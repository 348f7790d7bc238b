#include "twin/drag.hpp"

#include <algorithm>
#include <cmath>

namespace wavetank::twin {

bool DragModel::any() const {
  return form_coefficient > 0 || skin_coefficient > 0 || vertical_coefficient > 0 ||
         heave_damping_n_s_per_m > 0 || pitch_damping_n_m_s > 0;
}

DragModel make_drag_model(const Scene& scene, const Shape& shape, const MassProperties& mass,
                          const std::vector<Column>& columns) {
  DragModel m;
  const HydroSpec& h = scene.hydro;
  m.rho = h.water_density_kg_m3;
  m.form_coefficient = h.form_drag;
  m.skin_coefficient = h.skin_drag;
  m.vertical_coefficient = h.vertical_drag;
  m.width_m = scene.floes.size_m;
  m.footprint_area_m2 = shape.footprint_area_m2();
  m.floating_volume_m3 = mass.mass_kg / m.rho;
  const double g = scene.run.gravity_m_per_s2;
  double waterplane_moment = 0.0;  // integral of u^2 over the footprint
  for (const Column& c : columns) waterplane_moment += c.area_m2 * c.u_m * c.u_m;
  const double k_heave = m.rho * g * m.footprint_area_m2;
  const double k_pitch = m.rho * g * waterplane_moment;
  m.heave_damping_n_s_per_m = 2.0 * h.linear_damping * std::sqrt(k_heave * mass.mass_kg);
  m.pitch_damping_n_m_s = 2.0 * h.linear_damping * std::sqrt(k_pitch * mass.inertia_lateral_kg_m2);
  return m;
}

HydroLoad drag_load(const DragModel& m, const WetState& wet, const Pose& pose,
                    const Eigen::Vector3d& v, const Eigen::Vector3d& omega, double k_omega) {
  HydroLoad load;
  if (wet.volume_m3 <= 0.0) return load;
  const double wet_fraction = std::min(1.0, wet.volume_m3 / m.floating_volume_m3);
  const Eigen::Vector2d u(wet.water.u_m_per_s - v.x(), -v.y());
  const double speed = u.norm();
  const double mean_submerged = wet.volume_m3 / m.footprint_area_m2;
  const double horizontal =
      0.5 * m.rho * speed *
      (m.form_coefficient * m.width_m * mean_submerged + m.skin_coefficient * wet.wetted_area_m2);
  const double w = wet.water.w_m_per_s - v.z();
  double vertical = 0.5 * m.rho * m.vertical_coefficient * wet.wetted_area_m2 * std::fabs(w) * w;
  vertical += wet_fraction * m.heave_damping_n_s_per_m * w;
  load.force = Eigen::Vector3d(horizontal * u.x(), horizontal * u.y(), vertical);
  // Drag acts at the centre of buoyancy: the lever arm tips a floe pushed by the current.
  load.torque = (wet.centre - pose.x).cross(load.force);
  if (m.pitch_damping_n_m_s > 0.0) {
    // A floe riding the surface turns about y at -d(d eta/dx)/dt = -k omega eta (linear wave).
    const Eigen::Vector3d surface_omega(0.0, -k_omega * wet.water.eta_m, 0.0);
    Eigen::Vector3d relative = omega - surface_omega;
    relative.z() = 0.0;  // yaw is not restored by the water
    load.torque -= wet_fraction * m.pitch_damping_n_m_s * relative;
  }
  return load;
}

}  // namespace wavetank::twin
