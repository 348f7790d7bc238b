#include "twin/buoyancy.hpp"

#include <algorithm>
#include <cmath>

namespace wavetank::twin {
namespace {
// Columns whose vertical extent is below this fraction of their height are treated as
// horizontal slices (a floe standing on its edge): wet if their middle is under water.
constexpr double kFlatColumnFraction = 1e-6;
// Dry-floe bound margin, relative to the lengths involved: covers the rounding of the column
// ends (a few ulps of |x|) and the local surface's series error (< 3e-10 of the amplitude).
constexpr double kDryMargin = 1e-9;
}  // namespace

ColumnExtent column_extent(const std::vector<Column>& columns) {
  ColumnExtent e;
  for (const Column& c : columns) {
    e.radial_m = std::max(e.radial_m, std::sqrt(c.u_m * c.u_m + c.v_m * c.v_m));
    e.half_height_m = std::max(e.half_height_m, 0.5 * c.height_m);
  }
  return e;
}

bool above_surface(const ColumnExtent& extent, const Eigen::Vector3d& centre, double axis_z,
                   const LocalSurface& surface) {
  // A column end is x + u r0 + v r1 +- h/2 axis: its height is at least z - radial |(r0z, r1z)|
  // - h/2 |axis_z| (Cauchy-Schwarz; r0z^2 + r1z^2 + axis_z^2 = 1), and it lies within `radial`
  // of x horizontally, where the surface is at most eta(x) + radial x the slope bound (A k for a
  // linear wave, plus the attenuation's and the second order's share: LocalSurface::slope_bound).
  const double az = std::fabs(axis_z);
  const double lowest = centre.z() - extent.radial_m * std::sqrt(std::max(0.0, 1.0 - az * az)) -
                        extent.half_height_m * az;
  const double a = std::fabs(surface.amplitude_m);
  const double highest = surface.elevation(centre.x()) + surface.slope_bound() * extent.radial_m;
  const double margin =
      kDryMargin * (std::fabs(centre.x()) + std::fabs(centre.z()) + a + extent.radial_m);
  return lowest > highest + margin;
}

WetState wet_state(const Shape& shape, const std::vector<Column>& columns, const Pose& pose,
                   const WaveField& wave, double t, const ColumnExtent* extent) {
  WetState w;
  const bool sphere = shape.kind == ShapeKind::kSphere;
  const Eigen::Matrix3d r = sphere ? Eigen::Matrix3d::Identity() : pose.r;
  const Eigen::Vector3d axis = r.col(2);
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  const LocalSurface surface = wave.local(pose.x.x(), t, shape.bounding_radius_m());
  if (extent && above_surface(*extent, pose.x, axis.z(), surface)) {
    w.centre = pose.x;
    return w;
  }
  for (const Column& c : columns) {
    const Eigen::Vector3d mid = pose.x + c.u_m * r.col(0) + c.v_m * r.col(1);
    const Eigen::Vector3d half = 0.5 * c.height_m * axis;
    Eigen::Vector3d bottom = mid - half, top = mid + half;
    if (top.z() < bottom.z()) std::swap(top, bottom);
    const double eta = surface.elevation(mid.x());
    if (bottom.z() >= eta) continue;
    const double span = top.z() - bottom.z();
    double fraction = 1.0;
    if (span > kFlatColumnFraction * c.height_m) {
      fraction = std::min(1.0, (eta - bottom.z()) / span);
    } else if (mid.z() >= eta) {
      continue;
    }
    const double v = c.area_m2 * c.height_m * fraction;
    w.volume_m3 += v;
    w.wetted_area_m2 += c.area_m2;
    moment += v * (bottom + 0.5 * fraction * (top - bottom));
  }
  if (w.volume_m3 > 0.0) {
    w.centre = moment / w.volume_m3;
    w.water = wave.kinematics(w.centre.x(), w.centre.z(), t);
  } else {
    w.centre = pose.x;
  }
  return w;
}

HydroLoad buoyancy_load(const WetState& wet, const Pose& pose, double rho, double g,
                        bool froude_krylov) {
  HydroLoad load;
  if (wet.volume_m3 <= 0.0) return load;
  Eigen::Vector3d accel(0.0, 0.0, g);
  if (froude_krylov) {
    accel.x() += wet.water.ax_m_per_s2;
    accel.z() += wet.water.az_m_per_s2;
  }
  load.force = rho * wet.volume_m3 * accel;
  load.torque = (wet.centre - pose.x).cross(load.force);
  return load;
}

}  // namespace wavetank::twin
