#include "twin/contact_normal.hpp"

#include <algorithm>
#include <cmath>

namespace wavetank::twin {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Golden-section steps refining the closest pair between two boundary samples: 0.618^22 of
// the sample spacing is 2.5e-5 of it (a micrometre on a 5 cm block), finer than any overlap
// that matters.
constexpr int kRefineSteps = 22;
// Cores closer than this fraction of the margin are treated as intersecting (degenerate).
constexpr double kIntersectFraction = 1e-9;

struct PointCore {
  double distance;
  Eigen::Vector3d on_core;  // world
};

PointCore distance_to_core(const Shape& shape, const Pose& body, const Eigen::Vector3d& p) {
  const Eigen::Vector3d local = body.r.transpose() * (p - body.x);
  const Eigen::Vector3d q = body.x + body.r * closest_on_core(shape, local);
  return {(p - q).norm(), q};
}

// A's pose in B's body frame: a point s of A's body maps to m s + t in B's. Rotations keep
// distances, so A's boundary can be measured against B's core without going through world
// coordinates (the contact kernel's inner loop: 3 x fewer matrix products).
struct Relative {
  Eigen::Matrix3d m;
  Eigen::Vector3d t;
  Relative(const Pose& a, const Pose& b)
      : m(b.r.transpose() * a.r), t(b.r.transpose() * (a.x - b.x)) {}
  Eigen::Vector3d operator()(const Eigen::Vector3d& s) const { return m * s + t; }
};

double distance_in_frame(const Shape& shape, const Eigen::Vector3d& local) {
  return (local - closest_on_core(shape, local)).norm();
}

// Closest approach of A's boundary curve to B's core near parameter s0 (within +-half_width).
double refine(const Shape& shape, const Relative& rel, double s0, double half_width,
              double& best_s) {
  auto f = [&](double s) { return distance_in_frame(shape, rel(core_boundary_point(shape, s))); };
  constexpr double kInvPhi = 0.6180339887498949;
  double lo = s0 - half_width, hi = s0 + half_width;
  double c = hi - kInvPhi * (hi - lo), d = lo + kInvPhi * (hi - lo);
  double fc = f(c), fd = f(d);
  for (int i = 0; i < kRefineSteps; ++i) {
    if (fc < fd) {
      hi = d;
      d = c;
      fd = fc;
      c = hi - kInvPhi * (hi - lo);
      fc = f(c);
    } else {
      lo = c;
      c = d;
      fc = fd;
      d = lo + kInvPhi * (hi - lo);
      fd = f(d);
    }
  }
  best_s = 0.5 * (lo + hi);
  return f(best_s);
}

}  // namespace

double damping_ratio_from_restitution(double e) {
  if (e <= 0.0) return 1.0;
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return -l / std::sqrt(kPi * kPi + l * l);
}

double stiffness_from_collision_time(double tc, double m_eff, double zeta) {
  // Damped oscillator half period: tc = pi / (omega_0 sqrt(1 - zeta^2)).
  const double omega_d = kPi / tc;
  const double one_minus = std::max(1.0 - zeta * zeta, 1e-6);
  return m_eff * omega_d * omega_d / one_minus;
}

double NormalLaw::force(double overlap, double approach, double m_eff) const {
  const double felt = std::min(overlap, overlap_cap_m);
  const double c = 2.0 * damping_ratio * std::sqrt(stiffness_n_per_m * m_eff);
  return stiffness_n_per_m * felt + c * approach;
}

ContactGeometry contact_between(const Shape& shape, const std::vector<Eigen::Vector3d>& samples,
                                const Pose& a, const Pose& b) {
  ContactGeometry g;
  const double reach = 2.0 * shape.margin_m;
  if (shape.kind == ShapeKind::kSphere || shape.core_half_m <= 0.0) {
    const Eigen::Vector3d d = b.x - a.x;
    const double dist = d.norm();
    if (dist >= reach) return g;
    g.touching = true;
    g.overlap_m = reach - dist;
    g.normal = dist > 0 ? Eigen::Vector3d(d / dist) : Eigen::Vector3d::UnitZ();
    g.point = a.x + 0.5 * d;
    return g;
  }
  // Separating axes of the two bounding boxes (face normals only: a conservative test).
  {
    const double ext[3] = {shape.core_half_m + shape.margin_m, shape.core_half_m + shape.margin_m,
                           shape.margin_m};
    const Eigen::Vector3d d = b.x - a.x;
    for (int side = 0; side < 2; ++side) {
      const Eigen::Matrix3d& r0 = side == 0 ? a.r : b.r;
      const Eigen::Matrix3d& r1 = side == 0 ? b.r : a.r;
      for (int axis = 0; axis < 3; ++axis) {
        const Eigen::Vector3d u = r0.col(axis);
        const double other = ext[0] * std::fabs(u.dot(r1.col(0))) +
                             ext[1] * std::fabs(u.dot(r1.col(1))) +
                             ext[2] * std::fabs(u.dot(r1.col(2)));
        if (std::fabs(d.dot(u)) > ext[axis] + other) return g;
      }
    }
  }
  // Samples of each boundary against the other core.
  double best = std::numeric_limits<double>::infinity();
  int best_side = 0, best_index = -1;
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  double weight = 0.0;
  const int n = static_cast<int>(samples.size());
  const Relative rel[2] = {Relative(a, b), Relative(b, a)};
  for (int side = 0; side < 2; ++side) {
    const Pose& q = side == 0 ? b : a;
    Eigen::Vector3d weighted_q = Eigen::Vector3d::Zero();  // in q's body frame
    double weight_q = 0.0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d w = rel[side](samples[i]);
      const Eigen::Vector3d on_core = closest_on_core(shape, w);
      const double distance = (w - on_core).norm();
      if (distance < best) {
        best = distance;
        best_side = side;
        best_index = i;
      }
      if (distance < reach) {
        const double overlap = reach - distance;
        weighted_q += overlap * 0.5 * (w + on_core);
        weight_q += overlap;
      }
    }
    if (weight_q > 0.0) {
      weighted += weight_q * q.x + q.r * weighted_q;
      weight += weight_q;
    }
  }
  const double period = core_boundary_period(shape);
  // The distance is 1-Lipschitz along the boundary: nothing between samples can come closer
  // than the best sample minus half the sample spacing (arc length).
  const double spacing = (shape.kind == ShapeKind::kDisc ? shape.core_half_m : 1.0) * period / n;
  if (best >= reach + 0.5 * spacing) return g;
  const Pose& p = best_side == 0 ? a : b;
  const Pose& q = best_side == 0 ? b : a;
  const double s0 = period * best_index / n;
  double s = s0;
  const double refined = refine(shape, rel[best_side], s0, period / n, s);
  Eigen::Vector3d on_p, on_q;
  if (refined < best) {
    on_p = p.x + p.r * core_boundary_point(shape, s);
    best = refined;
  } else {
    on_p = p.x + p.r * samples[best_index];
  }
  on_q = distance_to_core(shape, q, on_p).on_core;
  if (best >= reach) return g;
  g.touching = true;
  g.overlap_m = reach - best;
  if (best > kIntersectFraction * shape.margin_m) {
    Eigen::Vector3d n_pq = (on_q - on_p) / best;
    g.normal = best_side == 0 ? n_pq : Eigen::Vector3d(-n_pq);
  } else {
    // Cores intersect (spawned overlapping or coincident): separate along A's axis.
    const Eigen::Vector3d axis = a.r.col(2);
    const double h = (b.x - a.x).dot(axis);
    g.normal = h >= 0 ? axis : Eigen::Vector3d(-axis);
    g.overlap_m = reach - std::fabs(h);
  }
  const Eigen::Vector3d exact_point = 0.5 * (on_p + on_q);
  weighted += g.overlap_m * exact_point;
  weight += g.overlap_m;
  g.point = weighted / weight;
  return g;
}

}  // namespace wavetank::twin
