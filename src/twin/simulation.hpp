#pragma once
// The simulation (how): floe state as structure-of-arrays, derived numerics, the force pass
// and the time step. simulate() in twin.hpp drives it; tests use it directly for single-floe
// and two-floe experiments.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "twin/added_mass.hpp"
#include "twin/broad_phase.hpp"
#include "twin/buoyancy.hpp"
#include "twin/contact_friction.hpp"
#include "twin/contact_normal.hpp"
#include "twin/drag.hpp"
#include "twin/face_contact.hpp"
#include "twin/feeder.hpp"
#include "twin/integrator.hpp"
#include "twin/pair_distance.hpp"
#include "twin/scene.hpp"
#include "twin/wave_field.hpp"

namespace wavetank::twin {

/// Numbers the simulation derived from the scene (reported in the JSON "settings").
struct Derived {
  MassProperties mass;
  double stiffness_n_per_m = 0.0;
  double damping_ratio = 0.0;             // analytic: e of the continuous spring-dashpot
  double integrator_damping_ratio = 0.0;  // used: e of the discrete collision at dt
  double collision_time_s = 0.0;
  double dt_s = 0.0;
  StabilityLimit limit;
  double wave_number_rad_per_m = 0.0;
  double omega_rad_per_s = 0.0;
  double equilibrium_draft_m = 0.0;  // still-water draft of a lone floe (for placement)
};

struct FloeArrays {
  std::vector<Eigen::Vector3d> x, v, l;  // position, velocity, angular momentum (world)
  std::vector<Eigen::Quaterniond> q;
  std::vector<Eigen::Vector3d> f, tau;  // force, torque (current)
  std::vector<unsigned char> fixed, has_floe_below, in_contact;
  // 1 while the floe feels the spawn allowance against the walls (placed into a wall beyond it,
  // not yet within it since: the feeder's rows, placed at the water's orbital excursion, can
  // start inside the upwave wall; kOverlapCapFraction in contact_normal.hpp).
  std::vector<unsigned char> wall_spawned;
  // Stable identity: the floe's creation number (0, 1, ... in the order add_floe saw them). The
  // index of a floe in these arrays changes when the simulation sorts the floes in space
  // (Simulation::sort_floes); the id does not.
  std::vector<std::uint32_t> id;
  std::size_t size() const { return x.size(); }
};

struct StepStats {
  long contacts = 0;
  double max_overlap_m = 0.0;  // the deepest pair contact of the last contact pass
  long crossed_contacts = 0;   // of its pair contacts, those whose cores cross
  // The deepest wall contact of the last force pass felt in full: a floe spawned into a wall
  // beyond the allowance (the far feeder's rows) is left out until it is within it.
  double max_wall_overlap_m = 0.0;
  long dry_floes = 0;  // floes out of the water (no quadrature, no drag) in the last force pass
  // x force the floes exert on the barrier plane in the last force pass (N; positive = pushed
  // downwave; the dashpot may make it negative), summed over the floes in index order (the
  // current, spatially sorted order: the same at every thread count).
  double barrier_force_n = 0.0;
  // Pairs within reach (centre distance below two bounding radii) in the last contact pass: of
  // these, narrow_phase_calls went to contact_between and certified_apart were skipped by
  // their separation certificate (proven apart; docs/twin.md). Summed over the owners.
  long narrow_phase_calls = 0;
  long certified_apart = 0;
};

class Simulation {
 public:
  /// Steps between spatial sorts of the floes (above the parallel threshold): the cover moves
  /// by the Stokes drift (cm/s) and floes near each other stay near each other for many wave
  /// periods, so a sort every 200 steps (~0.5 s in a field case) keeps the order fresh. A sort
  /// (0.16 ms for 6000 floes from random order, BM_FloeSort) and its forced rebuild (1.6 ms,
  /// BM_BroadPhaseRebuild) every 200 steps of ~3 ms each cost 0.3 % of the run.
  static constexpr long kSortEverySteps = 200;

  explicit Simulation(const Scene& scene);

  const Scene& scene() const { return scene_; }
  const Derived& derived() const { return derived_; }
  const Shape& shape() const { return shape_; }
  /// The face law the contact pass applies to this scene's pairs (face_contact.hpp).
  FaceInForce face_in_force() const { return twin::face_in_force(shape_, scene_.contact.face); }
  const WaveField& wave() const { return wave_; }
  /// Writable for tests and drivers that move floes between steps: a change of q (not of x,
  /// which the certificates compare directly) must be followed by compute_forces(), which drops
  /// the separation certificates (their rotation sums see only step()'s rotations).
  FloeArrays& floes() { return floes_; }
  const FloeArrays& floes() const { return floes_; }
  double time_s() const { return t_; }
  long steps() const { return steps_; }
  const StepStats& last_stats() const { return stats_; }
  /// Contacts of the last force pass: for p in touching_pairs(), pair p of pairs() pushes floe
  /// j with pair_forces()[p] and floe i with its negative (probes: the compression profile);
  /// pair_forces() of the other pairs are stale.
  const std::vector<PairEntry>& pairs() const { return broad_.pairs(); }
  const std::vector<Eigen::Vector3d>& pair_forces() const { return pair_force_; }
  /// The pairs that touched in the last force pass (pairs with both floes fixed excepted), in
  /// pair order.
  const std::vector<std::uint32_t>& touching_pairs() const { return touching_; }
  /// Neighbour-list rebuilds so far (benchmarks amortise their cost over the steps).
  long neighbour_rebuilds() const { return broad_.rebuilds(); }

  /// Adds a floe (body z axis = world z rotated by `q`).
  void add_floe(const Eigen::Vector3d& x, const Eigen::Vector3d& v, const Eigen::Quaterniond& q,
                bool fixed = false);
  /// Recomputes forces at the current state (called once before the first step).
  void compute_forces();
  /// One velocity-Verlet step of dt (derived().dt_s). Throws NumericalError on NaN/runaway.
  void step();
  /// Places initial cover (called by simulate()).
  void place_initial_cover();
  /// The feeder check (src/twin/feeder.cpp; docs/twin.md). The far feeder (follow: none) puts a
  /// row on its line whenever every floe's mean position is a row spacing downwave of it. The
  /// near feeder (follow: pile) delivers the far feeder's settled stream: row n is due at
  /// t0 + n spacing / V on the first line (earlier on a line that moved upwave) and enters at
  /// its place in that stream, at the lone floe's drift V; a row that would overlap the
  /// upwave-most floe moves upwave to touch it, and waits while that is upwave of the line.
  /// Needs set_feed_clock() first.
  void feed();
  /// The near feeder's schedule: t0 and V (near_feeder_clock); set before the first feed() and
  /// again after a resume (it is the scene's, not in the checkpoint). No-op for a far feeder.
  void set_feed_clock(const NearFeederClock& clock);
  /// Near feeder: the rows of the stream due by now on the current line (fed + waiting).
  long feeder_rows_due() const;
  /// A floe entering as the feeder places it: mean position x_mean (displaced by the orbital
  /// excursion), at rest on the surface, orbital velocity plus a drift (default the surface
  /// Stokes drift, the far feeder's; the near feeder's is the lone floe's drift V).
  void add_fed_floe(double x_mean_m, double y_m);
  void add_fed_floe(double x_mean_m, double y_m, double drift_m_per_s);
  /// The feed line now (supply.feeder.x_m, or with follow: pile the near feeder's line).
  double feed_line_x_m() const { return feed_line_x_; }
  /// follow: pile: the rafted zone's front is at x0; the line moves to x0 - gap if that is
  /// upwave of it (never downwave, never upwave of supply.feeder.x_m). No-op otherwise.
  void follow_front(double x0_m);
  long feeder_rows() const { return feeder_rows_; }
  /// Sets the clock before the first step (the near feeder's shifted start).
  void start_clock(double t_s);
  /// The hydrodynamic loads' step in contact steps (the scene's hydrodynamics.every_steps).
  int hydro_every_steps() const { return hydro_every_; }
  /// Floes out of the water skip the quadrature (on by default; off only to test that the
  /// skip changes nothing).
  void skip_dry_floes(bool on) { skip_dry_ = on; }
  /// Separation certificates (docs/twin.md): a pair the narrow phase found apart keeps a proven
  /// lower bound on its gap, and while its relative motion since cannot have closed it the
  /// narrow phase is skipped (its answer would be "not touching": the same results, bitwise).
  /// On by default; off only to test that they change nothing.
  void use_separation_certificates(bool on) {
    certificates_ = on;
    cert_rebuild_ = -1;  // the spin sums stood still while off
  }
  /// A constant force on every free floe, added to its weight (tests: a known push against the
  /// barrier; zero by default, never set by scenes).
  void set_body_force_n(const Eigen::Vector3d& force) { body_force_ = force; }
  /// Kinetic energy (translation + rotation) of all floes.
  double kinetic_energy_j() const;
  /// World pose of floe i.
  Pose pose(std::size_t i) const;
  /// Surface z of the top and bottom of floe i along the vertical through (x, y), if covered.
  bool vertical_extent(std::size_t i, double x_m, double y_m, double& bottom_m,
                       double& top_m) const;

  /// Renumbers the floes in space (floe_order.hpp: by broad-phase cell, x-major), carrying
  /// every per-floe array, the ids and the tangential history; the neighbour list is rebuilt
  /// at the next force pass. step() does this itself every kSortEverySteps steps (at a step
  /// count, so that a resumed run sorts at the same steps) when above the parallel threshold.
  void sort_floes();
  /// Off: sort_floes() keeps the order (the identity permutation, with everything else as
  /// when on: tests compare the two). On by default.
  void set_spatial_sort(bool on) { spatial_sort_ = on; }
  /// Steps between step()'s sorts (default kSortEverySteps; tests shorten it). Not in the
  /// checkpoint: set it again after a resume, like skip_dry_floes.
  void set_sort_interval_steps(long steps) { sort_every_ = std::max(1L, steps); }
  /// index_by_id()[id] is the current index of the floe with that id.
  std::vector<std::size_t> index_by_id() const;

  /// Binary state for checkpoints (bitwise continuation).
  std::string serialize() const;
  void deserialize(const std::string& bytes);

 private:
  // The neighbour list (rebuilt first when `rebuild`) and the force of every touching pair.
  void contact_pass(bool rebuild);
  // One loop over the floes, each floe's forces summed in this order: weight, hydrodynamics,
  // its pairs' forces (pair order), walls; with kKick then the second half kick and the state
  // check. Returns the lowest index of a floe in a bad state (non-finite or runaway), else the
  // floe count.
  template <bool kKick, bool kAddedMass>
  long floe_pass();
  // dt/2 x the acceleration of floe i (with added mass: over its effective mass).
  template <bool kAddedMass>
  Eigen::Vector3d half_kick(long i, double dt_s) const;
  bool state_ok(long i) const;
  // The floe ranges [floe_bounds_[c], floe_bounds_[c + 1]) and pair ranges of the `owners`
  // threads of the step's three loops (each loop gives range c to thread c; floe_order.hpp),
  // recomputed from the current pair list when `force` or the owner count changed.
  void update_ownership(int owners, bool force);
  // After a step on several owners: adds each owner's work and, every kBalanceEverySteps steps,
  // moves the shares towards the measured speeds (rebalance_shares) and the ranges with them.
  void account_owners();
  // Threads for loops over n floes (1 below the parallel threshold).
  static int owner_count(long n);
  // The NumericalError for floe index i (the message names its id, the stable number).
  [[noreturn]] void throw_bad_state(long i) const;
  // One fed row at mean position row_x (floe x jittered about it), entering at `drift`.
  void place_fed_row(double row_x_m, double drift_m_per_s);
  // The near feeder's check (feed() with follow: pile).
  void feed_near();
  // Near feeder: the settled lone floe's state nearest the phase of mean position x_mean now.
  const LoneFloeState& orbit_state(double x_mean_m) const;
  // Where a fed floe with mean position x_mean enters (displaced position).
  double fed_position_x_m(double x_mean_m) const;
  // The mean position whose fed floe enters at displaced position x (fed_position_x_m inverted).
  double fed_mean_x_m(double x_m) const;
  // The step with or without added mass (the per-floe effective mass; the flag is hoisted).
  template <bool kAddedMass>
  void step_with();
  // Inverse effective masses 1 / (m + m_a) of every floe at its current wet state.
  void update_added_mass();
  Eigen::Vector3d core_support(std::size_t i, const Eigen::Vector3d& direction) const;
  // Pose and angular velocity of every floe at the current position, orientation and angular
  // momentum, the passes' per-floe cache (the drift loop fills it; compute_forces() here).
  void refresh_rotations();
  const Pose& cached_pose(std::size_t i) const { return poses_[i]; }

  Scene scene_;
  Derived derived_;
  Shape shape_;
  WaveField wave_;
  std::vector<Eigen::Vector3d> samples_;
  std::vector<Column> columns_;
  ColumnArrays column_arrays_;  // the same columns as arrays (the quadrature's form)
  NormalLaw normal_;
  // The spawn allowance (kOverlapCapFraction of d), and the floes placed since the last force
  // pass: those with id >= fresh_id_from_. A pair of which one floe is fresh and that overlaps by
  // more than the allowance in that pass is a spawned pair (PairEntry::spawned); so is a fresh
  // floe and a wall (FloeArrays::wall_spawned).
  double spawn_allowance_m_ = 0.0;
  std::uint32_t fresh_id_from_ = 0;
  TangentialLaw tangential_;
  DragModel drag_;
  AddedMassModel added_mass_;
  std::vector<Eigen::Vector3d> inv_m_;  // with added mass: 1 / (m + m_a) per direction
  // Hydrodynamics every N steps (hydro_every_ = N > 1; docs/twin.md): per floe the pressure
  // load (buoyancy, Froude-Krylov, added mass's water force) of its last quadrature, the step
  // count it was taken at (kNoQuadrature: nothing held), its change per step since the
  // quadrature before (zero unless the floe was wet at both), the wet geometry the drag reads
  // every step (volume, 0 when the floe was dry; wetted area; centre of buoyancy less the
  // floe's centre), and with added mass its inverse effective mass then. Empty when N = 1.
  static constexpr long kNoQuadrature = -1;
  struct HeldHydro {
    Eigen::Vector3d f, tau, df, dtau;
    long step = kNoQuadrature;
    double volume_m3 = 0.0, wetted_area_m2 = 0.0;
    Eigen::Vector3d centre_offset_m = Eigen::Vector3d::Zero();
  };
  int hydro_every_ = 1;
  std::vector<HeldHydro> held_;
  std::vector<Eigen::Vector3d> held_inv_m_;
  BroadPhase broad_;
  FloeArrays floes_;
  // Per-pair results of the contact pass (indexed like the pair list).
  std::vector<Eigen::Vector3d> pair_force_, pair_torque_i_, pair_torque_j_;
  std::vector<unsigned char> pair_below_;
  // Separation certificates, per pair (indexed like the pair list, valid for the list of
  // rebuild number cert_rebuild_, -1: none): the offset d0 of j from i when the narrow phase
  // proved the pair apart by a gap g0, and budget = g0 - eps + S0, S0 = spin_[i] + spin_[j]
  // then (0: no certificate). Per floe, spin_[i] sums the chords rotation_chord_m of its core
  // over the steps since the sums started: a bound on how far any core point of floe i has
  // moved by its rotations. cert_floes_ and cert_scratch_: a rebuild's copies of the old list.
  using Certificate = PairCertificate;
  std::vector<Certificate> certs_, cert_scratch_;
  std::vector<PairFloes> cert_floes_;
  std::vector<double> spin_;
  long cert_rebuild_ = -1;
  bool certificates_ = true;
  // The touching pairs in pair order, and per floe i its touching pairs in pair order: entries
  // [touch_offsets_[i], touch_offsets_[i + 1]) of touch_members_, each 2 p + (i is the pair's j).
  std::vector<std::uint32_t> touching_, touch_offsets_, touch_members_, touch_fill_;
  // Per owner of the contact pass: its pairs for the narrow phase (within reach, no standing
  // certificate), and those touching (pair order).
  std::vector<std::vector<NearPair>> owner_near_;
  std::vector<std::vector<std::uint32_t>> owner_touching_;
  std::vector<Eigen::Vector3d> f_prev_, tau_prev_;
  // Per floe, valid during a force pass: its pose (x and the body -> world rotation of q; the
  // pair loop passes it by reference, no copy per pair), and the angular velocity from l (free
  // floes; the passes compute a fixed floe's with zero inverse inertia).
  std::vector<Pose> poses_;
  std::vector<Eigen::Vector3d> omega_;
  std::vector<double> barrier_fx_;    // per floe: x force on the barrier (wall pass)
  std::vector<std::uint32_t> order_;  // the last sort's permutation (new k was old order_[k])
  std::vector<long> floe_bounds_, pair_bounds_;  // ownership ranges (update_ownership)
  // Per owner: its work share, and since the last rebalance its work (floe-weighted) and its
  // seconds inside the step's loops (the cores differ in speed: the shares follow).
  std::vector<double> owner_shares_, owner_work_, owner_s_;
  long balance_steps_ = 0;
  bool spatial_sort_ = true;
  long sort_every_ = kSortEverySteps;
  Eigen::Vector3d body_force_ = Eigen::Vector3d::Zero();
  std::mt19937_64 rng_;
  double t_ = 0.0;
  long steps_ = 0;
  double inv_mass_ = 0.0, inv_lateral_ = 0.0, inv_axial_ = 0.0;
  double runaway_speed_ = 0.0;
  double feed_line_x_ = 0.0;
  ColumnExtent column_extent_;
  bool skip_dry_ = true;
  long feeder_rows_ = 0;
  NearFeederClock feed_clock_;  // the near feeder's schedule (drift 0: not set)
  StepStats stats_;
};

}  // namespace wavetank::twin
