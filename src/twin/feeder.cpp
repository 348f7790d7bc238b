#include "twin/feeder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "twin/pose_jitter.hpp"
#include "twin/probes.hpp"
#include "twin/simulation.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::twin {
namespace {
// Whole wave periods of the lone-floe drift measurement, after kSettlePeriods: a lone floe's
// drift is steady to 0.5 % from the first 20 periods on (1 m disc, H 3 m, 40 and 80 m waves,
// 12 windows of 20 periods each).
constexpr int kSettlePeriods = 2;
constexpr int kDriftPeriods = 20;
// The lone floe's domain reaches this far either side of it: it never meets a wall.
constexpr double kLoneDomainM = 1.0e4;
// Fixed-point iterations for the mean position whose displaced position is given: the map
// m -> X - xi(m), xi the fed floe's excursion (the lone floe's orbit, or the linear particle
// excursion), contracts by |d xi / dx| ~ A k coth(kh) (0.24 at the steepest field wave), so 12
// iterations leave < 1e-7 of the step (the orbit's nearest sample: within one sample).
constexpr int kMeanPositionIterations = 12;
// The far_flux pre-run (far_feeder_flux): periods of settling after the ramp, then periods
// fitted (docs/scenes.md supply.feeder.drift; the choice measured in docs/twin.md).
constexpr double kFarFluxSettlePeriods = 2;
constexpr double kFarFluxWindowPeriods = 30;

double wrap_phase(double phase) {
  const double two_pi = 2.0 * waves::kPi;
  const double w = phase - two_pi * std::floor(phase / two_pi);
  return w < two_pi ? w : 0.0;
}
}  // namespace

void Simulation::add_fed_floe(double x_mean, double y) {
  add_fed_floe(x_mean, y, wave_.stokes_drift_m_per_s());
}

void Simulation::add_fed_floe(double x_mean, double y, double drift) {
  const double z0 = shape_.margin_m - derived_.equilibrium_draft_m;
  const double x = x_mean + wave_.surface_displacement_x_m(x_mean, t_);
  const waves::Kinematics k = wave_.kinematics(x, 0.0, t_);
  add_floe({x, y, z0 + k.eta_m}, {k.u_m_per_s + drift, 0.0, k.w_m_per_s},
           Eigen::Quaterniond::Identity());
}

void Simulation::place_fed_row(double row_x, double drift) {
  const SupplySpec& s = scene_.supply;
  const double size = scene_.floes.size_m;
  const double spacing = feeder_row_spacing_m(scene_);
  const double width = scene_.domain.width_m;
  const int across = feeder_floes_per_row(scene_);
  const double dy = width / across;
  std::uniform_real_distribution<double> jitter(-s.position_jitter, s.position_jitter);
  const bool orbit = s.feeder_follow == FeederFollow::kPile && !feed_clock_.orbit.empty();
  for (int c = 0; c < across; ++c) {
    const double x_mean = row_x + jitter(rng_) * (spacing - size);
    const double y = (c + 0.5) * dy + jitter(rng_) * std::max(0.0, dy - size);
    const PoseJitter p = draw_pose_jitter(s, rng_);  // none drawn without the keys
    if (orbit) {
      // The settled lone floe's state at this phase, about this guiding centre.
      const LoneFloeState& o = orbit_state(x_mean);
      add_floe({x_mean + o.dx_m, y, o.z_m}, o.v, o.q);
      floes_.l.back() = o.l;
    } else {
      add_fed_floe(x_mean, y, drift);
    }
    if (s.heave_jitter_m > 0) floes_.x.back().z() += p.heave_m;
    if (s.tilt_jitter_rad > 0) floes_.q.back() = (p.tilt * floes_.q.back()).normalized();
  }
  ++feeder_rows_;
}

const LoneFloeState& Simulation::orbit_state(double x_mean) const {
  const std::vector<LoneFloeState>& orbit = feed_clock_.orbit;
  const double phase =
      wrap_phase(derived_.wave_number_rad_per_m * x_mean - derived_.omega_rad_per_s * t_);
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < orbit.size(); ++i) {
    const double d = std::fabs(orbit[i].phase_rad - phase);
    const double circular = std::min(d, 2.0 * waves::kPi - d);
    if (circular < best_d) {
      best_d = circular;
      best = i;
    }
  }
  return orbit[best];
}

double Simulation::fed_position_x_m(double x_mean) const {
  if (scene_.supply.feeder_follow == FeederFollow::kPile && !feed_clock_.orbit.empty())
    return x_mean + orbit_state(x_mean).dx_m;
  return x_mean + wave_.surface_displacement_x_m(x_mean, t_);
}

double Simulation::fed_mean_x_m(double x) const {
  double m = x;
  for (int it = 0; it < kMeanPositionIterations; ++it) m = x - (fed_position_x_m(m) - m);
  return m;
}

void Simulation::feed() {
  const SupplySpec& s = scene_.supply;
  if (!s.feeder) return;
  if (s.feeder_follow == FeederFollow::kPile) {
    feed_near();
    return;
  }
  // The far feeder: a row on the line when every floe's mean position (displaced position
  // minus the orbital excursion) lies at least one row spacing downwave of it.
  const double spacing = feeder_row_spacing_m(scene_);
  double upwave_most = std::numeric_limits<double>::infinity();  // mean positions
  for (std::size_t i = 0; i < floes_.size(); ++i) {
    const double x = floes_.x[i].x();
    upwave_most = std::min(upwave_most, x - wave_.surface_displacement_x_m(x, t_));
  }
  if (upwave_most < feed_line_x_ + spacing) return;
  // The water's excursion converges by up to A k coth(kh) of the distance between two mean
  // positions (9 % in the tank's steepest run), so a row one spacing upwave of the cover in
  // mean position can land inside the floe ahead in displaced position (by up to 0.8 d in the
  // tank's closed cover, where spacing = size; a yawed square reaches further). It then enters
  // upwave of its place instead: its floes (within their jitter's reach of the row, level and
  // square to the tank) just clear the cover's upwave-most surface point.
  double ahead = std::numeric_limits<double>::infinity();  // the cover's upwave-most point
  for (std::size_t i = 0; i < floes_.size(); ++i) {
    const Eigen::Vector3d upwave_body = floes_.q[i].conjugate() * Eigen::Vector3d(-1.0, 0.0, 0.0);
    ahead = std::min(ahead, floes_.x[i].x() - shape_.support_m(upwave_body));
  }
  const double size = scene_.floes.size_m;
  const double reach = scene_.supply.position_jitter * (spacing - size);
  const double limit = ahead - 0.5 * size;
  double row_x = feed_line_x_;
  if (fed_position_x_m(row_x + reach) > limit) row_x = fed_mean_x_m(limit) - reach;
  place_fed_row(row_x, wave_.stokes_drift_m_per_s());
}

void Simulation::set_feed_clock(const NearFeederClock& clock) {
  if (scene_.supply.feeder_follow != FeederFollow::kPile) return;
  if (!(clock.drift_m_per_s > 0)) {
    throw NumericalError("the near feeder's drift does not carry floes downwave",
                         "V = " + std::to_string(clock.drift_m_per_s) + " m/s");
  }
  feed_clock_ = clock;
}

void Simulation::follow_front(double x0_m) {
  const SupplySpec& s = scene_.supply;
  if (!s.feeder || s.feeder_follow != FeederFollow::kPile) return;
  feed_line_x_ = std::max(s.feeder_x_m, std::min(feed_line_x_, x0_m - s.feeder_gap_m));
}

long Simulation::feeder_rows_due() const {
  const SupplySpec& s = scene_.supply;
  if (!s.feeder || s.feeder_follow != FeederFollow::kPile || !(feed_clock_.drift_m_per_s > 0))
    return feeder_rows_;
  // The far feeder's stream, row n at mean x = line0 + V (t - t0) - n spacing, has crossed the
  // current line with every row whose position is at or downwave of it.
  const double spacing = feeder_row_spacing_m(scene_);
  const double line0 = near_feeder_line0_m(scene_);
  const double advance =
      line0 - feed_line_x_ + feed_clock_.drift_m_per_s * (t_ - feed_clock_.start_s);
  return advance < 0 ? 0 : static_cast<long>(std::floor(advance / spacing)) + 1;
}

void Simulation::feed_near() {
  const SupplySpec& s = scene_.supply;
  if (!(feed_clock_.drift_m_per_s > 0)) {
    throw std::logic_error("Simulation::feed: the near feeder's clock is not set");
  }
  const long due = feeder_rows_due();
  if (feeder_rows_ >= due) return;
  const double size = scene_.floes.size_m;
  const double spacing = feeder_row_spacing_m(scene_);
  const double v = feed_clock_.drift_m_per_s;
  const double line0 = near_feeder_line0_m(scene_);
  // A row's floes lie within `reach` of its mean position (the jitter).
  const double reach = s.position_jitter * (spacing - size);
  double upwave_most = std::numeric_limits<double>::infinity();  // displaced positions
  for (std::size_t i = 0; i < floes_.size(); ++i)
    upwave_most = std::min(upwave_most, floes_.x[i].x());
  const double patience_m = v * wave_.period_s();  // a row waits a wave period at its place
  while (feeder_rows_ < due) {
    // Its place in the stream (mean position). If a floe is in the way there (displaced
    // positions less than a floe size apart: the rows close by ~A k spacing every period, so
    // in a steep wave a row can meet the one ahead at the line), it waits. A row that has
    // waited a wave period (the cover ahead is backed up to the line, not just closing in the
    // orbit) enters upwave of its place, touching the floe ahead, upwave of the line too if
    // need be: the far feeder's cover would back up there behind the cover ahead. Never
    // upwave of the far line x_m (there the far feeder's cover would back up to its feeder).
    double row_x = line0 + v * (t_ - feed_clock_.start_s) - feeder_rows_ * spacing;
    const double limit = upwave_most - size;
    if (fed_position_x_m(row_x + reach) > limit) {
      if (row_x - feed_line_x_ < patience_m) return;
      row_x = fed_mean_x_m(limit) - reach;
      if (row_x - reach < s.feeder_x_m) return;  // backed up to the far line: it waits
    }
    const std::size_t first = floes_.size();
    place_fed_row(row_x, v);
    for (std::size_t i = first; i < floes_.size(); ++i)
      upwave_most = std::min(upwave_most, floes_.x[i].x());
  }
}

LoneFloe lone_floe(const Scene& scene, int settle_periods, int periods) {
  Scene s = scene;
  const double line = near_feeder_line0_m(scene);
  s.supply = SupplySpec{};
  s.domain.x_min_m = line - kLoneDomainM;
  s.domain.barrier_x_m = line + kLoneDomainM;
  Simulation sim(s);
  const double period = sim.wave().period_s();
  const double dt = sim.derived().dt_s;
  sim.start_clock(scene.wave.ramp_periods * period);
  sim.add_fed_floe(line, 0.5 * s.domain.width_m);
  sim.compute_forces();
  const FloeArrays& f = sim.floes();
  auto mean_x = [&] {
    return f.x[0].x() - sim.wave().surface_displacement_x_m(f.x[0].x(), sim.time_s());
  };
  auto run_until = [&](double t) {
    while (sim.time_s() < t - 0.5 * dt) sim.step();
  };
  run_until(sim.time_s() + settle_periods * period);
  const double x1 = mean_x(), t1 = sim.time_s();
  run_until(t1 + periods * period);
  LoneFloe out;
  out.drift_m_per_s = (mean_x() - x1) / (sim.time_s() - t1);
  // The orbit: one encounter period, its guiding centre g = the cycle's mean x moving at V.
  const double k = sim.derived().wave_number_rad_per_m, omega = sim.derived().omega_rad_per_s;
  const double encounter = omega - k * out.drift_m_per_s;
  if (!(out.drift_m_per_s > 0) || !(encounter > 0)) return out;
  const long n = std::max(1L, std::lround(2.0 * waves::kPi / encounter / dt));
  std::vector<double> t(n);
  out.orbit.resize(n);
  double x_sum = 0.0, t_sum = 0.0;
  for (long i = 0; i < n; ++i) {
    sim.step();
    t[i] = sim.time_s();
    LoneFloeState& o = out.orbit[i];
    o.dx_m = f.x[0].x();  // made relative to g below
    o.z_m = f.x[0].z();
    o.v = f.v[0];
    o.l = f.l[0];
    o.q = f.q[0];
    x_sum += o.dx_m;
    t_sum += t[i];
  }
  const double x_bar = x_sum / n, t_bar = t_sum / n;
  for (long i = 0; i < n; ++i) {
    const double g = x_bar + out.drift_m_per_s * (t[i] - t_bar);
    LoneFloeState& o = out.orbit[i];
    o.dx_m -= g;
    o.phase_rad = wrap_phase(k * g - omega * t[i]);
  }
  return out;
}

double lone_floe_drift_m_per_s(const Scene& scene, int settle_periods, int periods) {
  return lone_floe(scene, settle_periods, periods).drift_m_per_s;
}

bool feed_check_due(double t_s, double dt_s, double start_s, double period_s) {
  const double interval = period_s / kFeedChecksPerPeriod;
  // Check k is at start + k interval; a step whose start is within 1e-9 of an interval past a
  // check time counts as at it (t accumulates dt: rounding must not skip a check).
  auto checks_passed = [&](double t) { return std::floor((t - start_s) / interval + 1e-9); };
  return checks_passed(t_s) > checks_passed(t_s - dt_s);
}

FarFlux far_feeder_flux(const Scene& scene, double settle_periods, double window_periods) {
  Scene s = scene;
  s.name = scene.name + "_far_flux";
  s.supply.feeder_follow = FeederFollow::kNone;
  s.supply.feeder_drift_m_per_s.reset();
  s.supply.initial_concentration = 0.0;
  s.supply.placed.clear();
  const WaveField wave(s.wave, s.domain.water_depth_m, s.run.gravity_m_per_s2);
  const double period = wave.period_s();
  FarFlux out;
  out.settle_s = (s.wave.ramp_periods + settle_periods) * period;
  out.window_s = window_periods * period;
  out.simulated_s = out.settle_s + out.window_s;
  // The barrier out of reach: the fed cover moves at most at the Stokes drift plus the orbital
  // speed; twice that over the pre-run, beyond the barrier the scene has.
  const double reach =
      2.0 * (wave.stokes_drift_m_per_s() +
             wave.wave().parameters().omega_rad_per_s * std::fabs(s.wave.amplitude_m));
  s.domain.barrier_x_m =
      std::max(s.domain.barrier_x_m, s.supply.feeder_x_m + reach * out.simulated_s + 10.0);
  // Its own step: the far feeder's flux converges at a finer step than the near run needs
  // (docs/performance.md 2a "dt at field scale"); the scene's step where that is finer. With an
  // auto step, at min(dt_safety, far_flux_dt_safety) of the limit: bitwise min(dt_safety x limit,
  // far_flux_dt_safety x limit) (rounding is monotone). A given step replaces the auto one
  // where it is finer (which needs the limit: a second Simulation, then).
  const std::optional<double> given_dt = s.run.dt_s;
  s.run.dt_s.reset();
  s.run.dt_safety = given_dt ? s.supply.feeder_far_flux_dt_safety
                             : std::min(s.run.dt_safety, s.supply.feeder_far_flux_dt_safety);
  std::optional<Simulation> built(std::in_place, s);
  if (given_dt && *given_dt < built->derived().dt_s) {
    s.run.dt_s = given_dt;
    built.emplace(s);
  }
  Simulation& sim = *built;
  const double dt = sim.derived().dt_s;
  out.dt_s = dt;
  sim.start_clock(0.0);
  sim.compute_forces();
  std::vector<double> front_t, front_x;  // the cover's downwave-most mean position, per check
  const FloeArrays& f = sim.floes();
  while (sim.time_s() < out.simulated_s - 0.5 * dt) {
    if (feed_check_due(sim.time_s(), dt, 0.0, period)) {
      const long before = sim.feeder_rows();
      sim.feed();
      if (sim.feeder_rows() > before) out.row_times_s.push_back(sim.time_s());
      if (sim.time_s() >= out.settle_s) {
        double front = -std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < f.size(); ++i)
          front = std::max(
              front, f.x[i].x() - sim.wave().surface_displacement_x_m(f.x[i].x(), sim.time_s()));
        front_t.push_back(sim.time_s());
        front_x.push_back(front);
      }
    }
    sim.step();
    out.floe_steps += static_cast<std::int64_t>(f.size());
  }
  // Least squares of n x spacing on t_n over the window's rows.
  const double spacing = feeder_row_spacing_m(scene);
  std::vector<double> row_t, row_x;
  for (std::size_t n = 0; n < out.row_times_s.size(); ++n) {
    if (out.row_times_s[n] < out.settle_s) continue;
    row_t.push_back(out.row_times_s[n]);
    row_x.push_back(static_cast<double>(n) * spacing);
  }
  out.rows_fitted = static_cast<long>(row_t.size());
  // trend() is NaN with fewer than 3 points (refused by near_feeder_clock).
  out.speed_m_per_s = trend(row_t, row_x);
  out.front_speed_m_per_s = trend(front_t, front_x);
  return out;
}

FarFlux far_feeder_flux(const Scene& scene) {
  return far_feeder_flux(scene, kFarFluxSettlePeriods, kFarFluxWindowPeriods);
}

namespace {
// t0 = (line - x_feed) / V, refused where the cover would reach the line only after the run.
void start_clock_at_the_line(const Scene& scene, NearFeederClock& c) {
  const SupplySpec& s = scene.supply;
  const double line = near_feeder_line0_m(scene);
  c.start_s = (line - s.feeder_x_m) / c.drift_m_per_s;
  if (!(c.start_s < scene.run.duration_s)) {
    std::ostringstream msg;
    msg << "the cover fed at x_m = " << s.feeder_x_m << " m reaches the near feeder's line " << line
        << " m only after " << c.start_s << " s at the drift " << c.drift_m_per_s
        << " m/s, beyond run.duration_s = " << scene.run.duration_s << " s: use a larger gap_m";
    throw InputError(scene.source, "supply.feeder.gap_m", msg.str());
  }
}
}  // namespace

NearFeederClock near_feeder_clock(const Scene& scene) {
  NearFeederClock c;
  const SupplySpec& s = scene.supply;
  if (!s.feeder || s.feeder_follow != FeederFollow::kPile) return c;
  if (s.feeder_drift_m_per_s) {
    c.drift_m_per_s = *s.feeder_drift_m_per_s;
  } else if (s.feeder_drift == FeederDrift::kFarFlux) {
    return near_feeder_clock(scene, far_feeder_flux(scene));
  } else {
    c.drift_source = "lone_floe";
    LoneFloe lone = lone_floe(scene, kSettlePeriods, kDriftPeriods);
    c.drift_m_per_s = lone.drift_m_per_s;
    c.orbit = std::move(lone.orbit);
    c.drift_measured = true;
    if (!(c.drift_m_per_s > 0)) {
      std::ostringstream msg;
      msg << "lone-floe drift " << c.drift_m_per_s << " m/s";
      throw NumericalError("the near feeder's drift does not carry floes downwave", msg.str());
    }
  }
  start_clock_at_the_line(scene, c);
  return c;
}

NearFeederClock near_feeder_clock(const Scene& scene, FarFlux far_flux) {
  if (!uses_far_flux(scene)) {
    throw std::invalid_argument("near_feeder_clock: a far_flux pre-run's result for scene '" +
                                scene.name + "', which has no supply.feeder.drift: far_flux");
  }
  // The far feeder's own flux; rows enter as with a given V (particle position, orbital
  // velocity + V): the lone floe's orbit drifts at another speed.
  NearFeederClock c;
  c.far_flux = std::move(far_flux);
  c.drift_m_per_s = c.far_flux.speed_m_per_s;
  c.drift_source = "far_flux";
  if (!(c.drift_m_per_s > 0)) {
    std::ostringstream msg;
    msg << "far-feeder pre-run: " << c.far_flux.rows_fitted << " rows fed in "
        << c.far_flux.window_s << " s after " << c.far_flux.settle_s << " s, cover speed "
        << c.drift_m_per_s << " m/s";
    throw NumericalError("the far feeder's cover does not drift downwave", msg.str());
  }
  start_clock_at_the_line(scene, c);
  return c;
}

bool uses_far_flux(const Scene& scene) {
  const SupplySpec& s = scene.supply;
  return s.feeder && s.feeder_follow == FeederFollow::kPile && !s.feeder_drift_m_per_s &&
         s.feeder_drift == FeederDrift::kFarFlux;
}

}  // namespace wavetank::twin
