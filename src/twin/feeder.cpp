#include "twin/feeder.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "twin/simulation.hpp"

namespace wavetank::twin {
namespace {
// Whole wave periods of the lone-floe drift measurement, after kSettlePeriods: a lone floe's
// drift is steady to 0.5 % from the first 20 periods on (1 m disc, H 3 m, 40 and 80 m waves,
// 12 windows of 20 periods each).
constexpr int kSettlePeriods = 2;
constexpr int kDriftPeriods = 20;
// The lone floe's domain reaches this far either side of it: it never meets a wall.
constexpr double kLoneDomainM = 1.0e4;
}  // namespace

double lone_floe_drift_m_per_s(const Scene& scene, int settle_periods, int periods) {
  Scene s = scene;
  const double line = scene.domain.barrier_x_m - scene.supply.feeder_gap_m;
  s.supply = SupplySpec{};
  s.domain.x_min_m = line - kLoneDomainM;
  s.domain.barrier_x_m = line + kLoneDomainM;
  Simulation sim(s);
  const double period = sim.wave().period_s();
  const double dt = sim.derived().dt_s;
  sim.start_clock(scene.wave.ramp_periods * period);
  sim.add_fed_floe(line, 0.5 * s.domain.width_m);
  sim.compute_forces();
  auto mean_x = [&] {
    const double x = sim.floes().x[0].x();
    return x - sim.wave().surface_displacement_x_m(x, sim.time_s());
  };
  auto run_until = [&](double t) {
    while (sim.time_s() < t - 0.5 * dt) sim.step();
  };
  run_until(sim.time_s() + settle_periods * period);
  const double x1 = mean_x(), t1 = sim.time_s();
  run_until(t1 + periods * period);
  return (mean_x() - x1) / (sim.time_s() - t1);
}

NearFeederClock near_feeder_clock(const Scene& scene) {
  NearFeederClock c;
  const SupplySpec& s = scene.supply;
  if (!s.feeder || s.feeder_follow != FeederFollow::kPile) return c;
  if (s.feeder_drift_m_per_s) {
    c.drift_m_per_s = *s.feeder_drift_m_per_s;
  } else {
    c.drift_m_per_s = lone_floe_drift_m_per_s(scene, kSettlePeriods, kDriftPeriods);
    c.drift_measured = true;
    if (!(c.drift_m_per_s > 0)) {
      std::ostringstream msg;
      msg << "lone-floe drift " << c.drift_m_per_s << " m/s";
      throw NumericalError("the near feeder's drift does not carry floes downwave", msg.str());
    }
  }
  const double line = scene.domain.barrier_x_m - s.feeder_gap_m;
  c.start_s = (line - s.feeder_x_m) / c.drift_m_per_s;
  if (!(c.start_s < scene.run.duration_s)) {
    std::ostringstream msg;
    msg << "the cover fed at x_m = " << s.feeder_x_m << " m reaches the near feeder's line " << line
        << " m only after " << c.start_s << " s at the drift " << c.drift_m_per_s
        << " m/s, beyond run.duration_s = " << scene.run.duration_s << " s: use a larger gap_m";
    throw InputError(scene.source, "supply.feeder.gap_m", msg.str());
  }
  return c;
}

}  // namespace wavetank::twin
