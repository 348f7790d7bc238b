#pragma once
// Single-floe experiments shared by the twin's tests: a block in a long wave compared with the
// surface, and the heave period from upward zero crossings.

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

#include "scene_helpers.hpp"
#include "twin/simulation.hpp"

namespace wavetank::twin::testing {

/// A 5 cm block in a long deep-water wave: A = 0.1 m at 0.2 Hz (lambda = 39 m, kD = 0.008),
/// a 2-period ramp, in a strip long enough never to reach a wall.
inline Scene long_wave_block() {
  Scene s = basin(ShapeKind::kSquare, 0.05, 0.006);
  s.domain.x_min_m = -100;
  s.domain.barrier_x_m = 100;
  s.domain.water_depth_m = waves::kDeepWater;
  s.wave.amplitude_m = 0.1;
  s.wave.frequency_hz = 0.2;
  s.wave.ramp_periods = 2.0;
  s.hydro.quadrature = 2;
  return s;
}

struct SurfaceFollowing {
  double max_error_m = 0.0;             // largest |heave - surface elevation at the floe|
  double max_eta_m = 0.0;               // largest |surface elevation at the floe|
  double max_heave_m = 0.0;             // largest |z - z_eq|
  double x_min_m = 0.0, x_max_m = 0.0;  // horizontal excursion
};

/// A lone level floe starting at rest at (x0, 0, z_eq), run to `t_end_s`; its heave is compared
/// with the surface from `t_from_s` on (after the ramp).
inline SurfaceFollowing follow_surface(const Scene& s, double x0_m, double t_from_s,
                                       double t_end_s) {
  Simulation sim(s);
  const double z_eq = sim.shape().margin_m - sim.derived().equilibrium_draft_m;
  sim.add_floe({x0_m, 0, z_eq}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  sim.compute_forces();
  SurfaceFollowing out;
  out.x_min_m = out.x_max_m = x0_m;
  while (sim.time_s() < t_end_s) {
    sim.step();
    if (sim.time_s() < t_from_s) continue;
    const auto& x = sim.floes().x[0];
    const double eta = sim.wave().elevation(x.x(), sim.time_s());
    out.max_error_m = std::max(out.max_error_m, std::fabs(x.z() - z_eq - eta));
    out.max_eta_m = std::max(out.max_eta_m, std::fabs(eta));
    out.max_heave_m = std::max(out.max_heave_m, std::fabs(x.z() - z_eq));
    out.x_min_m = std::min(out.x_min_m, x.x());
    out.x_max_m = std::max(out.x_max_m, x.x());
  }
  return out;
}

/// Upward zero crossings of floe 0's z (linear interpolation within the step) until t_end.
inline std::vector<double> heave_up_crossings(Simulation& sim, double t_end_s) {
  std::vector<double> up;
  double previous = sim.floes().x[0].z();
  while (sim.time_s() < t_end_s) {
    const double t0 = sim.time_s();
    sim.step();
    const double z = sim.floes().x[0].z();
    if (previous < 0 && z >= 0)
      up.push_back(t0 + sim.derived().dt_s * (-previous) / (z - previous));
    previous = z;
  }
  return up;
}

/// Total footprint area of the quadrature columns (the waterplane of a level floe).
inline double column_area_m2(const Simulation& sim, int quadrature) {
  double area = 0;
  for (const Column& c : footprint_columns(sim.shape(), quadrature)) area += c.area_m2;
  return area;
}

/// Undamped heave: a 0.5 m square at density 500 (the waterline on the mid-plane, where every
/// column crosses it), all dissipation off, no contact limit in the way, a fixed dt.
inline Scene mid_plane_heave(double dt_s) {
  Scene s = basin(ShapeKind::kSquare, 0.5, 0.1, 500.0);
  inviscid(s);
  s.floes.collision_time_s.reset();
  s.floes.stiffness_n_per_m = 1.0;  // no contacts here: keep the contact limit out of the way
  s.run.dt_s = dt_s;
  return s;
}

/// Steps `sim` to t_end and returns the largest |energy() - energy at start| / energy at start.
template <class Energy>
double worst_relative_drift(Simulation& sim, double t_end_s, Energy energy) {
  const double e0 = energy();
  double worst = 0;
  while (sim.time_s() < t_end_s) {
    sim.step();
    worst = std::max(worst, std::fabs(energy() - e0));
  }
  return worst / e0;
}

/// A field plate (1 m x 0.167 m, Table 4's stiffness, restitution 1: no dashpot) in air, its
/// weight cancelled, starting at `offset_m` from a fixed flat one (0.7 m above it) with
/// `velocity_m_per_s` towards it; run for 1 s, by when it has left for good. Returns the kinetic
/// energy after over before (-1 if still touching), and the steps with crossed cores (overlap
/// beyond the thickness).
struct Landing {
  Eigen::Vector3d offset_m{0.1, 0.0, 0.7};
  Eigen::Vector3d velocity_m_per_s{0.0, 0.0, -1.0};
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double friction = 0.0;
};
struct DropEnergy {
  double ratio = 0.0;
  int crossed_steps = 0;
  long crossed_contacts = 0;  // the contact passes' own count (StepStats::crossed_contacts)
};
inline DropEnergy landing_energy(ShapeKind kind, const Landing& landing, double dt_s,
                                 FaceLaw face = FaceLaw::kCentroid) {
  constexpr double kThick = 0.167;
  Scene s = basin(kind, 1.0, kThick);
  dry(s);
  s.contact.face = face;
  s.floes.collision_time_s.reset();
  s.floes.stiffness_n_per_m = 1.67e5;
  s.floes.restitution = 1.0;
  s.floes.friction = landing.friction;
  if (dt_s > 0.0) s.run.dt_s = dt_s;
  Simulation sim(s);
  sim.add_floe({0, 0, 0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), true);
  sim.add_floe(landing.offset_m, landing.velocity_m_per_s, landing.orientation);
  sim.set_body_force_n({0, 0, sim.derived().mass.mass_kg * 9.81});  // weight cancelled
  sim.compute_forces();
  const double before = sim.kinetic_energy_j();
  DropEnergy out;
  while (sim.time_s() < 1.0) {
    sim.step();
    out.crossed_steps += sim.last_stats().max_overlap_m > kThick;
    out.crossed_contacts += sim.last_stats().crossed_contacts;
  }
  out.ratio = sim.last_stats().contacts > 0 ? -1.0 : sim.kinetic_energy_j() / before;
  return out;
}

/// A plate driven through another (docs/twin.md "Crossed cores"): the landing above, tilted by
/// `tilt_deg` about x, 0.1 m off centre, straight down at `speed_m_per_s`, no friction.
inline DropEnergy drop_energy(ShapeKind kind, double tilt_deg, double speed_m_per_s, double dt_s,
                              FaceLaw face = FaceLaw::kCentroid) {
  Landing landing;
  landing.velocity_m_per_s = {0.0, 0.0, -speed_m_per_s};
  landing.orientation = Eigen::Quaterniond(
      Eigen::AngleAxisd(tilt_deg * 3.14159265358979323846 / 180.0, Eigen::Vector3d::UnitX()));
  return landing_energy(kind, landing, dt_s, face);
}

/// A 5 cm floe resting off-centre (its centre over the base's edge region, 1.5 cm off) on a
/// fixed one of the same shape, in air, friction 0.5, for 1 s: the contact's force point must
/// come under the floe's centre, so it neither tips nor slides. Returns its axis' z component
/// and its x.
struct Resting {
  double axis_z = 0.0, x_m = 0.0;
};
inline Resting rest_off_centre(ShapeKind shape, FaceLaw face = FaceLaw::kCentroid) {
  Scene s = basin(shape, 0.05, 0.006);
  dry(s);
  s.contact.face = face;
  s.floes.friction = 0.5;
  s.floes.collision_time_s.reset();
  s.floes.stiffness_n_per_m = 1.0e4;
  Simulation sim(s);
  sim.add_floe({0, 0, 0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), true);
  sim.add_floe({0.015, 0.0, 0.006}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  sim.compute_forces();
  while (sim.time_s() < 1.0) sim.step();
  return {sim.floes().q[1].toRotationMatrix().col(2).z(), sim.floes().x[1].x()};
}

}  // namespace wavetank::twin::testing
