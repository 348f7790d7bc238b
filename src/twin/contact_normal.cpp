#include "twin/contact_normal.hpp"
#include "core/cpu.hpp"
#include "twin/core_penetration.hpp"
#include "twin/face_contact.hpp"
#include "waves/dispersion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wavetank::twin {
namespace {

using waves::kPi;
// Golden-section steps refining the closest pair between two boundary samples: 0.618^22 of
// the sample spacing is 2.5e-5 of it (a micrometre on a 5 cm block), finer than any overlap
// that matters.
constexpr int kRefineSteps = 22;
// Cores closer than this fraction of the margin are treated as intersecting (degenerate).
constexpr double kIntersectFraction = 1e-9;
// Square cores closer than this fraction of the reach take the crossed rule (their sampled
// closest pair is good to ~1e-6 m there, its direction no longer).
constexpr double kSquareHandover = 1e-3;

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
double refine(const Shape& shape, const Relative& rel, double s0, double half_width, double& best_s,
              bool exact) {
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
  const double fm = f(best_s);
  if (!exact) return fm;
  // Within one feature of B's core (face, edge or corner) the squared distance along A's
  // straight edge is a quadratic in s: the parabola through c, the middle and d has its vertex
  // at the exact minimum (the golden section leaves the normal ~1e-4 off next to B's rim;
  // FaceLaw::kJoin's gradient needs it exact).
  const double gc = fc * fc, gm = fm * fm, gd = fd * fd;
  const double num =
      (best_s - c) * (best_s - c) * (gm - gd) - (best_s - d) * (best_s - d) * (gm - gc);
  const double den = (best_s - c) * (gm - gd) - (best_s - d) * (gm - gc);
  if (den != 0.0) {
    const double v = best_s - 0.5 * num / den;
    if (v > lo && v < hi) {
      const double fv = f(v);
      if (fv < fm) {
        best_s = v;
        return fv;
      }
    }
  }
  return fm;
}

// ---- Disc-disc: exact distance between two flat discs of core radius a (docs/twin.md).

constexpr int kRimSamples = 16;
constexpr double kRimSpacing = 2.0 * kPi / kRimSamples;
// Newton on the rim angle stops after a step below this (rad): Newton converges
// quadratically, so the step taken leaves ~1e-18 rad, and the distance is quadratic in the
// angle error at the minimum; at the C1 join of face and rim regions the bracket guards it.
constexpr double kAngleTolerance = 1e-9;
constexpr int kMaxNewtonSteps = 60;  // bisection fallback halves a 2 h bracket to 1e-13 in 43
// A Newton step below this (rad) ends the refinement without evaluating its end point: g there
// is the second-order Taylor value from the iterate the step was taken at. The end point's own
// error is ~ |g''' / (2 g'')| step^2 ~ 1e-14 rad and the Taylor value's |g'''| step^3 / 6 ~
// 1e-22: both below the rounding of g. Only within one region (face or rim: g'' jumps at their
// join, where the bracket takes over as before).
constexpr double kTaylorStep = 1e-7;
// Discs whose axes are within 20 degrees are face to face: the force acts at the pressure
// centroid of the overlap lens; beyond 30 degrees at the closest pair's midpoint (the touching
// region is then a thin strip near it); in between the two blend linearly in cos(tilt), so
// the force point moves continuously with the pose (tested at both ends).
constexpr double kFaceCos = 0.9396926207859084;   // cos 20 degrees
constexpr double kPointCos = 0.8660254037844386;  // cos 30 degrees

// Weight of the lens point against the closest pair's midpoint for axes at cos_ab.
double face_weight(double cos_ab) {
  return std::clamp((std::fabs(cos_ab) - kPointCos) / (kFaceCos - kPointCos), 0.0, 1.0);
}

Eigen::Vector3d lens_point(const Eigen::Vector3d& ca, const Eigen::Vector3d& d,
                           const Eigen::Vector3d& na, const Eigen::Vector3d& nb, double cos_ab,
                           double a, double reach, double overlap, const Eigen::Vector3d& exact,
                           IsaChoice isa);

// The force point: the lens pressure centroid (below) blended with the closest pair's
// midpoint `exact` by face_weight. B's centre is ca + d, cos_ab = na . nb (the slab test's).
Eigen::Vector3d force_point(const Eigen::Vector3d& ca, const Eigen::Vector3d& d,
                            const Eigen::Vector3d& na, const Eigen::Vector3d& nb, double cos_ab,
                            double a, double reach, double overlap, const Eigen::Vector3d& exact,
                            IsaChoice isa) {
  const double w = face_weight(cos_ab);
  if (w <= 0.0) return exact;
  const Eigen::Vector3d lens = lens_point(ca, d, na, nb, cos_ab, a, reach, overlap, exact, isa);
  return w >= 1.0 ? lens : Eigen::Vector3d(w * lens + (1.0 - w) * exact);
}

// cos and sin at the samples kRimSpacing i, i = 0 .. 15 (c, s), and at kRimSpacing j for
// j = -1 .. 16 at index j + 1 (turn_c, turn_s: the angles a search bracket can reach).
struct RimTable {
  double c[kRimSamples], s[kRimSamples];
  double turn_c[kRimSamples + 2], turn_s[kRimSamples + 2];
  RimTable() {
    for (int i = 0; i < kRimSamples; ++i) {
      c[i] = std::cos(kRimSpacing * i);
      s[i] = std::sin(kRimSpacing * i);
    }
    for (int j = -1; j <= kRimSamples; ++j) {
      turn_c[j + 1] = std::cos(kRimSpacing * j);
      turn_s[j + 1] = std::sin(kRimSpacing * j);
    }
  }
};
const RimTable& rim_table() {
  static const RimTable table;
  return table;
}

// The rim of one disc in the other's body frame: q(theta) = t + mc cos(theta) + ms sin(theta).
struct RimCurve {
  Eigen::Vector3d t, mc, ms;
};

// rims[0]: A's rim in B's frame, rims[1]: B's in A's, both of radius a. One relative rotation
// m = R_B^T R_A: A's rim takes its first two columns, B's (R_A^T R_B = m^T) its first two
// rows; each entry is the same three products summed in the same order either way.
void make_rims_baseline(const Pose& pa, const Pose& pb, double a, RimCurve (&rims)[2]) {
  const Eigen::Matrix3d m = pb.r.transpose() * pa.r;
  rims[0].t = pb.r.transpose() * (pa.x - pb.x);
  rims[0].mc = a * m.col(0);
  rims[0].ms = a * m.col(1);
  rims[1].t = pa.r.transpose() * (pb.x - pa.x);
  rims[1].mc = a * m.row(0).transpose();
  rims[1].ms = a * m.row(1).transpose();
}
// The same for AVX: every entry above is a sum over k of rb(k, i) ra(k, j) (or rb(k, i) v_k),
// which Eigen adds as (k0 + k1) + k2; here a row of one rotation times the broadcast entries
// of the other, the three products added in that order, lane by lane: the same bits.
#if defined(__x86_64__) && defined(__GNUC__)
using Double4 = double __attribute__((vector_size(32)));
// scale x sum_k row[k] * w[k], w[k] = ra(k, j) (m's column j), rb(k, i) (its row i) or v_k,
// into out (scale 1 for the offsets: x 1 is exact).
[[gnu::target("avx"), gnu::always_inline]] inline void combine(Eigen::Vector3d& out,
                                                               const Double4 (&row)[3], double w0,
                                                               double w1, double w2, double scale) {
  const Double4 v = scale * ((row[0] * w0 + row[1] * w1) + row[2] * w2);
  out = Eigen::Vector3d(v[0], v[1], v[2]);
}
[[gnu::target("avx")]] void make_rims_avx(const Pose& pa, const Pose& pb, double a,
                                          RimCurve (&rims)[2]) {
  const double* ra = pa.r.data();  // column-major: r(k, j) = r[k + 3 j]
  const double* rb = pb.r.data();
  const Double4 ra_row[3] = {
      {ra[0], ra[3], ra[6], 0.0}, {ra[1], ra[4], ra[7], 0.0}, {ra[2], ra[5], ra[8], 0.0}};
  const Double4 rb_row[3] = {
      {rb[0], rb[3], rb[6], 0.0}, {rb[1], rb[4], rb[7], 0.0}, {rb[2], rb[5], rb[8], 0.0}};
  const Eigen::Vector3d v = pa.x - pb.x, w = pb.x - pa.x;
  combine(rims[0].t, rb_row, v.x(), v.y(), v.z(), 1.0);
  combine(rims[0].mc, rb_row, ra[0], ra[1], ra[2], a);
  combine(rims[0].ms, rb_row, ra[3], ra[4], ra[5], a);
  combine(rims[1].t, ra_row, w.x(), w.y(), w.z(), 1.0);
  combine(rims[1].mc, ra_row, rb[0], rb[1], rb[2], a);
  combine(rims[1].ms, ra_row, rb[3], rb[4], rb[5], a);
}
#else
void make_rims_avx(const Pose& pa, const Pose& pb, double a, RimCurve (&rims)[2]) {
  make_rims_baseline(pa, pb, a, rims);
}
#endif
[[gnu::always_inline]] inline void make_rims(const Pose& pa, const Pose& pb, double a,
                                             RimCurve (&rims)[2],
                                             IsaChoice isa = IsaChoice::kAuto) {
  if (runs_avx(isa)) {
    make_rims_avx(pa, pb, a, rims);
  } else {
    make_rims_baseline(pa, pb, a, rims);
  }
}

// g(theta) = squared distance of the rim point to the disc, with g' and g''. g is C1 (the
// squared distance to a convex set is), piecewise smooth: face region rho <= a, rim region.
struct RimGap {
  double g, d1, d2;
  bool face;  // the rim point lies over the face (rho <= a)
};
[[gnu::always_inline]] inline RimGap rim_gap(const RimCurve& rim, double c, double s, double a) {
  const Eigen::Vector3d q = rim.t + c * rim.mc + s * rim.ms;
  const Eigen::Vector3d dq = c * rim.ms - s * rim.mc;
  const Eigen::Vector3d ddq = rim.t - q;
  const double rho2 = q.x() * q.x() + q.y() * q.y();
  if (rho2 <= a * a) {  // over the face: e = (0, 0, z), Hessian diag(0, 0, 1)
    return {q.z() * q.z(), 2.0 * q.z() * dq.z(), 2.0 * (dq.z() * dq.z() + q.z() * ddq.z()), true};
  }
  const double inv_rho = 1.0 / std::sqrt(rho2);
  const double a_rho = a * inv_rho;
  const double f = 1.0 - a_rho;
  const Eigen::Vector3d e(q.x() * f, q.y() * f, q.z());
  // Hessian of the squared distance: 2 (I - (a / rho)(I_xy - r r^T)).
  const double dxy2 = dq.x() * dq.x() + dq.y() * dq.y();
  const double radial = (q.x() * dq.x() + q.y() * dq.y()) * inv_rho;
  const double quad = dxy2 - a_rho * (dxy2 - radial * radial) + dq.z() * dq.z();
  return {e.squaredNorm(), 2.0 * e.dot(dq), 2.0 * (quad + e.dot(ddq)), false};
}

// An angle with its cosine and sine, no libm call: small turns by angle addition with Taylor
// series; any angle of a search bracket, [-kRimSpacing, 2 pi + kRimSpacing], by angle addition
// from the nearest tabulated multiple of kRimSpacing (|d| <= pi / 16 < 0.2).
struct Angle {
  double theta, c, s;
  Angle(double t, double cos_t, double sin_t) : theta(t), c(cos_t), s(sin_t) {}
  static Angle near_sample(double t) {
    constexpr double kInvSpacing = 1.0 / kRimSpacing;
    // t >= -kRimSpacing - round-off: the truncation of t / spacing + 1.5 > 0 is its floor.
    const int j = std::clamp(static_cast<int>(t * kInvSpacing + 1.5) - 1, -1, kRimSamples);
    const double d = t - kRimSpacing * j;
    // 1 - cos d and sin d to d^12 and d^13: truncation below 0.2^14 / 14! < 2e-21.
    const double d2 = d * d;
    const double h =
        0.5 * d2 *
        (1.0 - d2 * (1.0 / 12.0) *
                   (1.0 - d2 * (1.0 / 30.0) *
                              (1.0 - d2 * (1.0 / 56.0) *
                                         (1.0 - d2 * (1.0 / 90.0) * (1.0 - d2 * (1.0 / 132.0))))));
    const double sd =
        d * (1.0 - d2 * (1.0 / 6.0) *
                       (1.0 - d2 * (1.0 / 20.0) *
                                  (1.0 - d2 * (1.0 / 42.0) *
                                             (1.0 - d2 * (1.0 / 72.0) *
                                                        (1.0 - d2 * (1.0 / 110.0) *
                                                                   (1.0 - d2 * (1.0 / 156.0)))))));
    const RimTable& tab = rim_table();
    const double cj = tab.turn_c[j + 1], sj = tab.turn_s[j + 1];
    return Angle(t, cj - (cj * h + sj * sd), sj - (sj * h - cj * sd));
  }
  void turn_to(double next) {
    const double d = next - theta;
    if (std::fabs(d) >= 1e-2) {
      *this = near_sample(next);
      return;
    }
    // Truncation below d^8 / 8! < 3e-21.
    const double d2 = d * d;
    const double cd = 1.0 - 0.5 * d2 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0));
    const double sd = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)));
    const double c2 = c * cd - s * sd;
    s = s * cd + c * sd;
    c = c2;
    theta = next;
  }
};

// Safeguarded Newton on g'(theta) = 0 in [lo, hi] from `start`; `best_g`, `best` (the
// sample the bracket was built on) are replaced by any better point seen. Returns the last
// iterate (evaluated, or the end of a Newton step below kTaylorStep with its Taylor value;
// near the minimum g is flat to round-off over ~1e-9 rad, so `best` is any point of that
// flat, the last iterate the one Newton converged on).
Angle refine_rim(const RimCurve& rim, double a, double lo, double hi, double start, double& best_g,
                 Angle& best) {
  Angle x = Angle::near_sample(start);
  Angle last = x;
  for (int it = 0; it < kMaxNewtonSteps; ++it) {
    const RimGap r = rim_gap(rim, x.c, x.s, a);
    last = x;
    if (r.g < best_g) {
      best_g = r.g;
      best = x;
    }
    if (r.d1 == 0.0) break;
    (r.d1 > 0.0 ? hi : lo) = x.theta;
    // Flat: even a straight descent over the whole bracket would gain less than 1e-13 g.
    if (std::fabs(r.d1) * (hi - lo) <= 1e-13 * r.g) break;
    double next = r.d2 > 0.0 ? x.theta - r.d1 / r.d2 : 0.5 * (lo + hi);
    bool newton = r.d2 > 0.0;
    if (!(next > lo && next < hi)) {
      next = 0.5 * (lo + hi);
      newton = false;
    }
    const double step = next - x.theta;
    const bool done = std::fabs(step) < kAngleTolerance;
    x.turn_to(next);
    if (newton && std::fabs(step) < kTaylorStep) {
      const double qx = rim.t.x() + x.c * rim.mc.x() + x.s * rim.ms.x();
      const double qy = rim.t.y() + x.c * rim.mc.y() + x.s * rim.ms.y();
      if ((qx * qx + qy * qy <= a * a) == r.face) {
        // (g >= 0: at a piercing point, g = 0, the value may round below.)
        const double g = std::max(0.0, r.g + step * (r.d1 + 0.5 * step * r.d2));
        last = x;
        if (g < best_g) {
          best_g = g;
          best = x;
        }
        break;
      }
    }
    if (done || hi - lo < kAngleTolerance) {
      const double g = rim_gap(rim, x.c, x.s, a).g;
      last = x;
      if (g < best_g) {
        best_g = g;
        best = x;
      }
      break;
    }
  }
  return last;
}

struct RimBest {
  double f = std::numeric_limits<double>::infinity();  // distance of the best rim point
  double c = 1.0, s = 0.0;                             // its rim angle's cosine and sine
  int rim = -1;                                        // which rim holds it
  // The last Newton iterate of the refinement that found it (no closer than f).
  double last_c = 1.0, last_s = 0.0;
};

// Proven lower bounds on the discs' core distance that the search met where it pruned, for
// the gap certificate of a pair found apart (ContactGeometry::gap_lower_m): `pair` bounds the
// whole pair (pair_lower_bound), rim[k] the distance of rim k alone to the other disc (the
// pair's distance is the smaller rim's: the closest pair has a point on a rim). 0: unknown.
struct ApartBounds {
  double pair = 0.0;
  double rim[2] = {0.0, 0.0};
  double core_distance() const { return std::max(pair, std::min(rim[0], rim[1])); }
};

// Height of the rim over the other disc's plane: z(theta) = tz + amp (ux cos + uy sin)(theta).
struct RimHeight {
  double tz, amp, ux = 1.0, uy = 0.0;
  explicit RimHeight(const RimCurve& rim)
      : tz(rim.t.z()), amp(std::sqrt(rim.mc.z() * rim.mc.z() + rim.ms.z() * rim.ms.z())) {
    if (amp > 0.0) {
      ux = rim.mc.z() / amp;
      uy = rim.ms.z() / amp;
    }
  }
  // Lower bound of |z| over the whole rim (0 if the rim crosses the plane), and of z^2.
  double min_z() const { return std::max(0.0, std::fabs(tz) - amp); }
  double min_z2() const {
    const double m = min_z();
    return m * m;
  }
};

// The 16 samples g (squared distance to the flat disc of radius a in the body x-y plane) and
// z of a rim. Branch-free: e = max(rho - a, 0) is 0 over the face (rho2 <= a^2 gives
// sqrt(rho2) <= sqrt(fl(a^2)) = a, correctly rounded sqrt), so g = z^2 + e^2 has the bits of
// the two-branch form; GCC vectorises the loop (sqrt without errno: CMakeLists.txt).
[[gnu::always_inline]] inline void rim_samples(const RimCurve& rim, double a, double* __restrict g,
                                               double* __restrict z) {
  const RimTable& tab = rim_table();
  const double tx = rim.t.x(), ty = rim.t.y(), tz = rim.t.z();
  const double cx = rim.mc.x(), cy = rim.mc.y(), cz = rim.mc.z();
  const double sx = rim.ms.x(), sy = rim.ms.y(), sz = rim.ms.z();
  for (int i = 0; i < kRimSamples; ++i) {
    const double x = tx + tab.c[i] * cx + tab.s[i] * sx;
    const double y = ty + tab.c[i] * cy + tab.s[i] * sy;
    const double zi = tz + tab.c[i] * cz + tab.s[i] * sz;
    const double e = std::max(std::sqrt(x * x + y * y) - a, 0.0);
    z[i] = zi;
    g[i] = zi * zi + e * e;
  }
}

// The same loop for the baseline x86-64 (SSE2: two samples per instruction) and for AVX
// (four), chosen once at run time; element-wise IEEE operations only (no FMA: ISO C++ mode
// does not contract), so both give the same bits.
void sample_rim_baseline(const RimCurve& rim, double a, double* g, double* z) {
  rim_samples(rim, a, g, z);
}
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
[[gnu::target("avx")]] void sample_rim_avx(const RimCurve& rim, double a, double* g, double* z) {
  rim_samples(rim, a, g, z);
}
#else
void sample_rim_avx(const RimCurve& rim, double a, double* g, double* z) {
  rim_samples(rim, a, g, z);
}
#endif

void sample_rim(const RimCurve& rim, double a, double* g, double* z, IsaChoice isa) {
  if (runs_avx(isa)) {
    sample_rim_avx(rim, a, g, z);
  } else {
    sample_rim_baseline(rim, a, g, z);
  }
}

// The direction (cos, sin) of the rim point nearest the other disc's plane: against the
// height's phase; for a rim parallel to the plane (amp at round-off) and off it any point over
// the face is that near, so take the one nearest the other disc's axis.
void nearest_rim_direction(const RimCurve& rim, const RimHeight& height, double a, double& ec,
                           double& es) {
  const double side = height.tz > 0.0 ? -1.0 : 1.0;
  ec = side * height.ux;
  es = side * height.uy;
  if (height.amp <= 1e-15 * a && height.min_z2() > 0.0) {
    const double pc = -rim.t.dot(rim.mc), ps = -rim.t.dot(rim.ms);
    const double len = std::sqrt(pc * pc + ps * ps);
    ec = len > 0.0 ? pc / len : 1.0;
    es = len > 0.0 ? ps / len : 0.0;
  }
}

// Closed form: if the rim stays on one side of the other disc's plane and its point nearest
// that plane lies over the face, that point is the exact minimum over the rim (g = z^2 there,
// its lower bound), and more: it is the distance between the two discs. (A linear function
// on a disc has its minimum on the rim, so every point of this rim's disc is at least |z| from
// the other disc's plane, in which every point of the other disc lies: no pair comes closer.)
// Sets best and returns true when it applies; the rims then need no search at all.
// A rim's height over the other disc's plane and its direction nearest that plane, once per
// rim for the closed form and the search.
struct RimFrame {
  RimHeight height;
  double ec, es;
  RimFrame(const RimCurve& rim, double a) : height(rim) {
    nearest_rim_direction(rim, height, a, ec, es);
  }
};

[[gnu::always_inline]] inline bool rim_closed_form(const RimCurve& rim, const RimFrame& frame,
                                                   int id, double a, RimBest& best) {
  if (!(frame.height.min_z2() > 0.0)) return false;
  const double ec = frame.ec, es = frame.es;
  const Eigen::Vector3d q = rim.t + ec * rim.mc + es * rim.ms;
  if (q.x() * q.x() + q.y() * q.y() > a * a) return false;
  best = {std::fabs(q.z()), ec, es, id, ec, es};
  return true;
}

// Lower bound of g over one sample interval (width h = kRimSpacing) from its lower end gl to
// its upper end gh. g is C1, and wherever defined g'' = q'^T H q' + 2 e . q'' <= 2 a^2 + 2 a f
// (H, the Hessian of the squared distance to the disc, has eigenvalues in [0, 2]; |q'| = |q''|
// = a) with f <= sqrt(gh) + a h / 2 on the interval (f is a-Lipschitz in the angle). So g lies
// above the chord minus the parabola (M / 2) s (h - s), M = 2 a (a + sup f), whose least value
// over the interval is gl - max(0, M h / 2 - (gh - gl) / h)^2 / (2 M). M is raised by 1e-6 and
// the bound lowered by 1e-12 gh: far more than the rounding of the samples.
double interval_lower_bound(double gl, double gh, double a) {
  constexpr double kH = kRimSpacing;
  const double m = 2.0 * a * (a + std::sqrt(gh) + 0.5 * a * kH) * (1.0 + 1e-6);
  const double slope = 0.5 * m * kH - (gh - gl) / kH;
  return (slope > 0.0 ? gl - slope * slope / (2.0 * m) : gl) - 1e-12 * gh;
}

// A lower bound of the two discs' distance from one rim point x = q(theta) (cosine c, sine s)
// and its closest point y on the other disc. The distance |p - y'| over the two discs is
// convex and y is the projection of x on a convex set, so |p - y'| >= f + n . (p - x) for all
// p, y' (n = (x - y) / f); over x's disc p - x = rho u - a r (u in its plane, rho <= a), so no
// pair comes closer than f - a (|n_in_plane| + n_r), n_r along x's outward radial r. With
// e = x - y, e . (a r) = a f n_r and e . dq = a f n_t: f - (sqrt(er^2 + et^2) + er) / f.
[[gnu::always_inline]] inline double pair_lower_bound(const RimCurve& rim, double a, double c,
                                                      double s) {
  const Eigen::Vector3d radial = c * rim.mc + s * rim.ms;  // a r
  const Eigen::Vector3d q = rim.t + radial;
  const Eigen::Vector3d dq = c * rim.ms - s * rim.mc;  // a t
  const double rho2 = q.x() * q.x() + q.y() * q.y();
  const double k = rho2 <= a * a ? 0.0 : 1.0 - a / std::sqrt(rho2);
  const Eigen::Vector3d e(q.x() * k, q.y() * k, q.z());
  const double f = std::sqrt(e.squaredNorm());
  if (!(f > 0.0)) return 0.0;
  const double er = e.dot(radial), et = e.dot(dq);
  return f - (std::sqrt(er * er + et * et) + er) / f;
}

// Closest point of a rim to the other disc if it can beat min(cutoff, best.f); updates best.
// For rims whose closed form (above) does not apply:
// 1. g >= z^2 >= (|tz| - amp)^2 everywhere: if that bound cannot win, nothing to do.
// 2. Otherwise 16 samples; every discrete local minimum whose bracket (one sample either side)
//    could still win - by the Lipschitz bound (the distance changes by at most a per radian
//    along the rim), by the curvature bound (interval_lower_bound on both sides) and by the
//    bracket's least z^2 - is refined by safeguarded Newton.
// Returns true when the least sample's pair_lower_bound proves the two discs no closer than
// the cutoff (then neither rim needs a search: the pair does not touch). Every bound it prunes
// the whole rim (or pair) by goes to `bounds`.
bool search_rim(const RimCurve& rim, const RimFrame& frame, int id, double a, double cutoff,
                RimBest& best, ApartBounds& bounds, IsaChoice isa) {
  const RimHeight& height = frame.height;
  const double lb = height.min_z2();
  const double beat = std::min(cutoff, best.f);
  if (lb >= beat * beat) {
    bounds.rim[id] = height.min_z();
    return false;
  }
  const double ec = frame.ec, es = frame.es;
  double g[kRimSamples], z[kRimSamples];
  sample_rim(rim, a, g, z, isa);
  const int least = static_cast<int>(std::min_element(g, g + kRimSamples) - g);
  const double min_g = g[least];
  const RimTable& tab = rim_table();
  // The least sample's whole-pair bound, when computed (at most once: here or at the end).
  bool least_bounded = false;
  if (min_g >= beat * beat) {
    const double bound = pair_lower_bound(rim, a, tab.c[least], tab.s[least]);
    bounds.pair = std::max(bounds.pair, bound);
    least_bounded = true;
    if (bound >= cutoff) return true;  // the pair is apart
    if (bound >= beat) return false;   // nothing on this rim can beat best
  }
  // Every rim point is within half a spacing of a sample, and the distance is a-Lipschitz in
  // the angle.
  const double lipschitz = std::sqrt(min_g) - 0.5 * a * kRimSpacing;
  if (lipschitz >= beat) {
    bounds.rim[id] = lipschitz;
    return false;
  }
  int order[kRimSamples];
  int count = 0;
  for (int i = 0; i < kRimSamples; ++i) {
    const double prev = g[(i + kRimSamples - 1) % kRimSamples], next = g[(i + 1) % kRimSamples];
    if (g[i] <= prev && g[i] < next) order[count++] = i;
  }
  if (count == 0) {  // constant over the rim (concentric, parallel): any sample is a minimum
    order[count++] = 0;
  }
  std::sort(order, order + count, [&](int x, int y) { return g[x] < g[y]; });
  const double cos_spacing = tab.c[1];
  for (int k = 0; k < count; ++k) {
    const int i = order[k];
    const double limit = std::min(cutoff, best.f);
    if (std::sqrt(g[i]) - a * kRimSpacing >= limit) break;  // sorted: no later one can win
    const int im = (i + kRimSamples - 1) % kRimSamples, ip = (i + 1) % kRimSamples;
    const double lower =
        std::min(interval_lower_bound(g[i], g[im], a), interval_lower_bound(g[i], g[ip], a));
    if (lower >= limit * limit) continue;
    // Least z^2 over the bracket (one sample either side): 0 if z changes sign, else the
    // smaller end, or the sinusoid's extreme nearer the plane if it lies inside.
    double zmin = z[im] * z[ip] <= 0.0 ? 0.0 : std::min(std::fabs(z[im]), std::fabs(z[ip]));
    if (zmin > 0.0 && ec * tab.c[i] + es * tab.s[i] >= cos_spacing) {
      zmin = std::max(0.0, std::fabs(height.tz) - height.amp);
    }
    if (zmin >= limit) continue;
    // Start at the vertex of the parabola through the three samples.
    const double gm = g[im], gp = g[ip];
    const double curv = gm - 2.0 * g[i] + gp;
    const double shift = curv > 0.0 ? std::clamp(0.5 * kRimSpacing * (gm - gp) / curv,
                                                 -0.5 * kRimSpacing, 0.5 * kRimSpacing)
                                    : 0.0;
    const double theta0 = kRimSpacing * i;
    Angle at(theta0, tab.c[i], tab.s[i]);
    double gi = g[i];
    const Angle last =
        refine_rim(rim, a, theta0 - kRimSpacing, theta0 + kRimSpacing, theta0 + shift, gi, at);
    const double f = std::sqrt(gi);
    if (f < best.f) best = {f, at.c, at.s, id, last.c, last.s};
  }
  // Nothing found anywhere yet (every candidate pruned at the cutoff): the least sample's
  // whole-pair bound is the certificate's (the pair is then apart, no refinement to bound);
  // already in `bounds` when the samples' test above computed it.
  if (best.rim < 0 && !least_bounded) {
    bounds.pair = std::max(bounds.pair, pair_lower_bound(rim, a, tab.c[least], tab.s[least]));
  }
  return false;
}

// Is the best pair of a rim search within 1e-13 of the discs' distance, so that the other
// rim need not be searched? pair_lower_bound at the refinement's last Newton iterate x (its g
// evaluated or, at a Taylor end, estimated, so best.f is at most its distance; it has the
// tangent residual Newton left, while best's own point may lie anywhere on the ~1e-9 rad where
// g is flat to round-off)
// bounds every pair of the two discs: if it is within 1e-13 of best.f, or beyond the cutoff
// (the pair is apart), the second search could gain nothing that matters. Where the other
// disc's point lies outside x's rim or across its face (n_r <= 0) the bound's gap is
// a n_t^2 / (2 |n_r|) to first order: second order in Newton's residual.
bool rim_pair_is_closest(const RimCurve& rim, double a, double cutoff, const RimBest& best) {
  const double bound = pair_lower_bound(rim, a, best.last_c, best.last_s);
  return bound >= std::min(cutoff, (1.0 - 1e-13) * best.f);
}

// The distance between two discs' cores from their rims (first the one that may come
// closer, so its result prunes the other's search, or settles the distance by itself).
void closest_rims(const RimCurve (&rims)[2], const RimFrame (&frames)[2], int first, double a,
                  double cutoff, RimBest& best, ApartBounds& bounds,
                  IsaChoice isa = IsaChoice::kAuto) {
  const int second = 1 - first;
  if (rim_closed_form(rims[first], frames[first], first, a, best)) return;
  if (rim_closed_form(rims[second], frames[second], second, a, best)) return;
  if (search_rim(rims[first], frames[first], first, a, cutoff, best, bounds, isa)) return;
  if (best.rim == first && rim_pair_is_closest(rims[first], a, cutoff, best)) return;
  search_rim(rims[second], frames[second], second, a, cutoff, best, bounds, isa);
}

// Do the two flat discs (centres ca, cb, unit normals na, nb, radius a) intersect? Exact: both
// meet the planes' common line in chords, and the chords overlap; parallel planes: coplanar
// within `coplanar_m` with overlapping circles.
bool discs_intersect(const Eigen::Vector3d& d, const Eigen::Vector3d& na, const Eigen::Vector3d& nb,
                     double a, double coplanar_m) {
  const Eigen::Vector3d l = na.cross(nb);
  const double sin2 = l.squaredNorm();
  if (sin2 < 1e-18) {
    const double h = d.dot(na);
    return std::fabs(h) <= coplanar_m && (d - h * na).squaredNorm() <= 4.0 * a * a;
  }
  // A point of the common line, relative to ca: p0 = (nb . d)(nb - c na) / sin^2.
  const double c = na.dot(nb);
  const Eigen::Vector3d p0 = (nb.dot(d) / sin2) * (nb - c * na);
  const Eigen::Vector3d lu = l / std::sqrt(sin2);
  const double ta = -p0.dot(lu), tb = (d - p0).dot(lu);
  const double da2 = p0.squaredNorm() - ta * ta, db2 = (d - p0).squaredNorm() - tb * tb;
  if (da2 > a * a || db2 > a * a) return false;
  return std::fabs(ta - tb) <= std::sqrt(a * a - da2) + std::sqrt(a * a - db2);
}

// ---- The lens quadrature's strips (lens_point below).

// The 5-point Gauss nodes x = 0, +-0.5384693, +-0.9061798 in psi = (pi / 2) x: weights times
// pi / 2 (dt = T cos(psi) dpsi), sin and cos of psi.
constexpr double kHalfPiW[5] = {0.5 * kPi * 0.2369268850561891, 0.5 * kPi * 0.4786286704993665,
                                0.5 * kPi * 0.5688888888888889, 0.5 * kPi * 0.4786286704993665,
                                0.5 * kPi * 0.2369268850561891};
constexpr double kSinPsi[5] = {-0.9891603345918137, -0.7485188432979580, 0.0, 0.7485188432979580,
                               0.9891603345918137};
constexpr double kCosPsi[5] = {0.1468394785819229, 0.6631135206191221, 1.0, 0.6631135206191221,
                               0.1468394785819229};

// One strip per node: its length len, the pressure p0 - gt t at s = 0 and its slope g = |gs|
// along s (1 / g as inv_g, infinite at g = 0), falls_on the sign of s where it falls.
struct LensStrips {
  double half_width = 0.0, len[5] = {}, p0 = 0.0, gt = 0.0, g = 0.0, inv_g = 0.0, falls_on = 1.0;
};
struct LensSums {
  double w, wp, wps, wpt, p_max;  // sum_w, sum_wp, sum_wps, sum_wpt and the deepest pressure
};

// What node i adds to each sum, for one node (V = double) or four (V = four doubles, GCC's
// vector extension: the same IEEE operation lane by lane). min(len, x) and max(x, y) as
// std::min and std::max evaluate them ((x < len) ? x : len, (x < y) ? y : x), so NaN and ties
// select the same operand in both.
template <class V>
struct StripTerms {
  V w_len, wp, wps, wpt, deepest;
};
template <class V>
[[gnu::always_inline]] inline StripTerms<V> strip_terms(const LensStrips& in, V t, V w, V len) {
  constexpr double kThird = 1.0 / 3.0;
  const V zero{};  // +0 in every lane
  const double g = in.g;
  const V p_t = in.p0 - in.gt * t;  // pressure at s = 0 on this strip
  const auto positive = p_t > 0.0;
  // Falling half-line: [0, hf].
  const V to_zero = p_t * in.inv_g;
  const V hf = positive ? (to_zero < len ? to_zero : len) : zero;
  const V hf2 = hf * hf;
  const V i0_f = p_t * hf - 0.5 * g * hf2;
  const V i1_f = 0.5 * p_t * hf2 - kThird * g * (hf2 * hf);
  // Rising half-line: [lr, len] (empty when lr = len).
  const V from_zero = -p_t * in.inv_g;
  const V lr = positive ? zero : (from_zero < len ? from_zero : len);
  const V lr2 = lr * lr, len2 = len * len;
  const V i0_r = p_t * (len - lr) + 0.5 * g * (len2 - lr2);
  const V i1_r = 0.5 * p_t * (len2 - lr2) + kThird * g * (len2 * len - lr2 * lr);
  const V at_hf = hf > 0.0 ? p_t : zero, at_len = len > lr ? p_t + g * len : zero;
  const V i0 = i0_f + i0_r;
  return {2.0 * w * len, w * i0, w * in.falls_on * (i1_f - i1_r), w * t * i0,
          at_hf < at_len ? at_len : at_hf};
}

// The sums over the five nodes in node order (each sum's additions in the loop's order, the
// deepest pressure as the running std::max): node by node for the baseline x86-64, nodes 0-3
// as four lanes and node 4 alone for AVX (chosen once at run time); the same bits.
[[gnu::always_inline]] inline void add_node(LensSums& s, double w_len, double wp, double wps,
                                            double wpt, double deepest) {
  s.w += w_len;
  s.wp += wp;
  s.wps += wps;
  s.wpt += wpt;
  s.p_max = std::max(s.p_max, deepest);
}
[[gnu::always_inline]] inline StripTerms<double> node_terms(const LensStrips& in, int i) {
  return strip_terms<double>(in, in.half_width * kSinPsi[i],
                             kHalfPiW[i] * in.half_width * kCosPsi[i], in.len[i]);
}
LensSums lens_sums_baseline(const LensStrips& in) {
  LensSums s{0.0, 0.0, 0.0, 0.0, 0.0};
#pragma GCC unroll 5
  for (int i = 0; i < 5; ++i) {
    const StripTerms<double> n = node_terms(in, i);
    add_node(s, n.w_len, n.wp, n.wps, n.wpt, n.deepest);
  }
  return s;
}
#if defined(__x86_64__) && defined(__GNUC__)
[[gnu::target("avx")]] LensSums lens_sums_avx(const LensStrips& in) {
  const double hw = in.half_width;
  const Double4 t = {hw * kSinPsi[0], hw * kSinPsi[1], hw * kSinPsi[2], hw * kSinPsi[3]};
  const Double4 w = Double4{kHalfPiW[0], kHalfPiW[1], kHalfPiW[2], kHalfPiW[3]} * hw *
                    Double4{kCosPsi[0], kCosPsi[1], kCosPsi[2], kCosPsi[3]};
  const Double4 len = {in.len[0], in.len[1], in.len[2], in.len[3]};
  const StripTerms<Double4> v = strip_terms<Double4>(in, t, w, len);
  LensSums s{0.0, 0.0, 0.0, 0.0, 0.0};
  for (int i = 0; i < 4; ++i) add_node(s, v.w_len[i], v.wp[i], v.wps[i], v.wpt[i], v.deepest[i]);
  const StripTerms<double> n = node_terms(in, 4);
  add_node(s, n.w_len, n.wp, n.wps, n.wpt, n.deepest);
  return s;
}
#else
LensSums lens_sums_avx(const LensStrips& in) { return lens_sums_baseline(in); }
#endif
LensSums lens_sums(const LensStrips& in, IsaChoice isa) {
  return runs_avx(isa) ? lens_sums_avx(in) : lens_sums_baseline(in);
}

// Near-parallel discs: the pressure centroid of the overlap lens of the two circles (projected
// on the mid-plane), pressure = reach - local gap between the two planes (linear across the
// lens, clipped at zero), by Gauss quadrature on the lens' two circular segments; blended with
// the exact closest pair's midpoint `exact` so the point moves continuously as the touching
// region shrinks onto it. Closed forms throughout: one reciprocal per quantity (the bisector's
// length, the centre distance, the two planes' slopes, the pressure slope, the total), the
// reach test on the squared distance, the strip lengths of the symmetric nodes once (the
// middle one is a - dist / 2 exactly) and each strip's two half-lines branch-free.
Eigen::Vector3d lens_point(const Eigen::Vector3d& ca, const Eigen::Vector3d& d,
                           const Eigen::Vector3d& na, const Eigen::Vector3d& nb, double cos_ab,
                           double a, double reach, double overlap, const Eigen::Vector3d& exact,
                           IsaChoice isa) {
  // The unit bisector of the axes, oriented from A towards B: one square root, one division.
  Eigen::Vector3d n = cos_ab >= 0.0 ? Eigen::Vector3d(na + nb) : Eigen::Vector3d(na - nb);
  const double orient = d.dot(n) < 0.0 ? -1.0 : 1.0;
  n *= orient / std::sqrt(n.squaredNorm());
  const Eigen::Vector3d in_plane = d - d.dot(n) * n;
  const double dist2 = in_plane.squaredNorm();
  if (dist2 >= 4.0 * a * a) return exact;
  const double dist = std::sqrt(dist2);
  Eigen::Vector3d u;
  if (dist > 1e-12 * a) {
    u = in_plane * (1.0 / dist);
  } else {  // concentric: any in-plane direction
    u = n.cross(std::fabs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
    u.normalize();
  }
  const Eigen::Vector3d v = n.cross(u);
  // Position of plane P along n above the mid-plane point m0 + s u + t v (m0 = ca + d / 2):
  // lambda_P = ((c_P - m0) . n_P - s u . n_P - t v . n_P) / (n . n_P), c_B - m0 = d / 2 =
  // -(c_A - m0); both reciprocals from one division.
  const double n_a = n.dot(na), n_b = n.dot(nb);
  const double inv_ab = 1.0 / (n_a * n_b);
  const double ina = n_b * inv_ab, inb = n_a * inv_ab;
  const double g0 = 0.5 * (d.dot(nb) * inb + d.dot(na) * ina);
  const double gs = u.dot(na) * ina - u.dot(nb) * inb;
  const double gt = v.dot(na) * ina - v.dot(nb) * inb;
  // The lens is two circular segments back to back (s > 0 cut from A's circle, s < 0 from
  // B's). Strips at fixed t in [-T, T], T = sqrt(a^2 - dist^2 / 4) the lens' half width; on
  // each, s runs over [0, sqrt(a^2 - t^2) - dist / 2] and the clipped linear pressure is
  // integrated exactly; across the strips 5-point Gauss in psi, t = T sin(psi) (the strip
  // length is smooth in psi even for the full disc, dist = 0). Nodes are constants: no trig.
  LensStrips in;
  in.half_width = std::sqrt(std::max(0.0, a * a - 0.25 * dist2));
  const double half_dist = 0.5 * dist;
  // Strip lengths at the nodes, symmetric about t = 0; at t = 0 it is a - dist / 2 (> 0).
  for (int i = 0; i < 2; ++i) {
    const double t = in.half_width * kSinPsi[i];
    in.len[i] = std::max(0.0, std::sqrt(std::max(0.0, a * a - t * t)) - half_dist);
  }
  in.len[2] = a - half_dist;
  in.len[3] = in.len[1];
  in.len[4] = in.len[0];
  // Along a strip the pressure is p_t -+ g sigma, sigma = |s|, g = |gs|: on the half-line where
  // it falls it is positive on [0, min(len, p_t / g)] (p_t > 0), on the other where it rises
  // on [max(0, -p_t / g), len]; g = 0 takes both half-lines whole when p_t > 0.
  in.g = std::fabs(gs);
  in.inv_g = in.g > 0.0 ? 1.0 / in.g : std::numeric_limits<double>::infinity();
  in.falls_on = gs >= 0.0 ? 1.0 : -1.0;  // the sign of s where the pressure falls
  in.p0 = reach - g0;
  in.gt = gt;
  const LensSums sums = lens_sums(in, isa);
  const double sum_w = sums.w, sum_wp = sums.wp, sum_wps = sums.wps, sum_wpt = sums.wpt;
  const double p_max = sums.p_max;  // deepest point the strips reach
  // The exact closest pair as one more strip's worth of area, weighted by how much deeper it
  // is than the deepest point the strips reach: zero when they resolve it (parallel discs:
  // uniform pressure), dominant when the touching region falls between strips; continuous.
  const double w_exact = sum_w * 0.1 * std::max(0.0, overlap - p_max);
  const double total = sum_wp + w_exact;
  if (!(total > 0.0)) return exact;
  const Eigen::Vector3d m0 = ca + 0.5 * d;
  return m0 + (sum_wps * u + sum_wpt * v + w_exact * (exact - m0)) * (1.0 / total);
}

// Crossed cores (or cores too close for their closest pair to give a normal): the felt overlap
// is reach + the penetration depth, along its direction (continuous with reach - distance as
// the cores first touch, and one potential, so the contact makes no work: docs/twin.md
// "Crossed cores"); the force acts at the shape's point for the midpoint of the cores' two
// extreme points along it.
template <class ForcePoint>
ContactGeometry crossed_contact(const CorePenetration& pen, double reach, ForcePoint&& point) {
  ContactGeometry g;
  g.touching = true;
  g.normal = pen.normal;
  g.overlap_m = reach + pen.depth_m;
  g.crossed = pen.depth_m > 0.0;
  g.point = point(Eigen::Vector3d(0.5 * (pen.on_a + pen.on_b)), g.overlap_m);
  return g;
}

// `exact`: the force at the closest pair's midpoint (or the crossed rule's point), not the lens.
ContactGeometry disc_contact(const Shape& shape, const Pose& a, const Pose& b, IsaChoice isa,
                             bool exact) {
  ContactGeometry g;
  const double r = shape.core_half_m, reach = 2.0 * shape.margin_m;
  const Eigen::Vector3d d = b.x - a.x;
  const Eigen::Vector3d na = a.r.col(2), nb = b.r.col(2);
  const double cos_ab = na.dot(nb);
  // Slabs: B's core spans d . na +- r |sin| along A's axis, and vice versa.
  const double spread = r * std::sqrt(std::max(0.0, 1.0 - cos_ab * cos_ab));
  const double ha = std::fabs(d.dot(na)), hb = std::fabs(d.dot(nb));
  if (ha - spread >= reach || hb - spread >= reach) {
    // The gap bound with the spread from sin^2 raised by 4e-15: the rounding of 1 - cos^2
    // (cos_ab is within 3 ulp of the unit axes' true cosine) is below that, and its square
    // root near parallel axes (sin^2 ~ 1e-16 -> sin ~ 1e-8) must not make the bound optimistic.
    const double safe = r * std::sqrt(std::max(0.0, 1.0 - cos_ab * cos_ab) + 4e-15);
    g.gap_lower_m = std::max(0.0, std::max(ha, hb) - safe - reach);
    return g;
  }
  RimCurve rims[2];
  make_rims(a, b, r, rims, isa);
  const RimFrame frames[2] = {RimFrame(rims[0], r), RimFrame(rims[1], r)};
  RimBest best;
  ApartBounds bounds;
  // The rim that may come closer first, so its result prunes the other's search.
  const int first = frames[0].height.min_z2() <= frames[1].height.min_z2() ? 0 : 1;
  closest_rims(rims, frames, first, r, reach, best, bounds, isa);
  // Crossing cores are at distance 0, which a rim reaches where it pierces the other disc; but
  // where the rim dips only a little below the other's face, between two piercings, its
  // samples may straddle both and Newton stop at the dip's bottom (a local maximum of the
  // distance, which it reports): so every pair the search finds within reach takes the exact
  // crossing test (docs/twin.md "Crossed cores").
  if (best.rim < 0 || !(best.f < reach)) {
    // Apart: the bounds the search pruned by, and from the best pair found (the closed form's
    // point or a refinement's last iterate) pair_lower_bound, which bounds the whole pair
    // (tight to second order in Newton's residual when it is the closest pair).
    double core = bounds.core_distance();
    if (best.rim >= 0) {
      core = std::max(core, pair_lower_bound(rims[best.rim], r, best.last_c, best.last_s));
    }
    g.gap_lower_m = std::max(0.0, core - reach);
    return g;
  }
  // Crossed, or touching cores (their pair gives no normal): the crossed rule (at depth ~ -dist).
  if (best.f <= kIntersectFraction * shape.margin_m ||
      discs_intersect(d, na, nb, r, kIntersectFraction * shape.margin_m)) {
    return crossed_contact(
        disc_core_penetration(r, a, b), reach, [&](const Eigen::Vector3d& at, double overlap) {
          return exact ? at : force_point(a.x, d, na, nb, cos_ab, r, reach, overlap, at, isa);
        });
  }
  const bool on_a = best.rim == 0;
  const double dist = best.f;
  const Pose& p = on_a ? a : b;
  const Pose& q = on_a ? b : a;
  const Eigen::Vector3d on_p = p.x + p.r * Eigen::Vector3d(r * best.c, r * best.s, 0.0);
  const Eigen::Vector3d on_q = distance_to_core(shape, q, on_p).on_core;
  g.touching = true;
  g.overlap_m = reach - dist;
  const Eigen::Vector3d n_pq = (on_q - on_p) / dist;
  g.normal = on_a ? n_pq : Eigen::Vector3d(-n_pq);
  const Eigen::Vector3d pair_mid = 0.5 * (on_p + on_q);
  g.point =
      exact ? pair_mid : force_point(a.x, d, na, nb, cos_ab, r, reach, g.overlap_m, pair_mid, isa);
  return g;
}

}  // namespace

PointCore distance_to_core(const Shape& shape, const Pose& body, const Eigen::Vector3d& p) {
  const Eigen::Vector3d local = body.r.transpose() * (p - body.x);
  const Eigen::Vector3d q = body.x + body.r * closest_on_core(shape, local);
  return {(p - q).norm(), q};
}

CorePair disc_core_distance(const Shape& shape, const Pose& a, const Pose& b) {
  CorePair out;
  const double r = shape.core_half_m;
  const Eigen::Vector3d d = b.x - a.x;
  if (discs_intersect(d, a.r.col(2), b.r.col(2), r, 0.0)) {
    out.intersecting = true;
    out.distance_m = 0.0;
    out.on_a = out.on_b = a.x + 0.5 * d;
    return out;
  }
  RimCurve rims[2];
  make_rims(a, b, r, rims);
  const RimFrame frames[2] = {RimFrame(rims[0], r), RimFrame(rims[1], r)};
  RimBest best;
  ApartBounds bounds;  // unused: the search runs to the end
  const double inf = std::numeric_limits<double>::infinity();
  closest_rims(rims, frames, 0, r, inf, best, bounds);
  const bool on_a = best.rim == 0;
  const Pose& p = on_a ? a : b;
  const Pose& q = on_a ? b : a;
  const Eigen::Vector3d on_p = p.x + p.r * Eigen::Vector3d(r * best.c, r * best.s, 0.0);
  const Eigen::Vector3d on_q = distance_to_core(shape, q, on_p).on_core;
  out.distance_m = best.f;
  out.on_a = on_a ? on_p : on_q;
  out.on_b = on_a ? on_q : on_p;
  return out;
}

Eigen::Vector3d disc_force_point(const Eigen::Vector3d& ca, const Eigen::Vector3d& d,
                                 const Eigen::Vector3d& na, const Eigen::Vector3d& nb, double a,
                                 double reach, double overlap, const Eigen::Vector3d& exact,
                                 IsaChoice isa) {
  return force_point(ca, d, na, nb, na.dot(nb), a, reach, overlap, exact, isa);
}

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

double NormalLaw::force(double felt, double approach, double m_eff) const {
  const double c = 2.0 * damping_ratio * std::sqrt(stiffness_n_per_m * m_eff);
  return stiffness_n_per_m * felt + c * approach;
}

namespace {

// The closest pair's geometry with the force point of FaceLaw::kCentroid, or with `exact` the
// closest pair's own (closest_contact).
ContactGeometry point_contact(const Shape& shape, const std::vector<Eigen::Vector3d>& samples,
                              const Pose& a, const Pose& b, IsaChoice isa, bool exact) {
  if (shape.kind == ShapeKind::kDisc && shape.core_half_m > 0.0) {
    return disc_contact(shape, a, b, isa, exact);
  }
  ContactGeometry g;
  const double reach = 2.0 * shape.margin_m;
  if (shape.kind == ShapeKind::kSphere || shape.core_half_m <= 0.0) {
    const Eigen::Vector3d d = b.x - a.x;
    const double dist = d.norm();
    if (dist >= reach) {
      g.gap_lower_m = dist - reach;
      return g;
    }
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
        const double gap = std::fabs(d.dot(u)) - (ext[axis] + other);
        if (gap > 0.0) {  // the boxes hold the rounded shapes: at least this far apart
          g.gap_lower_m = gap;
          return g;
        }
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
  if (best >= reach + 0.5 * spacing) {
    g.gap_lower_m = best - 0.5 * spacing - reach;
    return g;
  }
  const double sampled_lower = best - 0.5 * spacing;
  const Pose& p = best_side == 0 ? a : b;
  const Pose& q = best_side == 0 ? b : a;
  const double s0 = period * best_index / n;
  double s = s0;
  const double refined = refine(shape, rel[best_side], s0, period / n, s, exact);
  Eigen::Vector3d on_p, on_q;
  if (refined < best) {
    on_p = p.x + p.r * core_boundary_point(shape, s);
    best = refined;
  } else {
    on_p = p.x + p.r * samples[best_index];
  }
  on_q = distance_to_core(shape, q, on_p).on_core;
  if (best >= reach) {
    g.gap_lower_m = std::max(0.0, sampled_lower - reach);
    return g;
  }
  g.touching = true;
  // Crossed cores (the overlap along every direction positive; exact, from the zonotope's
  // facets), or cores within kSquareHandover of the reach of each other, where the sampled pair's
  // refinement error (~2.5e-5 of a sample spacing) would turn its normal: as crossed discs.
  // Crossed cores overlap along both plates' normals (facet normals of A - B), so a pair
  // separated along one (a stacked pair's usual case) is not searched.
  auto along_normal = [&](const Pose& p, const Pose& q) {
    const Eigen::Vector3d n = p.r.col(2);
    const double spread =
        shape.core_half_m * (std::fabs(q.r.col(0).dot(n)) + std::fabs(q.r.col(1).dot(n)));
    return spread - std::fabs((q.x - p.x).dot(n));
  };
  const bool near = best <= kSquareHandover * reach;
  CorePenetration pen;
  pen.depth_m = -std::numeric_limits<double>::infinity();
  if (near || (along_normal(a, b) > 0.0 && along_normal(b, a) > 0.0)) {
    pen = square_core_penetration(shape.core_half_m, a, b);
  }
  // The force at the overlap-weighted centroid of the touching samples and the exact point.
  auto centroid = [&](const Eigen::Vector3d& exact_point, double overlap) {
    return exact ? exact_point
                 : Eigen::Vector3d((weighted + overlap * exact_point) / (weight + overlap));
  };
  if (pen.depth_m > 0.0 || near) return crossed_contact(pen, reach, centroid);
  g.overlap_m = reach - best;
  const Eigen::Vector3d n_pq = (on_q - on_p) / best;
  g.normal = best_side == 0 ? n_pq : Eigen::Vector3d(-n_pq);
  g.point = centroid(0.5 * (on_p + on_q), g.overlap_m);
  return g;
}

}  // namespace

ContactGeometry closest_contact(const Shape& shape, const std::vector<Eigen::Vector3d>& samples,
                                const Pose& a, const Pose& b, IsaChoice isa) {
  ContactGeometry g = point_contact(shape, samples, a, b, isa, true);
  if (!g.touching) return g;
  g.push = g.normal;
  g.turn_a = (g.point - a.x).cross(-g.normal);
  g.turn_b = (g.point - b.x).cross(g.normal);
  return g;
}

ContactGeometry contact_between(const Shape& shape, const std::vector<Eigen::Vector3d>& samples,
                                const Pose& a, const Pose& b, IsaChoice isa, FaceLaw face) {
  if (face == FaceLaw::kCentroid) return point_contact(shape, samples, a, b, isa, false);
  ContactGeometry g = closest_contact(shape, samples, a, b, isa);
  join_face_contact(shape, a, b, g);
  return g;
}

}  // namespace wavetank::twin
