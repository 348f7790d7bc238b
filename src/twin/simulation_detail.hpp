#pragma once
// Internal to the Simulation's source files (simulation.cpp, contact_pass.cpp, floe_pass.cpp,
// simulation_order.cpp): the numerical constants more than one part of the Simulation uses, and the
// half kick both the drift loop and the force pass apply. Not a public header.

#include <Eigen/Core>

#include "twin/simulation.hpp"

namespace wavetank::twin {
namespace detail {

// Verlet skin as a fraction of the bounding diameter: rebuilds every few wave-induced strokes.
inline constexpr double kSkinFraction = 0.15;
// Below this many floes (or pairs) a pass runs on one thread: fork/join costs more than it
// saves, and on a shared 2-core machine idle spinning threads slow everyone down.
inline constexpr long kMinParallelItems = 1000;
// A separation certificate proves a pair apart when its gap bound less the closure since
// exceeds kCertifyAbsM + kCertifyRelative x R (R the bounding radius): more than all the
// rounding the proof ignores, each ~1e-15 of the scale it lives on (poses to ~1e3 m, the
// narrow phase's distances and bounds, a step's rotation chord), and far below the gaps that
// pay (millimetres). The spin sums restart with the certificates at least every
// kCertifyRestartSteps steps: a sum then never holds more than 200 chords of at most 2 a each,
// and its additions' rounding (half an ulp, 1.1e-16 of the sum, each; an addition too small
// for the sum would be lost whole) stays below 200 x 1.1e-16 x 400 a ~ 1e-11 a.
inline constexpr double kCertifyAbsM = 1e-9;
inline constexpr double kCertifyRelative = 1e-9;
inline constexpr long kCertifyRestartSteps = 200;

}  // namespace detail

template <bool kAddedMass>
Eigen::Vector3d Simulation::half_kick(long i, double dt) const {
  // dt/2 x the acceleration of floe i: force over the dry mass, or with added mass over the
  // effective mass per direction evaluated with the force (one state: Verlet stays order 2).
  if constexpr (kAddedMass) {
    return 0.5 * dt * floes_.f[i].cwiseProduct(inv_m_[i]);
  } else {
    return 0.5 * dt * inv_mass_ * floes_.f[i];
  }
}

}  // namespace wavetank::twin
