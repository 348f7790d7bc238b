#include "twin/face_contact.hpp"

#include <algorithm>
#include <cmath>

namespace wavetank::twin {
namespace {

// Below this a reference point lies on the other core (cores crossed through it): its distance's
// direction is taken from the contact normal instead of the (vanishing) offset.
constexpr double kOnCoreFraction = 1e-12;

// One reference point: the midpoint of the centres projected onto plate P's plane and clamped
// into P's core, against Q's core. `half` = (Q's centre - P's centre) / 2; `away` the unit
// direction from Q towards P (the fallback on the core). The distance z and its gradient over
// P's and Q's translations and rotations (about their centres).
struct Reference {
  Eigen::Vector3d point;  // on P's core
  double z = 0.0;
  Eigen::Vector3d along_p, along_q, turn_p, turn_q;
};

Reference reference(const Shape& shape, const Pose& p, const Pose& q, const Eigen::Vector3d& half,
                    const Eigen::Vector3d& away) {
  Reference out;
  const Eigen::Vector3d l = p.r.transpose() * half;
  // The clamp into the core (in P's plane) and its Jacobian K, applied below to u's components.
  double cx = l.x(), cy = l.y();
  double kxx = 1.0, kxy = 0.0, kyy = 1.0;
  const double h = shape.core_half_m;
  if (shape.kind == ShapeKind::kDisc) {
    const double rho = std::sqrt(cx * cx + cy * cy);
    if (rho > h) {
      const double f = h / rho, ex = cx / rho, ey = cy / rho;
      cx *= f;
      cy *= f;
      kxx = f * (1.0 - ex * ex);
      kxy = -f * ex * ey;
      kyy = f * (1.0 - ey * ey);
    }
  } else {
    if (cx > h || cx < -h) {
      cx = cx > h ? h : -h;
      kxx = 0.0;
    }
    if (cy > h || cy < -h) {
      cy = cy > h ? h : -h;
      kyy = 0.0;
    }
  }
  const Eigen::Vector3d offset = p.r * Eigen::Vector3d(cx, cy, 0.0);
  out.point = p.x + offset;
  const PointCore closest = distance_to_core(shape, q, out.point);
  const Eigen::Vector3d& y = closest.on_core;
  out.z = closest.distance;
  const Eigen::Vector3d u =
      out.z > kOnCoreFraction * shape.margin_m ? Eigen::Vector3d((out.point - y) / out.z) : away;
  // w = M u: the reference point's motion per unit change of `half`, seen along u.
  const Eigen::Vector3d ul = p.r.transpose() * u;
  const Eigen::Vector3d w =
      p.r * Eigen::Vector3d(kxx * ul.x() + kxy * ul.y(), kxy * ul.x() + kyy * ul.y(), 0.0);
  out.along_p = u - 0.5 * w;
  out.along_q = 0.5 * w - u;
  out.turn_p = offset.cross(u) - half.cross(w);
  out.turn_q = -(y - q.x).cross(u);
  return out;
}

}  // namespace

FaceJoin face_join(double s, double s1) {
  if (!(s > 0.0)) return {0.0, 0.0};
  if (s >= s1) return {s, 1.0};
  const double t = s / s1;
  return {s * t * (2.0 - t), t * (4.0 - 3.0 * t), 2.0 * t * t * (t - 1.0)};
}

void join_face_contact(const Shape& shape, const Pose& a, const Pose& b, ContactGeometry& g) {
  if (!join_acts_on(shape) || !g.touching) return;
  const double reach = 2.0 * shape.margin_m;
  const double d = reach - g.overlap_m;  // the closest pair's (signed, crossed: -depth)
  const Eigen::Vector3d half = 0.5 * (b.x - a.x);
  const Reference ra = reference(shape, a, b, half, -g.normal);
  const Reference rb = reference(shape, b, a, Eigen::Vector3d(-half), g.normal);
  const double z_ref = 0.5 * (ra.z + rb.z);
  // The join's length s1 = c o D / (o + D), o = reach - z_ref the overlap at the references:
  // c o for light loads, never more than c D, so it closes as the cores come to touch and
  // crossed cores feel their penetration depth alone (the references' distances are unsigned:
  // through the other core they would grow again); 0 while the references do not touch (psi(s)
  // = s, the closest pair alone).
  const double o = reach - z_ref, c = kFaceJoinPerOverlap;
  const bool open = o > 0.0 && d > 0.0;
  const double sum = o + d;
  const double s1 = open ? c * o * d / sum : 0.0;
  const FaceJoin join = face_join(z_ref - d, s1);
  const double felt_distance = z_ref - join.psi;
  if (!(felt_distance < reach)) {
    g = ContactGeometry{};
    return;
  }
  // dG = (1 - dpsi/ds) dz_ref + dpsi/ds dD - dpsi/ds1 ds1, with ds1 = c (D / sum)^2 do +
  // c (o / sum)^2 dD and do = -dz_ref; dz_ref = (dz_a + dz_b) / 2.
  const double by_o = open ? c * (d / sum) * (d / sum) : 0.0;
  const double by_d = open ? c * (o / sum) * (o / sum) : 0.0;
  const double per_ref = 1.0 - join.slope + by_o * join.per_join;
  const double per_distance = join.slope - by_d * join.per_join;
  const double wr = 0.5 * per_ref, wd = per_distance;
  g.push = wr * (ra.along_q + rb.along_p) + wd * g.push;
  g.turn_a = wr * (ra.turn_p + rb.turn_q) + wd * g.turn_a;
  g.turn_b = wr * (ra.turn_q + rb.turn_p) + wd * g.turn_b;
  g.overlap_m = reach - felt_distance;
  const double w = join.slope < 1.0 ? join.slope : 1.0;
  g.point = (1.0 - w) * 0.5 * (ra.point + rb.point) + w * g.point;
}

}  // namespace wavetank::twin
