#pragma once
// The granular engine: equal dry spheres with the LAMMPS-compatible Hooke/history contact
// (hooke_history.hpp), gravity, and an optional frictional floor, in a box periodic in x and y
// (scene contact.law hooke_history; docs/twin.md "Granular scenes"). Built for speed on one
// core: per-particle records sized for the pair kernel's gather/scatter (measured faster than
// separate arrays, docs/performance.md), a half neighbour list with a skin rebuilt when a
// particle has moved half the skin, particles re-sorted by cell at every rebuild (locality),
// per-contact shear history carried through rebuilds and re-sorts, a branch-free compaction of
// touching pairs before the contact law, no allocation per step.
// Time stepping is LAMMPS's fix nve/sphere (velocity Verlet, solid-sphere inertia 2/5 m r^2).

#include <nlohmann/json.hpp>

#include <cstdint>
#include <vector>

#include "twin/hooke_history.hpp"
#include "twin/scene.hpp"

namespace wavetank::twin {

struct SimulationOptions;

/// Kinematic state of one particle: what the pair kernel gathers for a partner j, in one
/// 72-byte record (one or two cache lines instead of nine arrays; docs/performance.md).
struct GranularParticle {
  double x, y, z, vx, vy, vz, wx, wy, wz;  // position, velocity, angular velocity
};
/// Force and torque of one particle (what the kernel scatters to j).
struct GranularLoad {
  double fx, fy, fz, tx, ty, tz;
};

/// Particle state (index = current storage slot, re-sorted by cell; `id` = input order).
struct GranularParticles {
  std::vector<GranularParticle> s;
  std::vector<GranularLoad> f;
  std::vector<double> floor_shear;  // 3 per particle: floor contact history
  std::vector<std::uint32_t> id;
  std::size_t size() const { return s.size(); }
};

class GranularSystem {
 public:
  /// The scene must have contact.law hooke_history (validate_scene checked the rest).
  explicit GranularSystem(const Scene& scene);

  void add_particle(double x, double y, double z, double vx = 0, double vy = 0, double vz = 0,
                    double wx = 0, double wy = 0, double wz = 0);
  /// Loads supply.state_csv and supply.placed (InputError naming the file and column).
  void load_initial_state();
  /// Forces at the current state without advancing the shear history (LAMMPS's setup).
  void setup();
  /// One velocity-Verlet step. Throws NumericalError on a non-finite state.
  void step();

  const GranularParticles& particles() const { return p_; }
  GranularParticles& particles() { return p_; }
  double dt_s() const { return dt_; }
  double time_s() const { return t_; }
  long steps() const { return steps_; }
  long rebuilds() const { return rebuilds_; }
  double radius_m() const { return radius_; }
  double mass_kg() const { return mass_; }
  const HookeHistoryLaw& law() const { return law_; }
  /// Translational and rotational kinetic energy (sums over particles).
  double kinetic_energy_j() const;
  double rotational_energy_j() const;
  /// Particle-particle contacts at the last force evaluation (pairs with overlap), and on the
  /// floor; mean coordination = 2 x pairs / particles (LAMMPS compute contact/atom, averaged).
  long contact_pairs() const { return contacts_; }
  long floor_contacts() const { return floor_contacts_; }
  double mean_coordination() const;
  /// Neighbour-list pairs (within diameter + skin) at the last rebuild.
  std::size_t listed_pairs() const { return nbr_.size(); }
  /// Rebuilds the neighbour list now (re-sorting particles).
  void rebuild();

 private:
  bool needs_rebuild() const;
  void wrap_positions();
  void sort_by_cell(const std::vector<std::uint32_t>& cell);
  template <bool kUpdate>
  void compute_forces();
  void check_state() const;

  Scene scene_;
  HookeHistoryLaw law_;
  GranularParticles p_;
  double radius_ = 0.5, mass_ = 1.0, dt_ = 0.0, t_ = 0.0, skin_ = 0.0, gravity_ = 0.0;
  double x_lo_ = 0.0, lx_ = 0.0, ly_ = 0.0;
  long steps_ = 0, rebuilds_ = 0, contacts_ = 0, floor_contacts_ = 0;
  // Half neighbour list (CSR by particle): partners j and the 3 shear components per entry.
  std::vector<std::uint32_t> nbr_start_, nbr_;
  std::vector<std::uint32_t> nbr_i_;     // the i of each listed pair
  std::vector<std::uint32_t> touching_;  // listed pairs in contact (per force pass)
  std::vector<double> shear_;
  // Rebuild scratch (kept to avoid allocation).
  std::vector<double> x_ref_, y_ref_, z_ref_;
  std::vector<std::uint32_t> cell_, cell_start_, order_, slot_of_old_;
  std::vector<std::uint32_t> old_start_, old_nbr_;
  std::vector<double> old_shear_, tmp_;
  std::vector<std::uint32_t> tmp_id_;
  std::vector<GranularParticle> tmp_s_;
  std::vector<GranularLoad> tmp_f_;
};

/// Runs a granular scene (simulate() dispatches here) and returns the twin JSON: floes, steps,
/// dt_s, wall_s, settings{}, contacts{}, energy{}, and granular{loop_s, particle_steps_per_s,
/// kinetic_energy_j, rotational_energy_j, mean_coordination, rebuilds}.
nlohmann::json simulate_granular(const Scene& scene, const SimulationOptions& options);

}  // namespace wavetank::twin
