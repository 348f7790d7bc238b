#pragma once
// Normal contact between two floes of the same shape: the exact distance between the swept
// cores gives the normal and overlap (discs: rim-angle minimisation of the closed-form
// point-to-disc distance, face-to-face pairs at the overlap lens' pressure centroid; squares:
// sampled boundary + 1-D refinement, the overlap-weighted centroid of all touching boundary
// samples), so face-to-face stacks get the right torques. Linear spring-dashpot law with the
// damping from the restitution coefficient.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <vector>

#include "core/cpu.hpp"
#include "twin/shapes.hpp"

namespace wavetank::twin {

struct Pose {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();  // body -> world
};

struct ContactGeometry {
  bool touching = false;
  double overlap_m = 0.0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, from A towards B
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // world point where the force acts
  /// FaceLaw::kJoin only (face_contact.hpp): the exact gradient of the felt distance G = reach -
  /// overlap_m over the poses (the normal spring's potential is k/2 overlap_m^2): dG/dx_B
  /// (= -dG/dx_A) and dG/dtheta of A and of B about their centres. A normal force f acts as
  /// f push on B, -f push on A and torques f turn_a, f turn_b; the approach speed is
  /// -(push . (v_B - v_A) + turn_a . w_A + turn_b . w_B); `point` is then where the tangential
  /// force acts. For a force along `normal` at `point`: push = normal, turn_b = (point - x_B) x
  /// normal.
  Eigen::Vector3d push = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d turn_a = Eigen::Vector3d::Zero(), turn_b = Eigen::Vector3d::Zero();
  /// The cores cross (plates): overlap_m is reach + their penetration depth (core_penetration.hpp).
  bool crossed = false;
  /// Not touching: a proven lower bound (>= 0, up to the rounding of the poses' arithmetic,
  /// ~1e-15 of the floe size) on the gap, the distance between the two rounded shapes (core
  /// distance less twice the margin); 0 when the exit that found the pair apart proves no
  /// more. The contact pass's separation certificates start from it (docs/twin.md). 0 when
  /// touching.
  double gap_lower_m = 0.0;
};

using ::wavetank::IsaChoice;  // core/cpu.hpp, for the ISA arguments below

/// The disc narrow phase's vector kernels (the two rim curves from the poses, the lens
/// quadrature's strips) take `isa` (core/cpu.hpp IsaChoice: AVX where the CPU has it, or the
/// baseline x86-64 code; the same bits, tested).

/// How face-to-face plates carry their force (scene key `contact.face`, docs/twin.md "The
/// face-to-face contact"): kCentroid, the closest pair's overlap at the overlap's centroid (the
/// lens' pressure centroid for discs, the touching samples' for squares; not one potential:
/// tilted landings gain or lose energy); kJoin, the scenes' default since session 15, the felt
/// distance of face_contact.hpp through its exact gradient (one potential; its stiffer rocking
/// is in the step rule, kJoinRockingFactor).
enum class FaceLaw { kCentroid, kJoin };

/// Geometry of the contact between floes A and B. `samples` are core_boundary_samples(shape)
/// (used by squares; discs have their own exact path and ignore them). `face` defaults to the
/// centroid law here (the geometry tests' law); scenes default to kJoin (scene.hpp).
ContactGeometry contact_between(const Shape& shape, const std::vector<Eigen::Vector3d>& samples,
                                const Pose& a, const Pose& b, IsaChoice isa = IsaChoice::kAuto,
                                FaceLaw face = FaceLaw::kCentroid);

/// The closest pair's contact alone: overlap_m = reach - the cores' distance (crossed: reach +
/// their penetration depth), the force along the normal at the pair's midpoint (the crossed
/// rule's point for crossed cores), its gradient fields set; the squares' pair refined to the
/// exact minimum. What FaceLaw::kJoin starts from.
ContactGeometry closest_contact(const Shape& shape, const std::vector<Eigen::Vector3d>& samples,
                                const Pose& a, const Pose& b, IsaChoice isa = IsaChoice::kAuto);

/// Distance from a world point to a body's core and the core's closest point (world).
struct PointCore {
  double distance;
  Eigen::Vector3d on_core;
};
PointCore distance_to_core(const Shape& shape, const Pose& body, const Eigen::Vector3d& p);

/// Closest pair of two disc cores (flat discs of radius shape.core_half_m), world frame.
struct CorePair {
  bool intersecting = false;  // the cores cross or touch: distance 0, on_a = on_b = midpoint
  double distance_m = 0.0;
  Eigen::Vector3d on_a = Eigen::Vector3d::Zero(), on_b = Eigen::Vector3d::Zero();
};

/// Exact distance between the cores of two discs (any poses): the closest pair has a point on
/// one rim, so it is the smaller of the two 1-D minimisations over a rim angle of the
/// closed-form point-to-disc distance (closed form when the rim's point nearest the other
/// plane lies over its face: that is then the discs' distance and no rim is searched; else 16
/// samples, every candidate minimum the bounds do not rule out refined by safeguarded Newton).
/// The same search contact_between uses for discs (docs/twin.md).
CorePair disc_core_distance(const Shape& shape, const Pose& a, const Pose& b);

/// Where the normal force of two touching discs acts (B's centre ca + d, unit axes na, nb, core
/// radius a, reach = twice the margin, the pair's overlap and the midpoint `exact` of its
/// closest pair): with the axes within 20 degrees the pressure centroid of the overlap lens,
/// beyond 30 degrees `exact`, blended linearly in cos(tilt) between (docs/twin.md). The point
/// contact_between gives discs; exposed for the tests.
Eigen::Vector3d disc_force_point(const Eigen::Vector3d& ca, const Eigen::Vector3d& d,
                                 const Eigen::Vector3d& na, const Eigen::Vector3d& nb, double a,
                                 double reach, double overlap, const Eigen::Vector3d& exact,
                                 IsaChoice isa = IsaChoice::kAuto);

/// How far any point within radius_m of a body's centre moves when the body turns about it
/// from orientation q_old to q_new (unit quaternions, either sign): the rotation's chord
/// 2 R |sin(theta / 2)| = 2 R |vec(q_new conj(q_old))| (the separation certificates' spin).
inline double rotation_chord_m(const Eigen::Quaterniond& q_new, const Eigen::Quaterniond& q_old,
                               double radius_m) {
  const Eigen::Vector3d v1 = q_new.vec(), v0 = q_old.vec();
  const Eigen::Vector3d v = q_old.w() * v1 - q_new.w() * v0 - v1.cross(v0);
  return 2.0 * radius_m * std::sqrt(v.squaredNorm());
}

/// Damping ratio of a linear spring-dashpot giving restitution e:
/// zeta = -ln e / sqrt(pi^2 + ln^2 e) (1 for e = 0).
double damping_ratio_from_restitution(double restitution);

/// Stiffness giving a binary collision of duration `collision_time_s` between bodies of
/// effective mass `effective_mass_kg` at damping ratio `zeta`.
double stiffness_from_collision_time(double collision_time_s, double effective_mass_kg,
                                     double zeta);

/// The spawn allowance: a pair whose floes were placed overlapping by more than this fraction of
/// the floe thickness feels this much until it first comes within it, so spawned overlaps
/// separate gently instead of being shot apart. Every other contact feels its whole overlap
/// (the paper's linear law): a cap on dynamic contacts let a loaded pile's floes pass through
/// each other (docs/twin.md "Contact law"). Crossed cores feel reach + their penetration depth
/// (core_penetration.hpp), more than this.
inline constexpr double kOverlapCapFraction = 0.2;

struct NormalLaw {
  double stiffness_n_per_m = 0.0;
  double damping_ratio = 0.0;
  /// Scalar normal force (positive repulsive) for the felt overlap and approach speed (the
  /// felt overlap is the overlap, or the spawn allowance for a spawned pair); the dashpot uses
  /// c = 2 zeta sqrt(k m_eff). It may pull briefly at the end of a contact, as the analytic
  /// spring-dashpot whose restitution is e does.
  double force(double felt_overlap_m, double approach_speed_m_per_s,
               double effective_mass_kg) const;
};

}  // namespace wavetank::twin
