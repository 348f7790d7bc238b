#pragma once
// The near feeder (supply.feeder.follow: pile, docs/scenes.md): instead of simulating the long
// single-layer free drift from the far feed line to the pile, the line stays a gap upwave of
// the rafted zone's front and the clock starts at the time the far feeder's cover would have
// reached the near line, t0 = (barrier - gap - x_feed) / V, with V the free drift; rows enter
// at the times and places the far feeder's settled stream (C0, moving at V) crosses the line.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

#include "twin/scene.hpp"

namespace wavetank::twin {

/// Feeder checks per wave period (simulate() and the far_flux pre-run). The near feeder's count
/// does not depend on it (a due row enters at the next check); the far feeder's does
/// (docs/twin.md).
constexpr int kFeedChecksPerPeriod = 20;

/// The feeder's checks (simulate() from its clock start, far_feeder_flux from 0). Whether the
/// step that starts at t_s is the feeder's check: the first step at or after one of the check
/// times start_s + k period_s / kFeedChecksPerPeriod (k = 0, 1, ...), i.e. one lies in
/// (t_s - dt_s, t_s]. The checks are at fixed simulated times, so which wave phases the feeder
/// sees does not depend on the step (to within one step) nor on the step count since a resume;
/// a step longer than the check interval checks once.
bool feed_check_due(double t_s, double dt_s, double start_s, double period_s);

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

/// The far feeder's flux, measured by a short far-feeder pre-run (supply.feeder.drift:
/// far_flux): the scene with follow: none on its own strip (x_min_m, width, sides, feeder at
/// x_m, the wave and ramp, 20 feeder checks a period at fixed times, its own step: auto at
/// supply.feeder.far_flux_dt_safety, or the scene's if finer), without the initial
/// cover, and the barrier moved out of the cover's reach. The fed cover's speed is the
/// least-squares slope of row n's place n x spacing against its entry time, over the rows fed
/// in [settle_s, settle_s + window_s]: the far feeder's rows per second times the row spacing,
/// as the far run's fed_cover_speed_m_per_s, once the rows are in steady drift.
struct FarFlux {
  double speed_m_per_s = 0.0;
  // Diagnostic: the slope of the cover's downwave-most mean position over the same window (the
  // front; it lags the fed cover's speed where the cover compresses behind it).
  double front_speed_m_per_s = 0.0;
  double settle_s = 0.0, window_s = 0.0;  // the fit window: [settle_s, settle_s + window_s]
  long rows_fitted = 0;
  double simulated_s = 0.0;  // = settle_s + window_s
  double dt_s = 0.0;         // the pre-run's step (supply.feeder.far_flux_dt_safety)
  std::int64_t floe_steps = 0;
  std::vector<double> row_times_s;  // entry time of every row fed (row 0 at t = 0)
};

/// Whole wave periods of the far_flux pre-run: after the ramp, settle_periods of settling,
/// then window_periods fitted.
FarFlux far_feeder_flux(const Scene& scene, double settle_periods, double window_periods);
FarFlux far_feeder_flux(const Scene& scene);  // the defaults (docs/scenes.md)

struct NearFeederClock {
  double drift_m_per_s = 0.0;   // V used for the shift
  bool drift_measured = false;  // from lone_floe (else far_flux or supply.feeder.drift_m_per_s)
  const char* drift_source = "scene";  // "lone_floe" | "far_flux" | "scene"
  FarFlux far_flux;                    // the pre-run, with drift_source far_flux
  double start_s = 0.0;                // t0: the far feeder's cover reaches the near line
  /// The lone floe's settled orbit (empty when V is the scene's: rows then enter at the
  /// particle position with the orbital velocity + V).
  std::vector<LoneFloeState> orbit;
};

/// The clock of a near-feeder scene (start 0 for a fixed feeder). Throws InputError naming
/// supply.feeder.gap_m when the far feeder's cover would not reach the near line within the
/// run, and NumericalError when the measured drift is not upwave-to-downwave.
NearFeederClock near_feeder_clock(const Scene& scene);

/// Whether the scene's near feeder takes V from the far_flux pre-run (follow: pile,
/// drift: far_flux, no drift_m_per_s).
bool uses_far_flux(const Scene& scene);

/// The clock of a uses_far_flux() scene from its pre-run's result, already measured (a resumed
/// run: the checkpoint holds it): bitwise near_feeder_clock(scene) when `far_flux` is
/// far_feeder_flux(scene), with the same checks. std::invalid_argument for another scene.
NearFeederClock near_feeder_clock(const Scene& scene, FarFlux far_flux);

}  // namespace wavetank::twin
