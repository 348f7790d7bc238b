#include "twin/buoyancy.hpp"
#include "core/cpu.hpp"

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

// The surface at x: inline for a plain linear wave (the same value as elevation()).
double elevation_at(const LocalSurface& surface, double x_m) {
  return surface.plain() ? surface.plain_elevation(x_m) : surface.elevation(x_m);
}
}  // namespace

ColumnExtent column_extent(const std::vector<Column>& columns) {
  ColumnExtent e;
  for (const Column& c : columns) {
    e.radial_m = std::max(e.radial_m, std::sqrt(c.u_m * c.u_m + c.v_m * c.v_m));
    e.half_height_m = std::max(e.half_height_m, 0.5 * c.height_m);
  }
  return e;
}

namespace {

struct SurfaceBounds {
  bool dry = false;        // every column end above the surface
  bool submerged = false;  // every column end below it
};

SurfaceBounds surface_bounds(const ColumnExtent& extent, const Eigen::Vector3d& centre,
                             double axis_z, const LocalSurface& surface) {
  // A column end is x + u r0 + v r1 +- h/2 axis: its height is within radial |(r0z, r1z)| +
  // h/2 |axis_z| of z (Cauchy-Schwarz; r0z^2 + r1z^2 + axis_z^2 = 1), and it lies within
  // `radial` of x horizontally, where the surface is within radial x the slope bound of eta(x)
  // (A k for a linear wave, plus the attenuation's and the second order's share:
  // LocalSurface::slope_bound).
  const double az = std::fabs(axis_z);
  const double tilt_reach = extent.radial_m * std::sqrt(std::max(0.0, 1.0 - az * az));
  const double half = extent.half_height_m * az;
  const double lowest_end = centre.z() - tilt_reach - half;
  const double highest_end = centre.z() + tilt_reach + half;
  const double a = std::fabs(surface.amplitude_m);
  const double eta = elevation_at(surface, centre.x());
  const double slope_reach = surface.slope_bound() * extent.radial_m;
  const double margin =
      kDryMargin * (std::fabs(centre.x()) + std::fabs(centre.z()) + a + extent.radial_m);
  SurfaceBounds b;
  b.dry = lowest_end > eta + slope_reach + margin;
  b.submerged = highest_end < eta - slope_reach - margin;
  return b;
}

}  // namespace

bool above_surface(const ColumnExtent& extent, const Eigen::Vector3d& centre, double axis_z,
                   const LocalSurface& surface) {
  return surface_bounds(extent, centre, axis_z, surface).dry;
}

bool below_surface(const ColumnExtent& extent, const Eigen::Vector3d& centre, double axis_z,
                   const LocalSurface& surface) {
  return surface_bounds(extent, centre, axis_z, surface).submerged;
}

ColumnArrays::ColumnArrays(const std::vector<Column>& columns) {
  for (const Column& c : columns) {
    u_m.push_back(c.u_m);
    v_m.push_back(c.v_m);
    area_m2.push_back(c.area_m2);
    half_height_m.push_back(0.5 * c.height_m);
    height_m.push_back(c.height_m);
    volume_m3.push_back(c.area_m2 * c.height_m);
  }
}

WetState wet_state(const Shape& shape, const std::vector<Column>& columns, const Pose& pose,
                   const WaveField& wave, double t, const ColumnExtent* extent) {
  return wet_state(shape, ColumnArrays(columns), pose, wave, t, extent);
}

namespace {

// Columns per block of the column loop: its per-column results live on the stack.
constexpr std::size_t kColumnBlock = 32;

// One column's share of the quadrature: submerged volume (0 if dry), wetted area (0 if dry)
// and the world point whose volume-weighted mean is the centre of buoyancy.
struct ColumnBlock {
  double volume[kColumnBlock], area[kColumnBlock];
  double x[kColumnBlock], y[kColumnBlock], z[kColumnBlock];
};

// How the column loop finds the surface over a column: inline (LocalSurface::plain()), by
// LocalSurface::elevation, or not at all (the floe is under water: below_surface).
enum class SurfaceAt { kPlain, kGeneral, kAbove };

// Columns [first, first + count) of a floe at (x0, r): branch-free, so the compiler can
// vectorise it.
template <SurfaceAt kSurface>
[[gnu::always_inline]] inline void column_block(const ColumnArrays& cols, std::size_t first,
                                                std::size_t count, const Eigen::Vector3d& x0,
                                                const Eigen::Matrix3d& r,
                                                const LocalSurface& surface, ColumnBlock& out) {
  const double cx = x0.x(), cy = x0.y(), cz = x0.z();
  const double r00 = r(0, 0), r10 = r(1, 0), r20 = r(2, 0);
  const double r01 = r(0, 1), r11 = r(1, 1), r21 = r(2, 1);
  const double ax = r(0, 2), ay = r(1, 2), az = r(2, 2);
  const double* u = cols.u_m.data() + first;
  const double* v = cols.v_m.data() + first;
  const double* hh = cols.half_height_m.data() + first;
  const double* h = cols.height_m.data() + first;
  const double* vol = cols.volume_m3.data() + first;
  const double* area = cols.area_m2.data() + first;
  for (std::size_t j = 0; j < count; ++j) {
    const double mx = cx + u[j] * r00 + v[j] * r01;
    const double my = cy + u[j] * r10 + v[j] * r11;
    const double mz = cz + u[j] * r20 + v[j] * r21;
    const double hx = hh[j] * ax, hy = hh[j] * ay, hz = hh[j] * az;
    // The column's ends, the lower one first.
    const double bz0 = mz - hz, tz0 = mz + hz;
    const bool flip = tz0 < bz0;
    const double bx = flip ? mx + hx : mx - hx, tx = flip ? mx - hx : mx + hx;
    const double by = flip ? my + hy : my - hy, ty = flip ? my - hy : my + hy;
    const double bz = flip ? tz0 : bz0, tz = flip ? bz0 : tz0;
    double fraction = 1.0, wet = 1.0;  // kAbove: every column is whole under water
    if constexpr (kSurface != SurfaceAt::kAbove) {
      const double eta =
          kSurface == SurfaceAt::kPlain ? surface.plain_elevation(mx) : surface.elevation(mx);
      const double span = tz - bz;
      // A column lying flat (vertical extent below kFlatColumnFraction of its height) is a
      // horizontal slice: wet, whole, if its middle is under water.
      const bool upright = span > kFlatColumnFraction * h[j];
      const double q = (eta - bz) / span;
      fraction = upright ? (q < 1.0 ? q : 1.0) : 1.0;
      // 1 if wet, else 0 (a product, not a branch: dry columns add exact zeros to the sums).
      const bool bottom_under = !(bz >= eta), middle_under = !(mz >= eta);
      wet = bottom_under & (upright | middle_under) ? 1.0 : 0.0;
    }
    out.volume[j] = vol[j] * fraction * wet;
    out.area[j] = area[j] * wet;
    const double half_fraction = 0.5 * fraction;
    out.x[j] = bx + half_fraction * (tx - bx);
    out.y[j] = by + half_fraction * (ty - by);
    out.z[j] = bz + half_fraction * (tz - bz);
  }
}

// The quadrature's sums: submerged volume, wetted area, volume moments.
struct ColumnSums {
  double volume = 0.0, wetted = 0.0, mx = 0.0, my = 0.0, mz = 0.0;
};

// Per column in blocks, then the sums in column order (dry columns add exact zeros).
template <SurfaceAt kSurface>
[[gnu::always_inline]] inline ColumnSums column_sums(const ColumnArrays& cols,
                                                     const Eigen::Vector3d& x0,
                                                     const Eigen::Matrix3d& r,
                                                     const LocalSurface& surface) {
  ColumnSums sum;
  ColumnBlock block;
  for (std::size_t first = 0; first < cols.size(); first += kColumnBlock) {
    const std::size_t count = std::min(kColumnBlock, cols.size() - first);
    column_block<kSurface>(cols, first, count, x0, r, surface, block);
    for (std::size_t j = 0; j < count; ++j) {
      const double v = block.volume[j];
      sum.volume += v;
      sum.wetted += block.area[j];
      sum.mx += v * block.x[j];
      sum.my += v * block.y[j];
      sum.mz += v * block.z[j];
    }
  }
  return sum;
}

[[gnu::always_inline]] inline ColumnSums column_sums(const ColumnArrays& cols,
                                                     const Eigen::Vector3d& x0,
                                                     const Eigen::Matrix3d& r,
                                                     const LocalSurface& surface, SurfaceAt at) {
  switch (at) {
    case SurfaceAt::kAbove:
      return column_sums<SurfaceAt::kAbove>(cols, x0, r, surface);
    case SurfaceAt::kPlain:
      return column_sums<SurfaceAt::kPlain>(cols, x0, r, surface);
    case SurfaceAt::kGeneral:
      break;
  }
  return column_sums<SurfaceAt::kGeneral>(cols, x0, r, surface);
}

// The same code compiled twice: for the baseline x86-64 (SSE2: two columns per instruction)
// and for AVX (four), chosen once at run time. The column loop has only element-wise IEEE
// operations (+, -, x, /, compares, selects; no FMA: ISO C++ mode does not contract), so both
// give the same bits (tested: Hydrostatics.AvxColumnLoopIsBitwiseTheBaseline).
ColumnSums column_sums_baseline(const ColumnArrays& cols, const Eigen::Vector3d& x0,
                                const Eigen::Matrix3d& r, const LocalSurface& surface,
                                SurfaceAt at) {
  return column_sums(cols, x0, r, surface, at);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
[[gnu::target("avx")]] ColumnSums column_sums_avx(const ColumnArrays& cols,
                                                  const Eigen::Vector3d& x0,
                                                  const Eigen::Matrix3d& r,
                                                  const LocalSurface& surface, SurfaceAt at) {
  return column_sums(cols, x0, r, surface, at);
}
#else
ColumnSums column_sums_avx(const ColumnArrays& cols, const Eigen::Vector3d& x0,
                           const Eigen::Matrix3d& r, const LocalSurface& surface, SurfaceAt at) {
  return column_sums(cols, x0, r, surface, at);
}
#endif

}  // namespace

bool column_loop_has_avx() { return cpu_has_avx(); }

WetState wet_state(const Shape& shape, const ColumnArrays& cols, const Pose& pose,
                   const WaveField& wave, double t, const ColumnExtent* extent) {
  return wet_state(shape, cols, pose, wave, wave.instant(t), extent);
}

WetState wet_state(const Shape& shape, const ColumnArrays& cols, const Pose& pose,
                   const WaveField& wave, const WaveInstant& now, const ColumnExtent* extent) {
  return wet_state(IsaChoice::kAuto, shape, cols, pose, wave, now, extent);
}

WetState wet_state(IsaChoice isa, const Shape& shape, const ColumnArrays& cols, const Pose& pose,
                   const WaveField& wave, const WaveInstant& now, const ColumnExtent* extent) {
  WetState w;
  const bool sphere = shape.kind == ShapeKind::kSphere;
  const Eigen::Matrix3d r = sphere ? Eigen::Matrix3d::Identity() : pose.r;
  const LocalSurface surface = wave.local(pose.x.x(), now, shape.bounding_radius_m());
  const SurfaceBounds bounds =
      extent ? surface_bounds(*extent, pose.x, r(2, 2), surface) : SurfaceBounds{};
  if (bounds.dry) {
    w.centre = pose.x;
    return w;
  }
  const SurfaceAt at = bounds.submerged
                           ? SurfaceAt::kAbove
                           : (surface.plain() ? SurfaceAt::kPlain : SurfaceAt::kGeneral);
  const bool avx = runs_avx(isa);
  const ColumnSums sums = avx ? column_sums_avx(cols, pose.x, r, surface, at)
                              : column_sums_baseline(cols, pose.x, r, surface, at);
  const double volume = sums.volume, wetted = sums.wetted;
  const double mx = sums.mx, my = sums.my, mz = sums.mz;
  w.volume_m3 = volume;
  w.wetted_area_m2 = wetted;
  if (volume > 0.0) {
    w.centre = Eigen::Vector3d(mx, my, mz) / volume;
    // The centre lies within the floe's reach of the surface's reference: its phase by angle
    // addition (no libm call).
    w.water = wave.kinematics_near(surface, w.centre.x(), w.centre.z(), now);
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
