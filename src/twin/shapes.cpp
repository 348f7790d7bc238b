#include "twin/shapes.hpp"
#include "waves/dispersion.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace wavetank::twin {
namespace {

using waves::kPi;

// Gauss-Legendre nodes and weights on [-1, 1] for n = 1..5 (enough for smooth columns).
struct GaussRule {
  std::array<double, 5> x{};
  std::array<double, 5> w{};
  int n = 0;
};

GaussRule gauss(int n) {
  GaussRule g;
  g.n = std::clamp(n, 1, 5);
  switch (g.n) {
    case 1:
      g.x = {0.0};
      g.w = {2.0};
      break;
    case 2:
      g.x = {-0.5773502691896257, 0.5773502691896257};
      g.w = {1.0, 1.0};
      break;
    case 3:
      g.x = {-0.7745966692414834, 0.0, 0.7745966692414834};
      g.w = {0.5555555555555556, 0.8888888888888888, 0.5555555555555556};
      break;
    case 4:
      g.x = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
      g.w = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
      break;
    default:
      g.x = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
      g.w = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
             0.2369268850561891};
      break;
  }
  return g;
}

// Rim cross-section: a half disc of radius r (s >= 0 outward, |z| <= sqrt(r^2 - s^2)).
// Its moments, used by the closed forms below.
struct HalfDisc {
  double area, s1, s2, s3, z2, sz2;
};
HalfDisc half_disc(double r) {
  const double r4 = r * r * r * r;
  return {kPi * r * r / 2.0,   2.0 * r * r * r / 3.0, kPi * r4 / 8.0,
          4.0 * r4 * r / 15.0, kPi * r4 / 8.0,        2.0 * r4 * r / 15.0};
}

}  // namespace

Shape Shape::make(ShapeKind kind, double size_m, double thickness_m) {
  Shape s;
  s.kind = kind;
  if (kind == ShapeKind::kSphere) {
    s.margin_m = 0.5 * size_m;
    s.core_half_m = 0.0;
  } else {
    s.margin_m = 0.5 * thickness_m;
    s.core_half_m = std::max(0.0, 0.5 * size_m - s.margin_m);
  }
  return s;
}

double Shape::bounding_radius_m() const {
  switch (kind) {
    case ShapeKind::kSphere:
      return margin_m;
    case ShapeKind::kDisc:
      return core_half_m + margin_m;
    case ShapeKind::kSquare:
      return std::sqrt(2.0) * core_half_m + margin_m;
  }
  return margin_m;
}

double Shape::support_m(const Eigen::Vector3d& body_dir) const {
  switch (kind) {
    case ShapeKind::kSphere:
      return margin_m;
    case ShapeKind::kDisc:
      return core_half_m * std::sqrt(body_dir.x() * body_dir.x() + body_dir.y() * body_dir.y()) +
             margin_m;
    case ShapeKind::kSquare:
      return core_half_m * (std::fabs(body_dir.x()) + std::fabs(body_dir.y())) + margin_m;
  }
  return margin_m;
}

double Shape::footprint_area_m2() const {
  const double r = margin_m, a = core_half_m;
  switch (kind) {
    case ShapeKind::kSphere:
      return kPi * r * r;
    case ShapeKind::kDisc:
      return kPi * (a + r) * (a + r);
    case ShapeKind::kSquare:
      return 4.0 * a * a + 8.0 * a * r + kPi * r * r;
  }
  return 0.0;
}

MassProperties mass_properties(const Shape& shape, double density) {
  const double r = shape.margin_m, a = shape.core_half_m;
  const HalfDisc h = half_disc(r);
  double volume = 0.0, int_xx = 0.0, int_zz = 0.0;  // integrals of 1, x^2 (= y^2), z^2
  if (shape.kind == ShapeKind::kSquare) {
    // Core slab [-a, a]^2 x [-r, r].
    volume += 8.0 * a * a * r;
    int_xx += 8.0 * a * a * a * a * r / 3.0;
    int_zz += 8.0 * a * a * r * r * r / 3.0;
    // Four half-cylinders of length 2a along the edges: two across x, two along x.
    volume += 4.0 * 2.0 * a * h.area;
    int_xx += 2.0 * 2.0 * a * (a * a * h.area + 2.0 * a * h.s1 + h.s2);
    int_xx += 2.0 * h.area * 2.0 * a * a * a / 3.0;
    int_zz += 4.0 * 2.0 * a * h.z2;
    // Four quarter balls at the corners (u, v >= 0 offsets from (+-a, +-a)).
    const double vq = kPi * r * r * r / 3.0;
    volume += 4.0 * vq;
    int_xx +=
        4.0 * (a * a * vq + 2.0 * a * kPi * r * r * r * r / 8.0 + kPi * std::pow(r, 5) / 15.0);
    int_zz += 4.0 * kPi * std::pow(r, 5) / 15.0;
    const double rho2 = 2.0 * int_xx;  // integral of x^2 + y^2
    MassProperties m;
    m.volume_m3 = volume;
    m.mass_kg = density * volume;
    m.inertia_axial_kg_m2 = density * rho2;
    m.inertia_lateral_kg_m2 = density * (int_xx + int_zz);
    return m;
  }
  // Solid of revolution: core cylinder radius a, height 2r, plus the outer half torus.
  double int_rho2 = 0.0;
  volume = kPi * a * a * 2.0 * r + 2.0 * kPi * (a * h.area + h.s1);
  int_rho2 = kPi * a * a * a * a * r +
             2.0 * kPi * (a * a * a * h.area + 3.0 * a * a * h.s1 + 3.0 * a * h.s2 + h.s3);
  int_zz = kPi * a * a * 2.0 * r * r * r / 3.0 + 2.0 * kPi * (a * h.z2 + h.sz2);
  MassProperties m;
  m.volume_m3 = volume;
  m.mass_kg = density * volume;
  m.inertia_axial_kg_m2 = density * int_rho2;
  m.inertia_lateral_kg_m2 = density * (0.5 * int_rho2 + int_zz);
  return m;
}

Eigen::Vector3d closest_on_core(const Shape& shape, const Eigen::Vector3d& p) {
  switch (shape.kind) {
    case ShapeKind::kSphere:
      return Eigen::Vector3d::Zero();
    case ShapeKind::kDisc: {
      // sqrt, not std::hypot: coordinates are O(size), no overflow to guard against, and
      // hypot was 18 % of a field step (docs/performance.md).
      const double rho = std::sqrt(p.x() * p.x() + p.y() * p.y());
      if (rho <= shape.core_half_m) return {p.x(), p.y(), 0.0};
      const double f = shape.core_half_m / rho;
      return {p.x() * f, p.y() * f, 0.0};
    }
    case ShapeKind::kSquare: {
      const double a = shape.core_half_m;
      return {std::clamp(p.x(), -a, a), std::clamp(p.y(), -a, a), 0.0};
    }
  }
  return Eigen::Vector3d::Zero();
}

double core_boundary_period(const Shape& shape) {
  switch (shape.kind) {
    case ShapeKind::kSphere:
      return 1.0;
    case ShapeKind::kDisc:
      return 2.0 * kPi;
    case ShapeKind::kSquare:
      return 8.0 * shape.core_half_m;
  }
  return 1.0;
}

Eigen::Vector3d core_boundary_point(const Shape& shape, double s) {
  switch (shape.kind) {
    case ShapeKind::kSphere:
      return Eigen::Vector3d::Zero();
    case ShapeKind::kDisc:
      return {shape.core_half_m * std::cos(s), shape.core_half_m * std::sin(s), 0.0};
    case ShapeKind::kSquare: {
      const double a = shape.core_half_m;
      const double side = 2.0 * a;
      double t = std::fmod(s, 4.0 * side);
      if (t < 0) t += 4.0 * side;
      const int edge = std::min(3, static_cast<int>(t / side));
      const double along = t - edge * side - a;  // in [-a, a]
      switch (edge) {
        case 0:
          return {along, -a, 0.0};
        case 1:
          return {a, along, 0.0};
        case 2:
          return {-along, a, 0.0};
        default:
          return {-a, -along, 0.0};
      }
    }
  }
  return Eigen::Vector3d::Zero();
}

std::vector<Eigen::Vector3d> core_boundary_samples(const Shape& shape, int count) {
  std::vector<Eigen::Vector3d> out;
  if (shape.kind == ShapeKind::kSphere || shape.core_half_m <= 0.0) {
    out.emplace_back(Eigen::Vector3d::Zero());
    return out;
  }
  const int n = std::max(4, count - count % 4);  // a multiple of 4 puts samples on the corners
  const double period = core_boundary_period(shape);
  for (int i = 0; i < n; ++i) out.push_back(core_boundary_point(shape, period * i / n));
  return out;
}

std::vector<Column> footprint_columns(const Shape& shape, int n) {
  const double r = shape.margin_m, a = shape.core_half_m;
  const GaussRule g = gauss(n);
  std::vector<Column> cols, rim_cols;
  // Rim profile with s = r sin(theta), theta in [0, pi/2]: smooth integrand for Gauss.
  struct RimNode {
    double s, weight_ds, height;
  };
  std::vector<RimNode> rim;
  for (int i = 0; i < g.n; ++i) {
    const double theta = 0.25 * kPi * (g.x[i] + 1.0);
    const double dtheta = 0.25 * kPi * g.w[i];
    rim.push_back({r * std::sin(theta), r * std::cos(theta) * dtheta, 2.0 * r * std::cos(theta)});
  }
  const int n_phi = std::max(8, 4 * g.n);  // angular points of polar regions
  if (shape.kind == ShapeKind::kSquare) {
    for (int i = 0; i < g.n; ++i) {
      for (int j = 0; j < g.n; ++j) {
        cols.push_back({a * g.x[i], a * g.x[j], a * a * g.w[i] * g.w[j], 2.0 * r});
      }
    }
    for (int e = 0; e < 4; ++e) {
      const double c = std::cos(0.5 * kPi * e), s = std::sin(0.5 * kPi * e);
      for (int i = 0; i < g.n; ++i) {
        for (const RimNode& q : rim) {
          const double u = a + q.s, v = a * g.x[i];
          rim_cols.push_back({c * u - s * v, s * u + c * v, a * g.w[i] * q.weight_ds, q.height});
        }
      }
      // Corner quarter disc centred at the rotated (a, a).
      const double cu = c * a - s * a, cv = s * a + c * a;
      for (int i = 0; i < g.n; ++i) {
        const double phi = 0.5 * kPi * e + 0.25 * kPi * (g.x[i] + 1.0);
        const double dphi = 0.25 * kPi * g.w[i];
        for (const RimNode& q : rim) {
          rim_cols.push_back({cu + q.s * std::cos(phi), cv + q.s * std::sin(phi),
                              q.s * q.weight_ds * dphi, q.height});
        }
      }
    }
  } else {
    for (int k = 0; k < n_phi; ++k) {
      const double phi = 2.0 * kPi * (k + 0.5) / n_phi;
      const double dphi = 2.0 * kPi / n_phi;
      const double c = std::cos(phi), s = std::sin(phi);
      if (a > 0.0) {
        for (int i = 0; i < g.n; ++i) {
          const double rho = 0.5 * a * (g.x[i] + 1.0);
          cols.push_back({rho * c, rho * s, rho * 0.5 * a * g.w[i] * dphi, 2.0 * r});
        }
      }
      for (const RimNode& q : rim) {
        const double rho = a + q.s;
        rim_cols.push_back({rho * c, rho * s, rho * q.weight_ds * dphi, q.height});
      }
    }
  }
  const std::size_t core_count = cols.size();
  cols.insert(cols.end(), rim_cols.begin(), rim_cols.end());
  // The rim quadrature converges exponentially but is not exact; rescale the rim column heights
  // so the columns carry the exact volume (Archimedes then holds exactly for a fully wet floe).
  const double exact = mass_properties(shape, 1.0).volume_m3;
  double core_volume = 0.0, rim_volume = 0.0;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    (i < core_count ? core_volume : rim_volume) += cols[i].area_m2 * cols[i].height_m;
  }
  if (rim_volume > 0.0) {
    const double scale = (exact - core_volume) / rim_volume;
    for (std::size_t i = core_count; i < cols.size(); ++i) cols[i].height_m *= scale;
  }
  return cols;
}

}  // namespace wavetank::twin
