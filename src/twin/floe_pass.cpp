#include "twin/simulation.hpp"

// Simulation::floe_pass: one loop over the floes summing each one's forces (weight,
// hydrodynamics, its touching pairs' forces from contact_pass.cpp, the walls), with the second
// half kick and the state check when called from the step.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <omp.h>

#include "twin/added_mass.hpp"
#include "twin/simulation_detail.hpp"

namespace wavetank::twin {
namespace {

// Regularisation speed of wall friction (Coulomb with a viscous core below it).
constexpr double kWallSlipSpeedM = 1e-4;

}  // namespace

Eigen::Vector3d Simulation::core_support(std::size_t i, const Eigen::Vector3d& dir) const {
  const Eigen::Vector3d& x = floes_.x[i];
  if (shape_.kind == ShapeKind::kSphere) return x;
  const Eigen::Matrix3d& r = poses_[i].r;
  if (shape_.kind == ShapeKind::kDisc) {
    const Eigen::Vector3d n = r.col(2);
    const Eigen::Vector3d d = dir - dir.dot(n) * n;
    const double len = d.norm();
    return len > 1e-12 ? Eigen::Vector3d(x + shape_.core_half_m * d / len) : x;
  }
  const double a = shape_.core_half_m;
  const double s1 = dir.dot(r.col(0)) >= 0 ? a : -a;
  const double s2 = dir.dot(r.col(1)) >= 0 ? a : -a;
  return x + s1 * r.col(0) + s2 * r.col(1);
}

bool Simulation::state_ok(long i) const {
  const double speed = floes_.v[i].norm();
  return std::isfinite(speed) && floes_.x[i].allFinite() && speed <= runaway_speed_;
}

template <bool kKick, bool kAddedMass>
long Simulation::floe_pass() {
  const long n = static_cast<long>(floes_.size());
  const double weight = derived_.mass.mass_kg * scene_.run.gravity_m_per_s2;
  // Hydrodynamics.
  const HydroSpec& h = scene_.hydro;
  const bool added = added_mass_.any();
  const bool hydro = h.buoyancy || h.froude_krylov || drag_.any() || added;
  const double rho = h.water_density_kg_m3, g = scene_.run.gravity_m_per_s2;
  const double m = derived_.mass.mass_kg;
  const bool drag = drag_.any();
  const bool bottom_only = h.drag_on == DragOn::kBottomLayer;
  const double k_omega = derived_.wave_number_rad_per_m * derived_.omega_rad_per_s;
  const ColumnExtent* extent = skip_dry_ ? &column_extent_ : nullptr;
  const WaveInstant wave_now = wave_.instant(t_);  // the ramp once for all floes
  // Contacts: the forces of the touching pairs, gathered per floe in pair order (contact_pass's
  // CSR lists of the touching pairs).
  // Walls.
  const DomainSpec& dom = scene_.domain;
  const double r = shape_.margin_m;
  const double k = normal_.stiffness_n_per_m;
  const double c = 2.0 * normal_.damping_ratio * std::sqrt(k * derived_.mass.mass_kg);
  const double mu = dom.wall_friction;
  const bool walls = dom.sides == SideBoundary::kWalls;
  struct Plane {
    Eigen::Vector3d outward;  // direction out of the domain
    double position;          // plane: outward . x = position
  };
  Plane planes[4] = {{Eigen::Vector3d::UnitX(), dom.barrier_x_m},
                     {-Eigen::Vector3d::UnitX(), -dom.x_min_m},
                     {Eigen::Vector3d::UnitY(), dom.width_m},
                     {-Eigen::Vector3d::UnitY(), 0.0}};
  const int count = walls ? 4 : 2;
  const double dt = derived_.dt_s;
  // Dry (and fixed) floes keep the dry mass; the hydro part sets the wet ones' effective mass.
  if (added) inv_m_.resize(floes_.size());
  barrier_fx_.resize(floes_.size());

  // The pressure loads on wet free floe i (buoyancy / Froude-Krylov, the added mass's water
  // force; the floe's part of the added mass in its effective mass), added to f and tau.
  auto pressure_floe = [&](long i, const Pose& p, const WetState& wet, Eigen::Vector3d& f,
                           Eigen::Vector3d& tau) {
    if (h.buoyancy || h.froude_krylov) {
      HydroLoad b = buoyancy_load(wet, p, rho, g, h.froude_krylov);
      if (!h.buoyancy) {  // Froude-Krylov alone: drop the hydrostatic part
        const Eigen::Vector3d hydrostatic(0, 0, rho * wet.volume_m3 * g);
        b.force -= hydrostatic;
        b.torque -= (wet.centre - p.x).cross(hydrostatic);
      }
      f += b.force;
      tau += b.torque;
    }
    if (added) {  // the water-acceleration part here, the floe's in the effective mass
      const Eigen::Vector3d m_a = added_mass_kg(added_mass_, wet);
      const Eigen::Vector3d f_a = added_mass_water_force(m_a, wet);
      f += f_a;
      tau += (wet.centre - p.x).cross(f_a);
      inv_m_[i] = inverse_effective_mass(m, m_a);
    }
  };
  // Does free floe i feel the drag (on if any drag term is, and then on the bottom layer only
  // when the scene says so)?
  auto feels_drag = [&](long i) { return drag && !(bottom_only && floes_.has_floe_below[i]); };
  // The drag on wet free floe i at its velocity now, added to f and tau.
  auto drag_floe = [&](long i, const Pose& p, const WetState& wet, Eigen::Vector3d& f,
                       Eigen::Vector3d& tau) {
    if (feels_drag(i)) {
      const HydroLoad d = drag_load(drag_, wet, p, floes_.v[i], omega_[i], k_omega);
      f += d.force;
      tau += d.torque;
    }
  };
  // Buoyancy / Froude-Krylov, added mass and drag on free floe i, added to f and tau; false
  // when it is dry.
  auto hydro_floe = [&](long i, Eigen::Vector3d& f, Eigen::Vector3d& tau) {
    const Pose& p = cached_pose(i);
    const WetState wet = wet_state(shape_, column_arrays_, p, wave_, wave_now, extent);
    if (wet.volume_m3 <= 0.0) return false;  // out of the water: no buoyancy, no drag
    pressure_floe(i, p, wet, f, tau);
    drag_floe(i, p, wet, f, tau);
    return true;
  };
  // Hydrodynamics every N steps: the quadrature on the grid of step counts k N (and for a floe
  // with nothing held); in between, the held pressure load extrapolated linearly off the last
  // two quadratures. The drag is not held: it is taken every step at the floe's velocity and
  // the water's then (at the held centre of buoyancy, by the local expansion of the wave about
  // the floe: no library call), on the last quadrature's wet volume and area. False when the
  // floe was dry at its last quadrature.
  // The pass is for the state after step `pass_step`.
  const int every = hydro_every_;
  const long pass_step = kKick ? steps_ + 1 : steps_;
  const long since_grid = pass_step % every;
  auto held_floe = [&](long i) {
    HeldHydro& held = held_[i];
    const Pose& p = cached_pose(i);
    if (since_grid == 0 || held.step == kNoQuadrature) {
      Eigen::Vector3d f = Eigen::Vector3d::Zero(), tau = Eigen::Vector3d::Zero();
      const WetState wet = wet_state(shape_, column_arrays_, p, wave_, wave_now, extent);
      const bool is_wet = wet.volume_m3 > 0.0;
      if (is_wet) pressure_floe(i, p, wet, f, tau);
      // The slope only between two wet quadratures: a floe entering or leaving the water holds
      // its load (no extrapolation across the change).
      const long apart = pass_step - held.step;
      const bool slope = held.step != kNoQuadrature && is_wet && held.volume_m3 > 0.0 && apart > 0;
      const double per_step = slope ? 1.0 / static_cast<double>(apart) : 0.0;
      held.df = slope ? Eigen::Vector3d((f - held.f) * per_step) : Eigen::Vector3d::Zero();
      held.dtau = slope ? Eigen::Vector3d((tau - held.tau) * per_step) : Eigen::Vector3d::Zero();
      held.f = f;
      held.tau = tau;
      held.step = pass_step;
      held.volume_m3 = wet.volume_m3;
      held.wetted_area_m2 = wet.wetted_area_m2;
      held.centre_offset_m = wet.centre - p.x;
      if (added) held_inv_m_[i] = inv_m_[i];
      if (!is_wet) return false;
      floes_.f[i] += f;
      floes_.tau[i] += tau;
      drag_floe(i, p, wet, floes_.f[i], floes_.tau[i]);
      return true;
    }
    if (added) inv_m_[i] = held_inv_m_[i];
    if (held.volume_m3 <= 0.0) return false;
    const double j = static_cast<double>(pass_step - held.step);
    floes_.f[i] += held.f + j * held.df;
    floes_.tau[i] += held.tau + j * held.dtau;
    if (!feels_drag(i)) return true;  // the water below is the drag's alone
    WetState wet;
    wet.volume_m3 = held.volume_m3;
    wet.wetted_area_m2 = held.wetted_area_m2;
    wet.centre = p.x + held.centre_offset_m;
    const LocalSurface surface = wave_.local(p.x.x(), wave_now, shape_.bounding_radius_m());
    wet.water = wave_.kinematics_near(surface, wet.centre.x(), wet.centre.z(), wave_now);
    drag_floe(i, p, wet, floes_.f[i], floes_.tau[i]);
    return true;
  };
  // The forces of floe i's touching pairs, and its stacking and contact flags.
  auto gather_floe = [&](long i) {
    unsigned char below = 0;
    const std::uint32_t s_begin = touch_offsets_[i], s_end = touch_offsets_[i + 1];
    for (std::uint32_t s = s_begin; s < s_end; ++s) {
      const std::uint32_t p = touch_members_[s] >> 1;
      if ((touch_members_[s] & 1u) == 0) {  // floe i is the pair's i
        floes_.f[i] -= pair_force_[p];
        floes_.tau[i] += pair_torque_i_[p];
        below |= pair_below_[p] == 2;
      } else {
        floes_.f[i] += pair_force_[p];
        floes_.tau[i] += pair_torque_j_[p];
        below |= pair_below_[p] == 1;
      }
    }
    floes_.has_floe_below[i] = below;
    floes_.in_contact[i] = s_end > s_begin ? 1 : 0;
  };
  // The end walls (and the side walls) on free floe i. A floe whose bounding sphere (padded
  // by far more than the support's round-off) stays inside a wall's plane cannot touch it:
  // no support point is computed (the usual case; the same force, zero, either way).
  const double wall_reach = shape_.bounding_radius_m() * (1.0 + 1e-9) + 1e-9;
  const double spawn_allowance = spawn_allowance_m_;
  // Returns the deepest overlap it felt in full (0: none).
  auto wall_floe = [&](long i) {
    // As for pairs: the whole overlap, but a floe placed into a wall beyond the allowance feels
    // the allowance until it is first within it at every wall.
    const bool fresh = floes_.id[i] >= fresh_id_from_;
    bool spawned = floes_.wall_spawned[i] != 0, deep = false;
    double deepest = 0.0;
    for (int w = 0; w < count; ++w) {
      const Plane& pl = planes[w];
      if (pl.outward.dot(floes_.x[i]) + wall_reach <= pl.position) continue;
      const Eigen::Vector3d s = core_support(i, pl.outward);
      const double overlap = pl.outward.dot(s) + r - pl.position;
      if (overlap <= 0.0) continue;
      const Eigen::Vector3d point = s + (r - 0.5 * overlap) * pl.outward;
      const Eigen::Vector3d vp = floes_.v[i] + omega_[i].cross(point - floes_.x[i]);
      const double approach = vp.dot(pl.outward);
      double felt = overlap;
      if (overlap > spawn_allowance) {
        deep = true;
        spawned = spawned || fresh;
        if (spawned) felt = spawn_allowance;
      }
      if (felt == overlap) deepest = std::max(deepest, overlap);
      const double f_n = k * felt + c * approach;
      Eigen::Vector3d force = -f_n * pl.outward;
      if (mu > 0.0) {
        const Eigen::Vector3d vt = vp - approach * pl.outward;
        force -= mu * std::fabs(f_n) * vt / std::max(vt.norm(), kWallSlipSpeedM);
      }
      floes_.f[i] += force;
      floes_.tau[i] += (point - floes_.x[i]).cross(force);
      if (w == 0) barrier_fx_[i] = -force.x();  // Newton's third law: the floe pushes back
    }
    const unsigned char now = spawned && deep ? 1 : 0;
    if (floes_.wall_spawned[i] != now) floes_.wall_spawned[i] = now;
    return deepest;
  };

  long dry = 0;
  long first_bad = n;
  double wall_overlap = 0.0;
  update_ownership(owner_count(n), false);
  const int owners = static_cast<int>(floe_bounds_.size()) - 1;
#pragma omp parallel for schedule(static, 1) num_threads(owners) reduction(+ : dry) reduction(min : first_bad) reduction(max : wall_overlap) if (owners > 1)
  for (int o = 0; o < owners; ++o) {
    const double t0 = owners > 1 ? omp_get_wtime() : 0.0;
    for (long i = floe_bounds_[o], end = o + 1 == owners ? n : floe_bounds_[o + 1]; i < end; ++i) {
      const bool fixed = floes_.fixed[i] != 0;
      floes_.f[i] = fixed ? Eigen::Vector3d::Zero()
                          : Eigen::Vector3d(Eigen::Vector3d(0, 0, -weight) + body_force_);
      floes_.tau[i].setZero();
      barrier_fx_[i] = 0.0;
      if (added) inv_m_[i] = Eigen::Vector3d::Constant(inv_mass_);
      // Hydrodynamics first: the drag's bottom-layer test reads the last pass's stacking flag.
      if (hydro && !fixed) {
        const bool wet = every == 1 ? hydro_floe(i, floes_.f[i], floes_.tau[i]) : held_floe(i);
        if (!wet) ++dry;
      }
      gather_floe(i);
      if (!fixed) wall_overlap = std::max(wall_overlap, wall_floe(i));
      if constexpr (kKick) {
        if (!fixed) {
          floes_.v[i] = f_prev_[i] + half_kick<kAddedMass>(i, dt);
          floes_.l[i] = tau_prev_[i] + 0.5 * dt * floes_.tau[i];
        }
        if (!state_ok(i)) first_bad = std::min(first_bad, i);
      }
    }
    if (owners > 1) owner_s_[o] += omp_get_wtime() - t0;
  }
  if (hydro) stats_.dry_floes = dry;
  stats_.max_wall_overlap_m = wall_overlap;
  // Summed in floe order: the same at every thread count.
  double barrier = 0.0;
  for (long i = 0; i < n; ++i) barrier += barrier_fx_[i];
  stats_.barrier_force_n = barrier;
  return first_bad;
}

// compute_forces() (no kick) and step_with<kAddedMass>() (simulation.cpp).
template long Simulation::floe_pass<false, false>();
template long Simulation::floe_pass<true, false>();
template long Simulation::floe_pass<true, true>();

}  // namespace wavetank::twin
