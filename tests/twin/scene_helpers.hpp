#pragma once
// Small scenes for the twin's tests: a still or wavy basin with water or none at all.

#include <string>

#include "core/error.hpp"
#include "twin/scene.hpp"

namespace wavetank::twin::testing {

/// A granular scene (contact.law hooke_history: one dry sphere on a frictional floor in a box
/// periodic in x and y, LAMMPS units), the base the granular tests edit key by key.
inline constexpr const char* kGranularScene = R"(
name: g
domain: {x_min_m: 0, barrier_x_m: 10, width_m: 10, periodic_x: true, water_depth_m: deep,
         floor: {z_m: 0, friction: 0.5}}
wave: {amplitude_m: 0, frequency_hz: 1}
floes: {shape: sphere, size_m: 1, density_kg_m3: 1.9, friction: 0.5}
contact: {law: hooke_history, kn_n_per_m: 2.0e4, gamma_n_per_s: 161.4}
supply: {placed: [{position_m: [1, 1, 0.5]}]}
hydrodynamics: {buoyancy: false, froude_krylov: false, form_drag: 0, skin_drag: 0,
                linear_damping: 0}
run: {duration_s: 0.01, dt_s: 5.0e-4, gravity_m_per_s2: 1}
)";

/// A wide basin, deep water, no wave, default hydrodynamics; no floes placed.
inline Scene basin(ShapeKind shape, double size_m, double thickness_m, double density = 900.0) {
  Scene s;
  s.name = "test";
  s.domain.x_min_m = -20.0;
  s.domain.barrier_x_m = 20.0;
  s.domain.width_m = 40.0;
  s.domain.sides = SideBoundary::kPeriodic;  // floes at y = 0 touch no wall
  s.domain.water_depth_m = 10.0;
  s.wave.amplitude_m = 0.0;
  s.wave.frequency_hz = 1.0;
  s.floes.shape = shape;
  s.floes.size_m = size_m;
  s.floes.thickness_m = thickness_m;
  s.floes.density_kg_m3 = density;
  s.floes.collision_time_s = 0.01;
  s.hydro.quadrature = 4;
  s.run.duration_s = 1.0;
  return s;
}

/// A 0.8 m strip of tank run 5 at the barrier (A 2 cm, 0.86 Hz, 0.2 m periodic width): a
/// C0 = 0.85 cover with a feeder, 2 s; small enough for stability and resume tests.
inline Scene small_tank() {
  Scene s;
  s.name = "small_tank";
  s.domain.x_min_m = 14.2;
  s.domain.barrier_x_m = 15.0;
  s.domain.width_m = 0.2;
  s.domain.water_depth_m = 0.515;
  s.wave.amplitude_m = 0.02;
  s.wave.frequency_hz = 0.86;
  s.wave.ramp_periods = 1.0;
  s.floes.collision_time_s = 0.02;
  s.supply.initial_concentration = 0.85;
  s.supply.initial_x_from_m = 14.25;
  s.supply.initial_x_to_m = 15.0;
  s.supply.feeder = true;
  s.supply.feeder_concentration = 0.85;
  s.supply.feeder_x_m = 14.25;
  s.hydro.quadrature = 1;
  s.run.duration_s = 2.0;
  s.probes.points = 50;
  s.probes.interval_s = 0.25;
  return s;
}

/// About 1100 discs of small_tank's wave in three stacked layers between side walls on a 4.3 m
/// strip, waves from the start, bottom-layer drag and a feeder row: above the 1000-floe
/// threshold where the step's loops run in parallel and step() sorts the floes in space.
inline Scene layered_disc_strip() {
  Scene s = small_tank();
  s.domain.x_min_m = 0.0;
  s.domain.barrier_x_m = 4.3;
  s.domain.width_m = 0.3;
  s.domain.sides = SideBoundary::kWalls;
  s.wave.ramp_periods = 0.0;
  s.floes.shape = ShapeKind::kDisc;
  s.hydro.drag_on = DragOn::kBottomLayer;
  s.supply.initial_x_from_m = 0.2;
  s.supply.initial_x_to_m = 4.2;
  s.supply.initial_layers = 3;
  s.supply.feeder_x_m = 0.1;
  return s;
}

/// Hydrodynamics switched off entirely (contact experiments in air).
inline void dry(Scene& s) {
  s.hydro.buoyancy = false;
  s.hydro.froude_krylov = false;
  s.hydro.form_drag = 0.0;
  s.hydro.skin_drag = 0.0;
  s.hydro.vertical_drag = 0.0;
  s.hydro.linear_damping = 0.0;
}

/// All dissipation off (energy tests), buoyancy and Froude-Krylov kept.
inline void inviscid(Scene& s) {
  s.hydro.form_drag = 0.0;
  s.hydro.skin_drag = 0.0;
  s.hydro.vertical_drag = 0.0;
  s.hydro.linear_damping = 0.0;
}

/// The field the InputError of parse_scene names for this scene text ("" when it is accepted).
inline std::string refused_field(const std::string& text, const std::string& path) {
  try {
    parse_scene(text, path);
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}

}  // namespace wavetank::twin::testing
