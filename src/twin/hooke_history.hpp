#pragma once
// LAMMPS-compatible Hooke/history contact between spheres (pair gran/hooke/history and
// fix wall/gran hooke/history, Brilliantov/Silbert form): normal force per unit overlap
//   F_n = kn delta - m_eff gamma_n v_n      (may pull at the end of a contact, as in LAMMPS)
// tangential force from a per-contact shear displacement s (grown by the relative tangential
// velocity of the contact points times dt, projected onto the tangent plane):
//   F_t = -(kt s + m_eff gamma_t v_t),  capped at mu |F_n|; when capped, s is rescaled so the
//   spring and dashpot together give exactly the capped force.
// The kernel is inline: the granular engine (granular.hpp) calls it in its pair loop.

#include <cmath>
#include <string>

namespace wavetank::twin {

struct HookeHistoryLaw {
  double kn_n_per_m = 0.0;     // normal stiffness
  double kt_n_per_m = 0.0;     // tangential stiffness
  double gamma_n_per_s = 0.0;  // normal damping per unit effective mass
  double gamma_t_per_s = 0.0;  // tangential damping per unit effective mass
  double friction = 0.0;       // Coulomb coefficient mu

  /// Duration of a binary collision of effective mass m_eff (the damped half period).
  double collision_time_s(double effective_mass_kg) const;
  /// Restitution coefficient of a binary collision (linear spring-dashpot, exact).
  double restitution(double effective_mass_kg) const;
};

/// Force and torque of one contact. `del` = x_i - x_j (or particle minus wall point), rsq = |del|^2
/// (0 < rsq < radsum^2); `vr` = v_i - v_j; `wr` = r_i omega_i + r_j omega_j (for a wall:
/// r_i omega_i); `shear` the contact's history (updated only if `update`). On return f is the
/// force on i, and i's torque changes by -r_i tor (j's by -r_j tor; j's force is -f).
struct ContactResult {
  double fx, fy, fz, torx, tory, torz;
};

template <bool kUpdate>
inline ContactResult hooke_history_contact(const HookeHistoryLaw& law, double dx, double dy,
                                           double dz, double rsq, double radsum, double vr1,
                                           double vr2, double vr3, double wr1, double wr2,
                                           double wr3, double meff, double dt, double* shear) {
  const double r = std::sqrt(rsq);
  const double rinv = 1.0 / r;
  const double rsqinv = rinv * rinv;
  const double vnnr = vr1 * dx + vr2 * dy + vr3 * dz;
  const double vt1 = vr1 - dx * vnnr * rsqinv;
  const double vt2 = vr2 - dy * vnnr * rsqinv;
  const double vt3 = vr3 - dz * vnnr * rsqinv;
  wr1 *= rinv;
  wr2 *= rinv;
  wr3 *= rinv;
  const double damp = meff * law.gamma_n_per_s * vnnr * rsqinv;
  const double ccel = law.kn_n_per_m * (radsum - r) * rinv - damp;
  const double vtr1 = vt1 - (dz * wr2 - dy * wr3);
  const double vtr2 = vt2 - (dx * wr3 - dz * wr1);
  const double vtr3 = vt3 - (dy * wr1 - dx * wr2);
  double s1 = shear[0], s2 = shear[1], s3 = shear[2];
  if constexpr (kUpdate) {
    s1 += vtr1 * dt;
    s2 += vtr2 * dt;
    s3 += vtr3 * dt;
  }
  const double shrmag2 = s1 * s1 + s2 * s2 + s3 * s3;
  if constexpr (kUpdate) {  // project onto the tangent plane (LAMMPS: no length rescale)
    const double rsht = (s1 * dx + s2 * dy + s3 * dz) * rsqinv;
    s1 -= rsht * dx;
    s2 -= rsht * dy;
    s3 -= rsht * dz;
  }
  const double mg = meff * law.gamma_t_per_s;
  double fs1 = -(law.kt_n_per_m * s1 + mg * vtr1);
  double fs2 = -(law.kt_n_per_m * s2 + mg * vtr2);
  double fs3 = -(law.kt_n_per_m * s3 + mg * vtr3);
  const double fs2sum = fs1 * fs1 + fs2 * fs2 + fs3 * fs3;
  const double fn = law.friction * std::fabs(ccel * r);
  if (fs2sum > fn * fn) {  // sliding
    if (shrmag2 != 0.0) {
      const double scale = fn / std::sqrt(fs2sum);
      const double c = mg / law.kt_n_per_m;
      s1 = scale * (s1 + c * vtr1) - c * vtr1;
      s2 = scale * (s2 + c * vtr2) - c * vtr2;
      s3 = scale * (s3 + c * vtr3) - c * vtr3;
      fs1 *= scale;
      fs2 *= scale;
      fs3 *= scale;
    } else {
      fs1 = fs2 = fs3 = 0.0;
    }
  }
  shear[0] = s1;
  shear[1] = s2;
  shear[2] = s3;
  ContactResult out;
  out.fx = dx * ccel + fs1;
  out.fy = dy * ccel + fs2;
  out.fz = dz * ccel + fs3;
  out.torx = rinv * (dy * fs3 - dz * fs2);
  out.tory = rinv * (dz * fs1 - dx * fs3);
  out.torz = rinv * (dx * fs2 - dy * fs1);
  return out;
}

}  // namespace wavetank::twin
