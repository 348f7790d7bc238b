#pragma once
// Buoyancy and Froude-Krylov force by quadrature over the floe's footprint: each column's
// submerged fraction under the local wave surface gives its wetted volume V_q; the force is
// rho_w V (g z^ + a_w) at the centre of buoyancy (a_w at that centre: floes are small next to
// the wavelength), which also gives the restoring torque. Floes out of the water feel nothing.

#include <Eigen/Core>

#include <vector>

#include "core/cpu.hpp"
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

/// How far the columns reach from the floe centre: the largest in-plane offset sqrt(u^2+v^2)
/// and the largest half height (for the dry-floe bound of wet_state).
struct ColumnExtent {
  double radial_m = 0.0, half_height_m = 0.0;
};
ColumnExtent column_extent(const std::vector<Column>& columns);

/// True when every column end of a floe centred at `centre` whose columns run along an axis
/// with vertical component `axis_z` is above the surface (`surface` = the wave's local
/// expansion about centre.x): a conservative bound, never true for a floe with a wet column.
bool above_surface(const ColumnExtent& extent, const Eigen::Vector3d& centre, double axis_z,
                   const LocalSurface& surface);

/// The footprint columns as arrays, the form the quadrature's column loop reads (built once
/// per simulation): body-frame offsets, area, half height and volume (area x height) of each.
struct ColumnArrays {
  std::vector<double> u_m, v_m, area_m2, half_height_m, height_m, volume_m3;
  ColumnArrays() = default;
  explicit ColumnArrays(const std::vector<Column>& columns);
  std::size_t size() const { return u_m.size(); }
};

/// True when every column end of such a floe is below the surface: the mirror bound of
/// above_surface (never true for a floe with a column end at or above the water).
bool below_surface(const ColumnExtent& extent, const Eigen::Vector3d& centre, double axis_z,
                   const LocalSurface& surface);

/// Submerged volume, centre of buoyancy and wetted area of a floe at `pose`; the water motion
/// at the centre is filled in when the floe is wet. Spheres use world-vertical columns.
/// With `extent` (of these columns), a floe whose lowest column end lies above the highest the
/// surface reaches under it returns the dry state at once, without the quadrature: the same
/// state (zero volume and area, centre = pose.x) the column loop would give; and one whose
/// highest column end lies below the lowest the surface reaches (below_surface) skips the
/// surface per column: every column is whole under water, bitwise the same state.
WetState wet_state(const Shape& shape, const std::vector<Column>& columns, const Pose& pose,
                   const WaveField& wave, double t_s, const ColumnExtent* extent = nullptr);
/// The same on the columns as arrays (the simulation's form: no conversion per call).
WetState wet_state(const Shape& shape, const ColumnArrays& columns, const Pose& pose,
                   const WaveField& wave, double t_s, const ColumnExtent* extent = nullptr);
/// The same at an instant made once for all floes (WaveField::instant: the ramp's cos / sin
/// and the phase's time part once per step instead of per floe); bitwise the `t_s` form.
WetState wet_state(const Shape& shape, const ColumnArrays& columns, const Pose& pose,
                   const WaveField& wave, const WaveInstant& now,
                   const ColumnExtent* extent = nullptr);

/// Which build of the quadrature's column loop wet_state runs (core/cpu.hpp IsaChoice): kAuto
/// the AVX one when the CPU has AVX (column_loop_has_avx), kBaseline the SSE2 one.
bool column_loop_has_avx();
WetState wet_state(IsaChoice isa, const Shape& shape, const ColumnArrays& columns, const Pose& pose,
                   const WaveField& wave, const WaveInstant& now,
                   const ColumnExtent* extent = nullptr);

/// Buoyancy (+ Froude-Krylov when `froude_krylov`) from a wet state.
HydroLoad buoyancy_load(const WetState& wet, const Pose& pose, double water_density_kg_m3,
                        double gravity_m_per_s2, bool froude_krylov);

}  // namespace wavetank::twin
