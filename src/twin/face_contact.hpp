#pragma once
// The energy-conserving face-to-face contact of plates (contact.face: join, the scenes' default
// since session 15; contact.face: centroid is the older law of contact_normal.hpp). The felt
// distance G of two plates is one function of their poses: the closest pair's distance D where the
// pair is well apart from parallel, the distance of two reference points in the overlap (the
// midpoint of the centres projected onto each plate) where the plates lie face to face, joined
// smoothly in between:
//
//   G = z_ref - psi(z_ref - D),   psi(s) = s^2 (2 s1 - s) / s1^2 on [0, s1], s beyond,
//
// with z_ref the mean of the two reference points' distances to the other core (>= D: they lie
// on the cores). The join's length s1 = c o D / (o + D), o = reach - z_ref the overlap at the
// references, grows with the load as a compliant plate's touching region does and closes as
// the cores come to touch (crossed cores feel their penetration depth alone,
// core_penetration.hpp). The normal force k (reach - G) acts through G's exact gradient (a force
// and a torque on each plate), so with the spring the contact is one potential, k/2 (reach -
// G)^2, and makes no work; a stack of parallel plates carries its load through the reference
// points (no rocking on a rim; a load off the references tilts the plate until the force point
// is under it), and a plate tilted so that the drop from the references to the closest pair is
// s1 or more feels the closest pair alone, as a rigid plate touches (docs/twin.md "The
// face-to-face contact, session 14").

#include "twin/contact_normal.hpp"
#include "twin/shapes.hpp"

namespace wavetank::twin {

/// The join's length s1 = kFaceJoinPerOverlap x o D / (o + D), o the overlap at the reference
/// points and D the cores' distance: c o for light loads, never more than c D, 0 while the
/// references do not touch or the cores cross. The felt overlap of a tilted pair is at most 4/27 s1
/// below its closest pair's (at a third of the join).
inline constexpr double kFaceJoinPerOverlap = 4.0;

/// The join's contact rocking mode is this much stiffer than the point law's in the step rule
/// (integrator.cpp): a loaded, tilted pair rocks at 0.7-1.7 k R^2 up to 30 mm of overlap and
/// 3.5 k R^2 at 60 mm (measured, docs/twin.md), and thick piles went unstable at 0.4 of the point
/// law's limit, not at 0.3 (a ratio of (0.4 / 0.3)^2 = 1.8 in stiffness); 2 so that the presets'
/// 0.4 is 0.28 of the point law's limit.
inline constexpr double kJoinRockingFactor = 2.0;

/// Whether the join replaces the point law for this shape: plates (a flat core), not spheres.
inline bool join_acts_on(const Shape& shape) {
  return shape.kind != ShapeKind::kSphere && shape.core_half_m > 0.0;
}

/// The face law that acts on a scene's pairs: spheres have no face and keep the point law
/// whatever contact.face says; plates take the scene's. The one answer for the step rule
/// (kJoinRockingFactor) and the run's report (settings.contact_face), so they cannot disagree.
enum class FaceInForce { kPoint, kCentroid, kJoin };
inline FaceInForce face_in_force(const Shape& shape, FaceLaw face) {
  if (!join_acts_on(shape)) return FaceInForce::kPoint;
  return face == FaceLaw::kJoin ? FaceInForce::kJoin : FaceInForce::kCentroid;
}
inline const char* face_in_force_name(FaceInForce f) {
  switch (f) {
    case FaceInForce::kPoint:
      return "point";
    case FaceInForce::kCentroid:
      return "centroid";
    case FaceInForce::kJoin:
      return "join";
  }
  return "point";
}

/// psi of the join for the drop s from the reference distance to D and the join length s1:
/// its value, dpsi/ds and dpsi/ds1.
struct FaceJoin {
  double psi = 0.0, slope = 0.0, per_join = 0.0;
};
FaceJoin face_join(double drop_m, double join_m);

/// Replaces the point law in `g` (touching plates: g.overlap_m = reach - D, the force along
/// g.normal at g.point, the gradient fields set from them) by the felt distance G above: sets
/// g.overlap_m = reach - G, the gradient (push, turn_a, turn_b), g.point between the reference
/// points' midpoint and the closest pair's (for the friction), and g.touching = false with
/// gap_lower_m = 0 when G reaches the reach. Spheres are left alone.
void join_face_contact(const Shape& shape, const Pose& a, const Pose& b, ContactGeometry& g);

}  // namespace wavetank::twin
