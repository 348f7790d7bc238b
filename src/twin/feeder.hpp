#pragma once
// The near feeder (supply.feeder.follow: pile, docs/scenes.md): instead of simulating the long
// single-layer free drift from the far feed line to the pile, the line stays a gap upwave of
// the rafted zone's front and the clock starts at the time the far feeder's cover would have
// reached the near line, t0 = (barrier - gap - x_feed) / V, with V the free drift.

#include "twin/scene.hpp"

namespace wavetank::twin {

/// Feeder checks per wave period (simulate() and the cover-speed probe): frequent enough that
/// rows enter at their spacing.
constexpr int kFeedChecksPerPeriod = 20;

/// Free drift of a lone floe placed as the feeder places it (orbital velocity plus the Stokes
/// drift, at the surface) at the near feeder's first line, in the scene's wave after the ramp:
/// the displacement of its mean position (orbital excursion removed) over `periods` whole
/// periods after `settle_periods`. The speed of the fed cover's leading row (which has no cover
/// ahead): the near feeder's clock shift. The cover behind it is slower where neighbouring rows
/// collide (they close and open by ~A k x spacing every period; docs/twin.md).
double lone_floe_drift_m_per_s(const Scene& scene, int settle_periods, int periods);

struct NearFeederClock {
  double drift_m_per_s = 0.0;   // V used for the shift
  bool drift_measured = false;  // from lone_floe_drift_m_per_s (else supply.feeder.drift_m_per_s)
  double start_s = 0.0;         // t0: the far feeder's cover reaches the near line
};

/// The clock of a near-feeder scene (start 0 for a fixed feeder). Throws InputError naming
/// supply.feeder.gap_m when the far feeder's cover would not reach the near line within the
/// run, and NumericalError when the measured drift is not upwave-to-downwave.
NearFeederClock near_feeder_clock(const Scene& scene);

}  // namespace wavetank::twin
