#pragma once
// The near feeder (supply.feeder.follow: pile, docs/scenes.md): instead of simulating the long
// single-layer free drift from the far feed line to the pile, the line stays a gap upwave of
// the rafted zone's front and the clock starts at the time the far feeder's cover would have
// reached the near line, t0 = (barrier - gap - x_feed) / V, with V the free drift; rows enter
// at the times and places the far feeder's settled stream (C0, moving at V) crosses the line.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

#include "twin/scene.hpp"

namespace wavetank::twin {

/// Feeder checks per wave period (simulate()). The near feeder's count does not depend on it
/// (a due row enters at the next check); the far feeder's does (docs/twin.md).
constexpr int kFeedChecksPerPeriod = 20;

/// A settled lone floe's state at one phase of the wave it meets: the phase k g - omega t of its
/// guiding centre g (its mean position, moving at its drift), and its state relative to g.
struct LoneFloeState {
  double phase_rad = 0.0;  // in [0, 2 pi)
  double dx_m = 0.0;       // x - g
  double z_m = 0.0;
  Eigen::Vector3d v = Eigen::Vector3d::Zero(), l = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

struct LoneFloe {
  double drift_m_per_s = 0.0;
  /// One encounter period (2 pi / (omega - k V)) of its settled motion, one state a step.
  std::vector<LoneFloeState> orbit;
};

/// Free drift of a lone floe placed as the far feeder places it (orbital velocity plus the
/// Stokes drift, at the surface) at the near feeder's first line, in the scene's wave after the
/// ramp: the displacement of its mean position (orbital excursion removed) over `periods` whole
/// periods after `settle_periods`; and its settled orbit over the encounter period after that.
/// The speed of the fed cover's leading row (which has no cover ahead): the near feeder's
/// clock shift and the speed its rows enter at.
LoneFloe lone_floe(const Scene& scene, int settle_periods, int periods);
double lone_floe_drift_m_per_s(const Scene& scene, int settle_periods, int periods);

struct NearFeederClock {
  double drift_m_per_s = 0.0;   // V used for the shift
  bool drift_measured = false;  // from lone_floe (else supply.feeder.drift_m_per_s)
  double start_s = 0.0;         // t0: the far feeder's cover reaches the near line
  /// The lone floe's settled orbit (empty when V is the scene's: rows then enter at the
  /// particle position with the orbital velocity + V).
  std::vector<LoneFloeState> orbit;
};

/// The clock of a near-feeder scene (start 0 for a fixed feeder). Throws InputError naming
/// supply.feeder.gap_m when the far feeder's cover would not reach the near line within the
/// run, and NumericalError when the measured drift is not upwave-to-downwave.
NearFeederClock near_feeder_clock(const Scene& scene);

}  // namespace wavetank::twin
