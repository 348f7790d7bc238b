#pragma once
// The closed set of floe shapes: sphere, rounded disc (a flat disc swept by a sphere of radius
// d/2) and rounded square plate (a flat square swept likewise). Each is a "core" (point, flat
// disc, flat square in the body x-y plane) plus a margin radius. Exact mass and inertia, the
// exact distance from a point to the core, and a footprint quadrature for the water forces.

#include <Eigen/Core>

#include <vector>

namespace wavetank::twin {

enum class ShapeKind { kSphere, kDisc, kSquare };

struct Shape {
  ShapeKind kind = ShapeKind::kSquare;
  double core_half_m =
      0.0;                // disc: core radius R - d/2; square: core half side L/2 - d/2; sphere: 0
  double margin_m = 0.0;  // sphere radius, or d/2 for the plates

  /// From the outer size (diameter or side) and the thickness (ignored for a sphere).
  static Shape make(ShapeKind kind, double size_m, double thickness_m);
  double thickness_m() const { return 2.0 * margin_m; }
  /// Largest distance from the centre to the surface (for the broad phase).
  double bounding_radius_m() const;
  /// Largest distance from the centre to the surface along the unit vector `body_dir` (body
  /// frame): the solid's support function (the far feeder's room in the cover).
  double support_m(const Eigen::Vector3d& body_dir) const;
  /// Area of the footprint (projection on the core plane).
  double footprint_area_m2() const;
};

struct MassProperties {
  double volume_m3 = 0.0;
  double mass_kg = 0.0;
  double inertia_axial_kg_m2 = 0.0;    // about the body z axis (normal to the core)
  double inertia_lateral_kg_m2 = 0.0;  // about body x and y (equal for all three shapes)
};

/// Exact volume and inertia of the swept solid (closed form: core slab + half-cylinder rims or
/// half-torus + sphere corners, see shapes.cpp).
MassProperties mass_properties(const Shape& shape, double density_kg_m3);

/// Closest point of the core to a point given in the body frame (both in the body frame).
Eigen::Vector3d closest_on_core(const Shape& shape, const Eigen::Vector3d& p_body);

/// Points on the core's boundary (body frame) for the contact manifold and the search start.
/// Sphere: its centre. Disc: `count` points on the core circle. Square: corners and edge points.
std::vector<Eigen::Vector3d> core_boundary_samples(const Shape& shape, int count);

/// Point of the core boundary at curve parameter s (disc: angle; square: perimeter position in
/// [0, 8 a)), used to refine the closest pair between samples.
Eigen::Vector3d core_boundary_point(const Shape& shape, double s);
/// Total length of the boundary parameter range (disc 2 pi, square 8 a).
double core_boundary_period(const Shape& shape);

/// One column of the footprint: body-frame (u, v), area weight and full column height.
struct Column {
  double u_m = 0.0, v_m = 0.0;
  double area_m2 = 0.0;
  double height_m = 0.0;  // thickness of the solid along the body axis at (u, v)
};

/// Footprint quadrature with `n` Gauss points per direction in each region (core and rim).
/// Sum of area_m2 x height_m equals the volume to round-off when n >= 3 (tested).
std::vector<Column> footprint_columns(const Shape& shape, int n);

}  // namespace wavetank::twin
