#include "twin/core_penetration.hpp"

#include "twin/contact_normal.hpp"  // Pose

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace wavetank::twin {
namespace {

// A core's extreme set along a direction is a face (or an edge) when the direction is within
// this of the face's normal (of the edge's normal plane): the point is then taken facing the
// other core's.
constexpr double kFlat = 1e-9;

struct DiscPair {
  Eigen::Vector3d a, b, d;  // the axes, B's centre - A's
  double r = 0.0;
};

double disc_overlap(const DiscPair& p, const Eigen::Vector3d& n) {
  const Eigen::Vector3d pa = n - n.dot(p.a) * p.a, pb = n - n.dot(p.b) * p.b;
  return p.r * (pa.norm() + pb.norm()) - p.d.dot(n);
}

// Any unit vector normal to the unit n.
Eigen::Vector3d normal_to(const Eigen::Vector3d& n) {
  const Eigen::Vector3d t =
      n.cross(std::fabs(n.x()) < 0.6 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
  return t.normalized();
}

// Safeguarded Newton on the sphere from n (a local minimum of disc_overlap in its smooth part):
// the Riemannian gradient and Hessian in a tangent basis, the step retracted by normalising,
// halved until it lowers the overlap; a gradient step where the Hessian is not positive.
// Returns the overlap at the final n. Stops at a face direction (the cone there is a kink,
// whose value the caller takes exactly).
double refine_disc(const DiscPair& p, Eigen::Vector3d& n) {
  double f = disc_overlap(p, n);
  const double scale = p.r + p.d.norm();
  for (int it = 0; it < 60; ++it) {
    const Eigen::Vector3d pa = n - n.dot(p.a) * p.a, pb = n - n.dot(p.b) * p.b;
    const double sa = pa.norm(), sb = pb.norm();
    if (sa < kFlat || sb < kFlat) break;
    const Eigen::Vector3d ua = pa / sa, ub = pb / sb;
    const Eigen::Vector3d grad = p.r * (ua + ub) - p.d;
    const Eigen::Vector3d t1 = normal_to(n), t2 = n.cross(t1);
    const double g1 = t1.dot(grad), g2 = t2.dot(grad);
    if (std::hypot(g1, g2) < 1e-15 * scale) break;
    // Hessian of |P x| is (P - u u^T) / |P x|; on the sphere less (n . grad) I.
    auto hess = [&](const Eigen::Vector3d& s, const Eigen::Vector3d& t) {
      const double ha = (s.dot(t) - s.dot(p.a) * t.dot(p.a) - s.dot(ua) * t.dot(ua)) / sa;
      const double hb = (s.dot(t) - s.dot(p.b) * t.dot(p.b) - s.dot(ub) * t.dot(ub)) / sb;
      return p.r * (ha + hb);
    };
    const double ng = n.dot(grad);
    const double h11 = hess(t1, t1) - ng, h22 = hess(t2, t2) - ng, h12 = hess(t1, t2);
    const double det = h11 * h22 - h12 * h12;
    double s1 = -g1, s2 = -g2;
    if (h11 > 0.0 && det > 0.0) {
      s1 = -(h22 * g1 - h12 * g2) / det;
      s2 = -(h11 * g2 - h12 * g1) / det;
    } else {
      const double len = std::hypot(s1, s2);
      s1 *= 0.1 / len;  // a tenth of a radian downhill
      s2 *= 0.1 / len;
    }
    // At most a radian per step: the retraction's map is good only locally.
    const double len = std::hypot(s1, s2);
    if (len > 1.0) {
      s1 /= len;
      s2 /= len;
    }
    bool moved = false;
    for (int half = 0; half < 40; ++half) {
      const Eigen::Vector3d m = (n + s1 * t1 + s2 * t2).normalized();
      const double fm = disc_overlap(p, m);
      if (fm < f) {
        n = m;
        f = fm;
        moved = true;
        break;
      }
      s1 *= 0.5;
      s2 *= 0.5;
    }
    if (!moved) break;
  }
  return f;
}

// 256 directions spread evenly over the sphere (a Fibonacci lattice).
constexpr int kSphereDirections = 256;
const std::array<Eigen::Vector3d, kSphereDirections>& sphere_directions() {
  static const std::array<Eigen::Vector3d, kSphereDirections> dirs = [] {
    std::array<Eigen::Vector3d, kSphereDirections> out;
    const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
    for (int k = 0; k < kSphereDirections; ++k) {
      const double z = 1.0 - (2.0 * k + 1.0) / kSphereDirections;
      const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
      out[k] = Eigen::Vector3d(rho * std::cos(golden * k), rho * std::sin(golden * k), z);
    }
    return out;
  }();
  return dirs;
}

// The points where the force acts, given each core's extreme point along n (A's farthest, B's
// least far) where it is one: a face's is taken facing the other's (B's point moved back by the
// depth, or the reverse), two faces (parallel cores) face each other about the centres'
// midpoint.
void facing_points(const Eigen::Vector3d& centres_mid, double depth, const Eigen::Vector3d& n,
                   bool a_flat, bool b_flat, CorePenetration& out) {
  if (a_flat && b_flat) {
    out.on_a = centres_mid + 0.5 * depth * n;
    out.on_b = centres_mid - 0.5 * depth * n;
  } else if (a_flat) {
    out.on_a = out.on_b + depth * n;
  } else if (b_flat) {
    out.on_b = out.on_a - depth * n;
  }
}

}  // namespace

CorePenetration disc_core_penetration(double r, const Pose& a, const Pose& b) {
  DiscPair p;
  p.a = a.r.col(2);
  p.b = b.r.col(2);
  p.d = b.x - a.x;
  p.r = r;
  // The four face directions, exactly.
  CorePenetration out;
  out.depth_m = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& face : {p.a, Eigen::Vector3d(-p.a), p.b, Eigen::Vector3d(-p.b)}) {
    const double f = disc_overlap(p, face);
    if (f < out.depth_m) {
      out.depth_m = f;
      out.normal = face;
    }
  }
  // The smooth part: the best three lattice directions, each refined.
  const auto& dirs = sphere_directions();
  std::array<int, 3> best = {-1, -1, -1};
  std::array<double, 3> best_f;
  best_f.fill(std::numeric_limits<double>::infinity());
  for (int k = 0; k < kSphereDirections; ++k) {
    const double f = disc_overlap(p, dirs[k]);
    for (int s = 0; s < 3; ++s) {
      if (f < best_f[s]) {
        for (int m = 2; m > s; --m) {
          best_f[m] = best_f[m - 1];
          best[m] = best[m - 1];
        }
        best_f[s] = f;
        best[s] = k;
        break;
      }
    }
  }
  for (int s = 0; s < 3; ++s) {
    if (best[s] < 0) continue;
    Eigen::Vector3d n = dirs[best[s]];
    const double f = refine_disc(p, n);
    if (f < out.depth_m) {
      out.depth_m = f;
      out.normal = n;
    }
  }
  const Eigen::Vector3d& n = out.normal;
  const Eigen::Vector3d pa = n - n.dot(p.a) * p.a, pb = n - n.dot(p.b) * p.b;
  const double sa = pa.norm(), sb = pb.norm();
  const bool a_flat = sa < kFlat, b_flat = sb < kFlat;
  if (!a_flat) out.on_a = a.x + (r / sa) * pa;
  if (!b_flat) out.on_b = b.x - (r / sb) * pb;
  facing_points(a.x + 0.5 * p.d, out.depth_m, n, a_flat, b_flat, out);
  return out;
}

CorePenetration square_core_penetration(double half, const Pose& a, const Pose& b) {
  const Eigen::Vector3d d = b.x - a.x;
  const Eigen::Vector3d edges[4] = {a.r.col(0), a.r.col(1), b.r.col(0), b.r.col(1)};
  auto overlap = [&](const Eigen::Vector3d& n) {
    double s = 0.0;
    for (const Eigen::Vector3d& e : edges) s += std::fabs(e.dot(n));
    return half * s - d.dot(n);
  };
  CorePenetration out;
  out.depth_m = std::numeric_limits<double>::infinity();
  auto consider = [&](const Eigen::Vector3d& v) {
    const double len = v.norm();
    if (len < 1e-12) return;  // parallel edge directions: no facet of their own
    const Eigen::Vector3d n = v / len;
    for (const double sign : {1.0, -1.0}) {
      const double f = overlap(sign * n);
      if (f < out.depth_m) {
        out.depth_m = f;
        out.normal = sign * n;
      }
    }
  };
  // The zonotope's facet normals (every facet of a 3-D zonotope is spanned by two generators;
  // parallel ones, skipped, span none of their own), and for near-parallel plates, where A - B
  // is flat or nearly (the facets of its thin sides are spanned by near-parallel generators, whose
  // cross products are lost to rounding), its in-plane edge normals too: the plates' normals
  // crossed with each edge direction.
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) consider(edges[i].cross(edges[j]));
  }
  const Eigen::Vector3d na = a.r.col(2), nb = b.r.col(2);
  if (na.cross(nb).squaredNorm() < 1e-12) {
    for (const Eigen::Vector3d& axis : {na, nb}) {
      for (const Eigen::Vector3d& e : edges) consider(axis.cross(e));
    }
  }
  // Each core's extreme set along n: its centre plus half times the signs of its two edge
  // directions' components, a zero sign for an edge direction normal to n (an edge or a face).
  const Eigen::Vector3d& n = out.normal;
  bool flat[4];
  out.on_a = a.x;
  out.on_b = b.x;
  for (int k = 0; k < 4; ++k) {
    const double c = edges[k].dot(n);
    flat[k] = std::fabs(c) < kFlat;
    if (flat[k]) continue;
    const double s = c > 0.0 ? half : -half;
    if (k < 2) {
      out.on_a += s * edges[k];
    } else {
      out.on_b -= s * edges[k];
    }
  }
  const int flat_a = flat[0] + flat[1], flat_b = flat[2] + flat[3];
  if (flat_a == 1 && flat_b == 1) {
    // Edge against edge: the closest points of the two edges (segments of half length `half`
    // along unit directions u, v about the midpoints found).
    const Eigen::Vector3d u = edges[flat[0] ? 0 : 1], v = edges[flat[2] ? 2 : 3],
                          w = out.on_a - out.on_b;
    const double uv = u.dot(v), denom = 1.0 - uv * uv;
    double s = 0.0, t = 0.0;
    if (denom > 1e-12) {
      s = std::clamp((uv * v.dot(w) - u.dot(w)) / denom, -half, half);
      t = std::clamp(v.dot(w) + uv * s, -half, half);
      s = std::clamp(uv * t - u.dot(w), -half, half);
    }
    out.on_a += s * u;
    out.on_b += t * v;
  } else if (flat_a > 0 || flat_b > 0) {
    // A face or an edge against a face or an edge: a point of A's extreme set whose partner
    // depth_m back along n is in B's (their projections meet), by alternating projections onto
    // the two sets (convex: it converges to a point of their intersection). Each set: its
    // centroid plus its edge directions normal to n, clamped to the half side.
    auto project = [&](const Eigen::Vector3d& centre, int first, const Eigen::Vector3d& p) {
      Eigen::Vector3d q = centre;
      const Eigen::Vector3d rel = p - centre;
      for (int k = first; k < first + 2; ++k) {
        if (flat[k]) q += std::clamp(rel.dot(edges[k]), -half, half) * edges[k];
      }
      return q;
    };
    const Eigen::Vector3d shift = out.depth_m * n, centre_a = out.on_a, centre_b = out.on_b + shift;
    Eigen::Vector3d x = 0.5 * (centre_a + centre_b);
    for (int it = 0; it < 200; ++it) {
      const Eigen::Vector3d next = project(centre_a, 0, project(centre_b, 2, x));
      const bool done = (next - x).squaredNorm() < 1e-30;
      x = next;
      if (done) break;
    }
    out.on_a = x;
    out.on_b = x - shift;
  }
  return out;
}

}  // namespace wavetank::twin
