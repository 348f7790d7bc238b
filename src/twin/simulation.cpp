#include "twin/simulation.hpp"

// The Simulation's construction (the numerics derived from the scene), its floes' arrival
// (add_floe, the initial cover), the time step (step_with: the drift loop, then the two passes)
// and the diagnosis of a bad state, and the per-floe queries. Elsewhere: the passes,
// contact_pass.cpp (pairs) and floe_pass.cpp (forces on each floe, the state check); the floes'
// order and the threads' ownership, simulation_order.cpp; the checkpoint bytes,
// simulation_state.cpp; the feeder, feeder.cpp.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include <omp.h>

#include "core/error.hpp"
#include "twin/added_mass.hpp"
#include "twin/face_contact.hpp"
#include "twin/pose_jitter.hpp"
#include "twin/simulation_detail.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::twin {
namespace {

// Boundary samples per core: 16 puts one on every square corner and three along each edge,
// and keeps a disc's sample chord sag below 2 % of its radius before the exact refinement.
constexpr int kBoundarySamples = 16;
// Runaway: a floe faster than this many times the scene's reference speed (orbital speed plus
// the free-fall speed over one floe size) has been shot out by an instability.
constexpr double kRunawayFactor = 50.0;
// Bisection steps for the still-water draft: 2^-60 of the bracket is round-off.
constexpr int kDraftBisections = 60;
// Hydrodynamics every N steps: the longest hold, as the turn of the floe's hydrostatic heave
// over N dt. The linear extrapolation's error in the held restoring force is O((omega N dt)^2)
// of its oscillating part (0.06 at this bound) and its phase error, the damping it adds or
// removes, O((omega N dt)^3).
constexpr double kMaxHeldHydroTurnRad = 0.25;

}  // namespace

Simulation::Simulation(const Scene& scene)
    : scene_(scene),
      shape_(Shape::make(scene.floes.shape, scene.floes.size_m, scene.floes.thickness_m)),
      wave_(scene.wave, scene.domain.water_depth_m, scene.run.gravity_m_per_s2),
      broad_(1.0, 1.0, 1.0, false),
      rng_(scene.supply.seed) {
  derived_.mass = mass_properties(shape_, scene.floes.density_kg_m3);
  // The phase table over the domain and a margin (feeder rows start upwave of x_min; a floe
  // outside the table takes the library's cos / sin: the same phase to rounding).
  {
    const double pad = 0.5 * (scene.domain.barrier_x_m - scene.domain.x_min_m) + 10.0;
    wave_.tabulate_phase(scene.domain.x_min_m - pad, scene.domain.barrier_x_m + pad);
  }
  columns_ = footprint_columns(shape_, scene.hydro.quadrature);
  column_arrays_ = ColumnArrays(columns_);
  samples_ = core_boundary_samples(shape_, kBoundarySamples);
  const double m = derived_.mass.mass_kg;
  const double m_eff = 0.5 * m;
  derived_.damping_ratio = damping_ratio_from_restitution(scene.floes.restitution);
  const double zeta = derived_.damping_ratio;
  if (scene.floes.stiffness_n_per_m) {
    derived_.stiffness_n_per_m = *scene.floes.stiffness_n_per_m;
  } else {
    derived_.stiffness_n_per_m =
        stiffness_from_collision_time(scene.floes.collision_time_s.value_or(0.01), m_eff, zeta);
  }
  const double k = derived_.stiffness_n_per_m;
  derived_.collision_time_s =
      waves::kPi / (std::sqrt(k / m_eff) * std::sqrt(std::max(1e-12, 1 - zeta * zeta)));
  normal_.stiffness_n_per_m = k;
  normal_.damping_ratio = zeta;
  spawn_allowance_m_ = kOverlapCapFraction * shape_.thickness_m();
  tangential_.stiffness_n_per_m = scene.floes.tangential_stiffness_ratio * k;
  tangential_.damping_ratio = zeta;
  tangential_.friction = scene.floes.friction;
  drag_ = make_drag_model(scene, shape_, derived_.mass, columns_);
  added_mass_ = make_added_mass_model(scene.hydro);
  inv_mass_ = 1.0 / m;
  inv_lateral_ = 1.0 / derived_.mass.inertia_lateral_kg_m2;
  inv_axial_ = 1.0 / derived_.mass.inertia_axial_kg_m2;
  const auto& wp = wave_.wave().parameters();
  derived_.wave_number_rad_per_m = wp.wave_number_rad_per_m;
  derived_.omega_rad_per_s = wp.omega_rad_per_s;

  StabilityInputs si;
  si.contact_stiffness_n_per_m = k;
  si.contact_damping_ratio = zeta;
  si.mass_kg = m;
  si.inertia_lateral_kg_m2 = derived_.mass.inertia_lateral_kg_m2;
  si.inertia_axial_kg_m2 = derived_.mass.inertia_axial_kg_m2;
  si.bounding_radius_m = shape_.bounding_radius_m();
  if (face_in_force() == FaceInForce::kJoin) si.rocking_stiffness_factor = kJoinRockingFactor;
  if (scene.hydro.buoyancy) {
    si.hydrostatic_stiffness_n_per_m =
        scene.hydro.water_density_kg_m3 * scene.run.gravity_m_per_s2 * shape_.footprint_area_m2();
    si.hydro_damping_n_s_per_m = drag_.heave_damping_n_s_per_m;
  }
  derived_.limit = stability_limit(si);
  if (scene.run.dt_s) {
    // The YAML reader takes only positive steps; a scene built in code must too (a zero step
    // would never reach the end of the run).
    if (!(*scene.run.dt_s > 0.0) || !std::isfinite(*scene.run.dt_s)) {
      throw InputError(scene.source, "run.dt_s", "the step must be positive and finite");
    }
    if (*scene.run.dt_s > derived_.limit.dt_limit_s) {
      std::ostringstream msg;
      msg << "dt " << *scene.run.dt_s << " s exceeds the stability limit "
          << derived_.limit.dt_limit_s << " s (limited by " << derived_.limit.limited_by
          << "); use a smaller dt or 'auto'";
      throw InputError(scene.source, "run.dt_s", msg.str());
    }
    derived_.dt_s = *scene.run.dt_s;
  } else {
    derived_.dt_s = scene.run.dt_safety * derived_.limit.dt_limit_s;
  }
  hydro_every_ = scene.hydro.every_steps;
  if (hydro_every_ < 1) {
    throw InputError(scene.source, "hydrodynamics.every_steps", "must be 1 or more");
  }
  // The bound is the heave's: the drag is taken every step (on the held wet state), so a scene
  // without buoyancy holds no restoring force.
  if (hydro_every_ > 1 && scene.hydro.buoyancy) {
    const double omega = heave_omega_rad_per_s(si);
    const double turn = omega * hydro_every_ * derived_.dt_s;
    if (turn > kMaxHeldHydroTurnRad) {
      std::ostringstream msg;
      msg << hydro_every_ << " steps of " << derived_.dt_s << " s hold the loads over " << turn
          << " rad of the floes' heave (omega " << omega << " rad/s), more than "
          << kMaxHeldHydroTurnRad << ": at most "
          << std::max(1, static_cast<int>(kMaxHeldHydroTurnRad / (omega * derived_.dt_s)))
          << " at this step";
      throw InputError(scene.source, "hydrodynamics.every_steps", msg.str());
    }
  }
  // The dashpot's damping ratio is calibrated so that the integrator's binary collision at this
  // dt rebounds at e on average over the touch phase (integrator.hpp); the stability limit
  // above uses the analytic ratio (the calibrated one is smaller: a slightly safer limit).
  derived_.integrator_damping_ratio =
      calibrated_damping_ratio(scene.floes.restitution, k, m_eff, derived_.dt_s);
  normal_.damping_ratio = derived_.integrator_damping_ratio;
  const double reach = 2.0 * shape_.bounding_radius_m();
  const double skin = detail::kSkinFraction * reach;
  const bool periodic = scene.domain.sides == SideBoundary::kPeriodic;
  if (periodic && scene.domain.width_m < 2.0 * (reach + skin)) {
    std::ostringstream msg;
    msg << "a periodic width must be at least " << 2.0 * (reach + skin)
        << " m (two neighbour-search ranges of this floe size)";
    throw InputError(scene.source, "domain.width_m", msg.str());
  }
  broad_ = BroadPhase(reach, skin, scene.domain.width_m, periodic);
  const double a = scene.wave.amplitude_m;
  runaway_speed_ = kRunawayFactor * (a * wp.omega_rad_per_s * 2.0 +
                                     std::sqrt(scene.run.gravity_m_per_s2 * scene.floes.size_m));

  // Still-water floating height of a lone level floe (bisection on the column model).
  if (scene.hydro.buoyancy) {
    WaveSpec calm = scene.wave;
    calm.amplitude_m = 0.0;
    const WaveField still(calm, scene.domain.water_depth_m, scene.run.gravity_m_per_s2);
    const double rho = scene.hydro.water_density_kg_m3;
    double lo = -2.0 * shape_.margin_m, hi = 2.0 * shape_.margin_m;  // centre heights
    for (int it = 0; it < kDraftBisections; ++it) {
      const double mid = 0.5 * (lo + hi);
      Pose p;
      p.x = Eigen::Vector3d(0, 0, mid);
      const double v = wet_state(shape_, column_arrays_, p, still, 0.0).volume_m3;
      (rho * v > m ? lo : hi) = mid;
    }
    derived_.equilibrium_draft_m = shape_.margin_m - 0.5 * (lo + hi);
  } else {
    derived_.equilibrium_draft_m = 0.0;
  }
  column_extent_ = column_extent(columns_);
  feed_line_x_ = scene.supply.feeder_follow == FeederFollow::kPile ? near_feeder_line0_m(scene)
                                                                   : scene.supply.feeder_x_m;
}

void Simulation::start_clock(double t_s) {
  if (steps_ != 0) throw InputError(scene_.source, "run", "the clock is set before the first step");
  t_ = t_s;
}

Pose Simulation::pose(std::size_t i) const {
  Pose p;
  p.x = floes_.x[i];
  p.r = floes_.q[i].toRotationMatrix();
  return p;
}

void Simulation::add_floe(const Eigen::Vector3d& x, const Eigen::Vector3d& v,
                          const Eigen::Quaterniond& q, bool fixed) {
  floes_.x.push_back(x);
  floes_.v.push_back(fixed ? Eigen::Vector3d::Zero() : v);
  floes_.l.push_back(Eigen::Vector3d::Zero());
  floes_.q.push_back(q.normalized());
  floes_.f.push_back(Eigen::Vector3d::Zero());
  floes_.tau.push_back(Eigen::Vector3d::Zero());
  floes_.fixed.push_back(fixed ? 1 : 0);
  floes_.has_floe_below.push_back(0);
  floes_.in_contact.push_back(0);
  floes_.wall_spawned.push_back(0);
  floes_.id.push_back(static_cast<std::uint32_t>(floes_.id.size()));
  f_prev_.push_back(Eigen::Vector3d::Zero());
  tau_prev_.push_back(Eigen::Vector3d::Zero());
  if (added_mass_.any()) inv_m_.push_back(Eigen::Vector3d::Constant(inv_mass_));
  if (hydro_every_ > 1) {
    held_.push_back({});
    if (added_mass_.any()) held_inv_m_.push_back(Eigen::Vector3d::Constant(inv_mass_));
  }
}

void Simulation::refresh_rotations() {
  const std::size_t n = floes_.size();
  poses_.resize(n);
  omega_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    poses_[i].x = floes_.x[i];
    poses_[i].r = floes_.q[i].toRotationMatrix();
    omega_[i] = angular_velocity(poses_[i].r, floes_.l[i], inv_lateral_, inv_axial_);
  }
}

void Simulation::compute_forces() {
  cert_rebuild_ = -1;  // the state may have been set from outside: no certificate survives
  refresh_rotations();
  // Held hydrodynamic loads belong to the old state: every floe's are taken again.
  for (HeldHydro& held : held_) held.step = kNoQuadrature;
  contact_pass(broad_.needs_rebuild(floes_.x));
  floe_pass<false, false>();
  fresh_id_from_ = static_cast<std::uint32_t>(floes_.size());  // each floe had its first pass
}

void Simulation::update_added_mass() {
  const double m = derived_.mass.mass_kg;
  inv_m_.assign(floes_.size(), Eigen::Vector3d::Constant(inv_mass_));
  const WaveInstant now = wave_.instant(t_);  // the ramp and the time phase once for all floes
  for (std::size_t i = 0; i < floes_.size(); ++i) {
    if (floes_.fixed[i]) continue;
    const WetState wet = wet_state(shape_, column_arrays_, pose(i), wave_, now);
    if (wet.volume_m3 <= 0.0) continue;
    inv_m_[i] = inverse_effective_mass(m, added_mass_kg(added_mass_, wet));
  }
}

void Simulation::step() {
  if (added_mass_.any()) {
    step_with<true>();
  } else {
    step_with<false>();
  }
}

template <bool kAddedMass>
void Simulation::step_with() {
  const double dt = derived_.dt_s;
  const long n = static_cast<long>(floes_.size());
  // Half kick, drift, and a velocity prediction (v + dt a) for the velocity-dependent forces.
  std::vector<Eigen::Vector3d>& vh = f_prev_;  // reused storage: half-step velocity
  std::vector<Eigen::Vector3d>& lh = tau_prev_;
  poses_.resize(floes_.size());
  omega_.resize(floes_.size());
  update_ownership(owner_count(n), false);
  const int owners = static_cast<int>(floe_bounds_.size()) - 1;
  // The spin sums of the certificates (fed floes start at 0: they are in no pair until the
  // rebuild their arrival forces, so no certificate of theirs predates their sum). Every
  // kCertifyRestartSteps steps the contact pass drops the certificates and restarts the sums
  // (at the sorts' steps above the parallel threshold, where the sort drops them anyway).
  const bool certify = certificates_;
  if (certify) spin_.resize(floes_.size(), 0.0);
  if (steps_ % detail::kCertifyRestartSteps == 0) cert_rebuild_ = -1;
  // The core's farthest point from the centre (the gap is the cores' distance less the reach,
  // so only core points count; the subtraction's ulp is within the certificates' eps).
  const double core_radius = shape_.bounding_radius_m() - shape_.margin_m;
  // The floe ranges of the last force pass (fed floes, appended, go to the last owner).
#pragma omp parallel for schedule(static, 1) num_threads(owners) if (owners > 1)
  for (int o = 0; o < owners; ++o) {
    const double t0 = owners > 1 ? omp_get_wtime() : 0.0;
    const long begin = floe_bounds_[o], end = o + 1 == owners ? n : floe_bounds_[o + 1];
    // Three sweeps over the range, each floe's operations as in one: a floe's drift is a long
    // chain of dependent square roots and divisions (the turn's norm, axis and normalisation),
    // and in one loop the out-of-order core cannot overlap the next floe's chain with it; in
    // short sweeps it overlaps many (the same bits; ~1.6x on the drift alone). omega_ holds
    // the half-step angular velocity between the first two.
    for (long i = begin; i < end; ++i) {
      if (floes_.fixed[i]) {
        vh[i].setZero();
        lh[i].setZero();
      } else {
        vh[i] = floes_.v[i] + half_kick<kAddedMass>(i, dt);
        lh[i] = floes_.l[i] + 0.5 * dt * floes_.tau[i];
        const Eigen::Matrix3d r = floes_.q[i].toRotationMatrix();
        floes_.x[i] += dt * vh[i];
        omega_[i] = angular_velocity(r, lh[i], inv_lateral_, inv_axial_);
      }
    }
    for (long i = begin; i < end; ++i) {
      if (floes_.fixed[i]) continue;
      const Eigen::Quaterniond q_old = floes_.q[i];
      floes_.q[i] = rotate(q_old, omega_[i], dt);
      if (certify) spin_[i] += rotation_chord_m(floes_.q[i], q_old, core_radius);
    }
    for (long i = begin; i < end; ++i) {
      if (!floes_.fixed[i]) {
        floes_.v[i] = vh[i] + half_kick<kAddedMass>(i, dt);
        floes_.l[i] = lh[i] + 0.5 * dt * floes_.tau[i];
        if (scene_.domain.sides == SideBoundary::kPeriodic) {
          const double w = scene_.domain.width_m;
          floes_.x[i].y() -= w * std::floor(floes_.x[i].y() / w);
        }
      }
      poses_[i].x = floes_.x[i];
      poses_[i].r = floes_.q[i].toRotationMatrix();
      omega_[i] = angular_velocity(poses_[i].r, floes_.l[i], inv_lateral_, inv_axial_);
    }
    if (owners > 1) owner_s_[o] += omp_get_wtime() - t0;
  }
  t_ += dt;
  // At a step count (not at a rebuild): a resumed run sorts at the same steps as the whole run.
  const bool sort_now = n > detail::kMinParallelItems && steps_ % sort_every_ == 0;
  if (sort_now) sort_floes();
  contact_pass(sort_now || broad_.needs_rebuild(floes_.x));
  // Forces, the second half kick and the state check in one pass over the floes.
  const long first_bad = floe_pass<true, kAddedMass>();
  fresh_id_from_ = static_cast<std::uint32_t>(n);  // each floe had its first pass
  account_owners();
  ++steps_;
  if (first_bad < n) throw_bad_state(first_bad);
}

void Simulation::throw_bad_state(long i) const {
  const double speed = floes_.v[i].norm();
  const bool bad = !std::isfinite(speed) || !floes_.x[i].allFinite();
  std::ostringstream state;
  state << "floe " << floes_.id[i] << " at t = " << t_ << " s (step " << steps_ << "), x = ("
        << floes_.x[i].x() << ", " << floes_.x[i].y() << ", " << floes_.x[i].z() << ") m, speed "
        << speed << " m/s, dt " << derived_.dt_s << " s, "
        << (floes_.in_contact[i] ? "in contact" : "not in contact");
  const std::string cause = bad ? "non-finite floe state" : "runaway speed (energy blow-up)";
  const std::string likely = floes_.in_contact[i]
                                 ? ": contact forces; the time step is too large for the stiffness"
                                 : ": hydrodynamic forces";
  throw NumericalError(cause + likely, state.str());
}

double Simulation::kinetic_energy_j() const {
  double e = 0.0;
  for (std::size_t i = 0; i < floes_.size(); ++i) {
    if (floes_.fixed[i]) continue;
    const Eigen::Matrix3d r = floes_.q[i].toRotationMatrix();
    const Eigen::Vector3d w = angular_velocity(r, floes_.l[i], inv_lateral_, inv_axial_);
    e += 0.5 * derived_.mass.mass_kg * floes_.v[i].squaredNorm() + 0.5 * w.dot(floes_.l[i]);
  }
  return e;
}

bool Simulation::vertical_extent(std::size_t i, double x, double y, double& bottom,
                                 double& top) const {
  Eigen::Vector3d c = floes_.x[i];
  if (scene_.domain.sides == SideBoundary::kPeriodic) {
    const double w = scene_.domain.width_m;
    c.y() = y + (c.y() - y) - w * std::round((c.y() - y) / w);
  }
  const double rb = shape_.bounding_radius_m();
  if (std::fabs(c.x() - x) > rb || std::fabs(c.y() - y) > rb) return false;
  if (shape_.kind == ShapeKind::kSphere) {
    const double d2 = (c.x() - x) * (c.x() - x) + (c.y() - y) * (c.y() - y);
    const double r2 = shape_.margin_m * shape_.margin_m;
    if (d2 > r2) return false;
    const double h = std::sqrt(r2 - d2);
    bottom = c.z() - h;
    top = c.z() + h;
    return true;
  }
  const Eigen::Matrix3d r = floes_.q[i].toRotationMatrix();
  const Eigen::Vector3d n = r.col(2);
  if (std::fabs(n.z()) < 0.2) {  // on edge: use the bounding box
    bottom = c.z() - rb * std::sqrt(1 - n.z() * n.z()) - shape_.margin_m;
    top = c.z() + rb * std::sqrt(1 - n.z() * n.z()) + shape_.margin_m;
    return true;
  }
  // The vertical line meets the core plane at z_p; the solid spans +- r / |n_z| about it.
  const double zp = c.z() - (n.x() * (x - c.x()) + n.y() * (y - c.y())) / n.z();
  const Eigen::Vector3d local = r.transpose() * (Eigen::Vector3d(x, y, zp) - c);
  const Eigen::Vector3d on = closest_on_core(shape_, local);
  const double off = std::hypot(local.x() - on.x(), local.y() - on.y());
  if (off > shape_.margin_m) return false;
  const double half = std::sqrt(shape_.margin_m * shape_.margin_m - off * off) / std::fabs(n.z());
  bottom = zp - half;
  top = zp + half;
  return true;
}

void Simulation::place_initial_cover() {
  const SupplySpec& s = scene_.supply;
  for (const PlacedFloe& p : s.placed) {
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(Eigen::AngleAxisd(p.yaw_rad, Eigen::Vector3d::UnitZ())) *
        Eigen::Quaterniond(Eigen::AngleAxisd(p.tilt_rad, Eigen::Vector3d::UnitY()));
    add_floe({p.x_m, p.y_m, p.z_m}, {p.vx_m_per_s, p.vy_m_per_s, p.vz_m_per_s}, q, p.fixed);
  }
  if (s.initial_concentration <= 0.0) return;
  const double size = scene_.floes.size_m;
  const double spacing = size / std::sqrt(s.initial_concentration);
  const double width = scene_.domain.width_m;
  const int across = std::max(1, static_cast<int>(std::floor(width / spacing)));
  const double dy = width / across;
  const int rows =
      std::max(1, static_cast<int>(std::floor((s.initial_x_to_m - s.initial_x_from_m) / spacing)));
  std::uniform_real_distribution<double> jitter(-s.position_jitter, s.position_jitter);
  const double z0 = shape_.margin_m - derived_.equilibrium_draft_m;
  for (int layer = 0; layer < s.initial_layers; ++layer) {
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < across; ++c) {
        const double x = s.initial_x_from_m + (r + 0.5) * spacing + jitter(rng_) * (spacing - size);
        const double y = (c + 0.5) * dy + jitter(rng_) * std::max(0.0, dy - size);
        const double z = z0 + layer * shape_.thickness_m() * (1.0 + 1e-3);
        const PoseJitter p = draw_pose_jitter(s, rng_);  // none drawn without the keys
        add_floe({x, y, z + p.heave_m}, Eigen::Vector3d::Zero(), p.tilt);
      }
    }
  }
}

}  // namespace wavetank::twin
