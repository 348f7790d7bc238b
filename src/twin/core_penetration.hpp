#pragma once
// The penetration depth of two crossed plate cores (flat discs or flat squares): how far, and
// along which direction, one must move to take them apart. The contact law uses it when the
// cores cross, so the felt overlap is reach + depth, continuous with reach - distance at the
// moment the cores first touch, and the force along the depth's direction derives from one
// potential (k / 2 (reach - signed distance)^2): no energy is made when cores cross
// (docs/twin.md "Crossed cores").

#include <Eigen/Core>

namespace wavetank::twin {

struct Pose;

/// The least overlap of the two cores' projections over all directions: depth_m =
/// min over unit n of (max_{x in A} x . n - min_{y in B} y . n). Positive when the cores cross
/// (then it is their penetration depth), minus the largest separation over the directions
/// searched when they are apart (their distance, for discs). `normal` is the minimising n,
/// unit, from A towards B (moving B by depth_m along it takes the cores apart); `on_a` is A's
/// point farthest along it and `on_b` B's point least far (where the force acts: their
/// midpoint). Where a core's extreme set along n is a face or an edge, its point is taken
/// facing the other's.
struct CorePenetration {
  double depth_m = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d on_a = Eigen::Vector3d::Zero(), on_b = Eigen::Vector3d::Zero();
};

/// Flat disc cores of radius `core_radius_m` in the poses' body x-y planes. The overlap along n
/// is r (|n x a| + |n x b|) - d . n (a, b the axes, d = B's centre - A's): smooth but at n = +-a,
/// +-b, where a core's extreme set is its face. Its minimum: the four face directions, exactly,
/// and the best of 256 directions spread over the sphere refined by safeguarded Newton on the
/// sphere (analytic gradient and Hessian), the least of all.
CorePenetration disc_core_penetration(double core_radius_m, const Pose& a, const Pose& b);

/// Flat square cores of half side `core_half_m`: A - B is a zonotope of the four edge
/// directions, so the overlap along n is least at one of its facet normals (the cross products
/// of two edge directions) when the cores cross: exact, from those (and, for near-parallel
/// plates, the in-plane edge normals).
CorePenetration square_core_penetration(double core_half_m, const Pose& a, const Pose& b);

}  // namespace wavetank::twin
