#include "twin/buoyancy.hpp"

#include <algorithm>
#include <cmath>

namespace wavetank::twin {
namespace {
// Columns whose vertical extent is below this fraction of their height are treated as
// horizontal slices (a floe standing on its edge): wet if their middle is under water.
constexpr double kFlatColumnFraction = 1e-6;
}  // namespace

WetState wet_state(const Shape& shape, const std::vector<Column>& columns, const Pose& pose,
                   const WaveField& wave, double t) {
  WetState w;
  const bool sphere = shape.kind == ShapeKind::kSphere;
  const Eigen::Matrix3d r = sphere ? Eigen::Matrix3d::Identity() : pose.r;
  const Eigen::Vector3d axis = r.col(2);
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  const LocalSurface surface = wave.local(pose.x.x(), t, shape.bounding_radius_m());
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
