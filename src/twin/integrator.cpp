#include "twin/integrator.hpp"
#include "twin/small_angle.hpp"
#include "waves/dispersion.hpp"

#include <algorithm>
#include <cmath>

namespace wavetank::twin {
namespace {
// A floe in a pile is squeezed by contacts above and below: its translational contact mode
// sees about twice the pair stiffness over its own mass (k / m_eff with m_eff = m / 2).
constexpr double kContactModeFactor = 2.0;
// Bisection steps for the calibrated damping ratio: 2^-40 of [0, 1] is far below round-off
// that matters for e.
constexpr int kCalibrationBisections = 40;
// A collision that has not ended after this many contact durations is a resting contact
// (e -> 0): the experiment stops there.
constexpr double kMaxCollisionDurations = 20.0;
// Half turns below this take the cos / sin series (truncation under 3e-27 relative); a step's
// turn is ~1e-3 rad.
constexpr double kSmallHalfAngle = 1e-2;
}  // namespace

double discrete_restitution(double k, double m_eff, double zeta, double dt, int phases) {
  const double c = 2.0 * zeta * std::sqrt(k * m_eff);
  const double omega0 = std::sqrt(k / m_eff);
  const long max_steps =
      static_cast<long>(kMaxCollisionDurations * waves::kPi / (omega0 * dt)) + 10;
  const double u0 = 1.0;  // the law is linear: the ratio does not depend on the speed
  auto accel = [&](double overlap, double approach) {
    return overlap > 0.0 ? -(k * overlap + c * approach) / m_eff : 0.0;
  };
  double sum = 0.0;
  for (int p = 0; p < phases; ++p) {
    double x = -u0 * dt * (1.0 + (p + 0.5) / phases);  // overlap (negative: the gap)
    double u = u0;                                     // approach speed
    double a = accel(x, u);
    bool touched = false;
    for (long i = 0; i < max_steps; ++i) {
      const double uh = u + 0.5 * dt * a;
      x += dt * uh;
      a = accel(x, uh + 0.5 * dt * a);  // velocity-dependent force on the predicted velocity
      u = uh + 0.5 * dt * a;
      touched = touched || x > 0.0;
      if (touched && x <= 0.0) break;
    }
    sum += -u / u0;
  }
  return sum / phases;
}

double calibrated_damping_ratio(double e, double k, double m_eff, double dt) {
  const double l = std::log(std::clamp(e, 1e-300, 1.0));
  const double analytic = e <= 0.0 ? 1.0 : -l / std::sqrt(waves::kPi * waves::kPi + l * l);
  if (!(e > 0.0 && e < 1.0) || !(k > 0 && m_eff > 0 && dt > 0)) return analytic;
  // discrete_restitution falls as zeta grows: bisection on [0, 1].
  double lo = 0.0, hi = 1.0;
  if (discrete_restitution(k, m_eff, lo, dt) < e || discrete_restitution(k, m_eff, hi, dt) > e) {
    return analytic;
  }
  for (int it = 0; it < kCalibrationBisections; ++it) {
    const double mid = 0.5 * (lo + hi);
    (discrete_restitution(k, m_eff, mid, dt) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

StabilityLimit stability_limit(const StabilityInputs& in) {
  StabilityLimit s;
  auto consider = [&](double omega, double zeta, const char* name) {
    if (!(omega > 0)) return;
    const double dt = 2.0 / omega * (std::sqrt(1.0 + zeta * zeta) - zeta);
    if (s.dt_limit_s == 0.0 || dt < s.dt_limit_s) {
      s.dt_limit_s = dt;
      s.omega_max_rad_per_s = omega;
      s.limited_by = name;
    }
  };
  if (in.contact_stiffness_n_per_m > 0 && in.mass_kg > 0) {
    consider(std::sqrt(kContactModeFactor * in.contact_stiffness_n_per_m / in.mass_kg),
             in.contact_damping_ratio, "contact");
    const double lever2 = in.bounding_radius_m * in.bounding_radius_m;
    if (in.inertia_lateral_kg_m2 > 0) {
      consider(std::sqrt(kContactModeFactor * in.rocking_stiffness_factor *
                         in.contact_stiffness_n_per_m * lever2 / in.inertia_lateral_kg_m2),
               in.contact_damping_ratio, "contact rocking");
    }
  }
  if (in.hydrostatic_stiffness_n_per_m > 0 && in.mass_kg > 0) {
    const double omega = heave_omega_rad_per_s(in);
    const double zeta = in.hydro_damping_n_s_per_m / (2.0 * in.mass_kg * omega);
    consider(omega, zeta, "hydrostatic");
  }
  return s;
}

double heave_omega_rad_per_s(const StabilityInputs& in) {
  if (in.hydrostatic_stiffness_n_per_m <= 0 || in.mass_kg <= 0) return 0.0;
  return std::sqrt(in.hydrostatic_stiffness_n_per_m / in.mass_kg);
}

Eigen::Quaterniond rotate(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega, double dt) {
  const double speed = omega.norm();
  const double angle = speed * dt;
  if (angle == 0.0) return q;
  // The unit quaternion of the turn (Eigen's AngleAxis one): cos and sin of the half angle,
  // by the series for a step's small turns (|h| below kSmallHalfAngle: exact to the ulp), by
  // the library beyond.
  const double h = 0.5 * angle;
  double c, s;
  if (h < kSmallHalfAngle) {
    small_angle_cos_sin(h, c, s);
  } else {
    c = std::cos(h);
    s = std::sin(h);
  }
  const Eigen::Vector3d axis = omega / speed;
  const Eigen::Quaterniond step(c, s * axis.x(), s * axis.y(), s * axis.z());
  return (step * q).normalized();
}

}  // namespace wavetank::twin
