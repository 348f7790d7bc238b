// A floe in the imposed wave: follows the surface of a long wave; drifts at the Stokes drift;
// matches a GSL tight-tolerance ODE solution of the same equations; energy error ~ dt^2;
// shallow (kh = 0.1) and very deep (kh = 20) water.

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "floe_experiments.hpp"
#include "twin/buoyancy.hpp"
#include "twin/drag.hpp"
#include "twin/simulation.hpp"

using namespace wavetank::twin;
using namespace wavetank::twin::testing;

namespace {
constexpr double kPi = 3.14159265358979323846;

Scene wavy(double amplitude, double frequency, double depth, double size = 0.05) {
  Scene s = basin(ShapeKind::kSquare, size, 0.006);
  s.domain.x_min_m = -100;
  s.domain.barrier_x_m = 100;
  s.domain.water_depth_m = depth;
  s.wave.amplitude_m = amplitude;
  s.wave.frequency_hz = frequency;
  s.wave.ramp_periods = 2.0;
  s.hydro.quadrature = 2;
  return s;
}

// Mean drift speed from the displacement over whole periods after the ramp.
double drift(Scene s, double periods) {
  Simulation sim(s);
  sim.add_floe({0, 0, sim.shape().margin_m - sim.derived().equilibrium_draft_m},
               Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  sim.compute_forces();
  const double period = 1.0 / s.wave.frequency_hz;
  const double t0 = 10 * period;  // ramp over and the start-up transient damped by drag
  while (sim.time_s() < t0) sim.step();
  const double x0 = sim.floes().x[0].x();
  const double start = sim.time_s();
  while (sim.time_s() < t0 + periods * period) sim.step();
  return (sim.floes().x[0].x() - x0) / (sim.time_s() - start);
}

}  // namespace

TEST(WaveResponse, SmallFloeInALongWaveFollowsTheSurface) {
  // lambda / D = 1200 (kD = 0.005): the floe's heave and the surface coincide to O(kD) and
  // O(draft / A).
  const SurfaceFollowing r = follow_surface(long_wave_block(), 0.0, 12.0, 30.0);  // ramp: 10 s
  const double max_eta = r.max_eta_m, max_err = r.max_error_m;
  EXPECT_NEAR(max_eta, 0.1, 1e-3);
  // Heave response 1 within 1 %: the floe's natural period (0.15 s) is 30x shorter than the
  // wave's, so the quasi-static lag is ~ (T_n / T)^2 ~ 1e-3.
  EXPECT_LT(max_err / 0.1, 0.01);
}

TEST(WaveResponse, FreeFloeDriftsAtTheStokesDrift) {
  // Deep water, steepness ak = 0.06. The floe feels the water at its actual position, so it
  // drifts by itself; drag only (the linear damping is off: see docs/twin.md for its effect).
  Scene s = wavy(0.02, 0.86, wavetank::waves::kDeepWater);
  s.hydro.linear_damping = 0.0;
  const double stokes = Simulation(s).wave().stokes_drift_m_per_s();
  const double v = drift(s, 30);
  // Stokes drift is itself an O((ak)^2) approximation; 10 % is the criterion.
  EXPECT_NEAR(v / stokes, 1.0, 0.10) << "drift " << v << " Stokes " << stokes;
  RecordProperty("drift_over_stokes_no_damping", std::to_string(v / stokes));
  Scene with_damping = s;
  with_damping.hydro.linear_damping = 0.4;
  const double vd = drift(with_damping, 30);
  RecordProperty("drift_over_stokes_damping_0_4", std::to_string(vd / stokes));
  std::printf("drift / Stokes: %.3f (no linear damping), %.3f (linear damping 0.4)\n", v / stokes,
              vd / stokes);
  EXPECT_GT(vd, 0.0);
}

namespace {

// The same equations for a sphere (translation only: its columns are world-vertical and drag
// does not depend on spin), integrated by GSL's rk8pd at 1e-11.
struct OdeContext {
  const Simulation* sim;
  Scene scene;
  DragModel drag;
  std::vector<Column> columns;
};

int rhs(double t, const double y[], double dydt[], void* params) {
  auto* c = static_cast<OdeContext*>(params);
  Pose p;
  p.x = Eigen::Vector3d(y[0], 0, y[1]);
  const Eigen::Vector3d v(y[2], 0, y[3]);
  const WetState wet = wet_state(c->sim->shape(), c->columns, p, c->sim->wave(), t);
  const double m = c->sim->derived().mass.mass_kg;
  Eigen::Vector3d f(0, 0, -m * 9.81);
  f += buoyancy_load(wet, p, 1000.0, 9.81, true).force;
  const double k_omega =
      c->sim->derived().wave_number_rad_per_m * c->sim->derived().omega_rad_per_s;
  f += drag_load(c->drag, wet, p, v, Eigen::Vector3d::Zero(), k_omega).force;
  dydt[0] = y[2];
  dydt[1] = y[3];
  dydt[2] = f.x() / m;
  dydt[3] = f.z() / m;
  return GSL_SUCCESS;
}

Eigen::Vector2d dem_position(Scene s, double dt, double t_end) {
  s.run.dt_s = dt;
  Simulation sim(s);
  sim.add_floe({0, 0, 0.0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  sim.compute_forces();
  const long steps = std::lround(t_end / dt);
  for (long i = 0; i < steps; ++i) sim.step();
  return {sim.floes().x[0].x(), sim.floes().x[0].z()};
}

}  // namespace

TEST(WaveResponse, SphereInWavesMatchesGslOdeSolution) {
  Scene s = wavy(0.02, 0.86, 0.515);
  s.floes.shape = ShapeKind::kSphere;
  s.floes.size_m = 0.04;
  s.floes.thickness_m = 0.04;
  s.hydro.quadrature = 3;
  s.hydro.vertical_drag = 0.5;
  const double t_end = 4.0;
  Simulation ref_sim(s);
  OdeContext ctx{&ref_sim, s, {}, footprint_columns(ref_sim.shape(), 3)};
  ctx.drag = make_drag_model(s, ref_sim.shape(), ref_sim.derived().mass, ctx.columns);
  gsl_odeiv2_system sys{rhs, nullptr, 4, &ctx};
  gsl_odeiv2_driver* driver =
      gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-5, 1e-11, 1e-11);
  double y[4] = {0, 0, 0, 0}, t = 0;
  ASSERT_EQ(gsl_odeiv2_driver_apply(driver, &t, t_end, y), GSL_SUCCESS);
  gsl_odeiv2_driver_free(driver);
  const double dt0 = 2e-3;
  const Eigen::Vector2d truth(y[0], y[1]);
  const double e1 = (dem_position(s, dt0, t_end) - truth).norm();
  const double e2 = (dem_position(s, dt0 / 2, t_end) - truth).norm();
  const double e4 = (dem_position(s, dt0 / 4, t_end) - truth).norm();
  std::printf("sphere vs GSL: error %.3g, %.3g, %.3g m at dt %.3g, /2, /4\n", e1, e2, e4, dt0);
  // Second order: halving dt divides the error by ~4 (3 to 5 allows the kinks where columns
  // enter or leave the water, which the adaptive GSL solver resolves and Verlet does not).
  EXPECT_GT(e1 / e2, 3.0);
  EXPECT_LT(e1 / e2, 5.0);
  EXPECT_GT(e2 / e4, 3.0);
  // And absolutely: within 1e-3 of the 2 cm amplitude at dt = 2 ms (measured 6e-6 m).
  EXPECT_LT(e1, 1e-3 * 0.02);
}

TEST(WaveResponse, HeaveEnergyErrorFallsAsDtSquared) {
  // Undamped heave with the waterline on the mid-plane (density 500): E = m v^2 / 2 +
  // rho g A z^2 / 2 is conserved by the exact motion; Verlet's energy error scales as dt^2.
  auto energy_error = [](double dt) {
    const Scene s = mid_plane_heave(dt);
    Simulation sim(s);
    sim.add_floe({0, 0, 0.005}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
    sim.compute_forces();
    const double area = column_area_m2(sim, s.hydro.quadrature);
    const double m = sim.derived().mass.mass_kg, k = 1000 * 9.81 * area;
    return worst_relative_drift(sim, 3.0, [&] {
      const auto& f = sim.floes();
      return 0.5 * m * f.v[0].squaredNorm() + 0.5 * k * f.x[0].z() * f.x[0].z();
    });
  };
  const double a = energy_error(8e-3), b = energy_error(4e-3), c = energy_error(2e-3);
  std::printf("energy error %.3g %.3g %.3g\n", a, b, c);
  // Order log2(a / b) = 2 within 0.1 (asymptotic regime: omega dt <= 0.1, omega = 14 rad/s).
  EXPECT_NEAR(std::log2(a / b), 2.0, 0.1);
  EXPECT_NEAR(std::log2(b / c), 2.0, 0.1);
}

TEST(WaveResponse, ShallowAndVeryDeepWater) {
  for (double kh : {0.1, 20.0}) {
    const double depth = 0.5;
    const double k = kh / depth;
    const double omega = std::sqrt(9.81 * k * std::tanh(kh));
    Scene s = wavy(0.002, omega / (2 * kPi), depth);
    Simulation sim(s);
    const double z_eq = sim.shape().margin_m - sim.derived().equilibrium_draft_m;
    sim.add_floe({0, 0, z_eq}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
    sim.compute_forces();
    EXPECT_NEAR(sim.derived().wave_number_rad_per_m * depth, kh, 1e-9 * kh);
    const double period = 2 * kPi / omega;
    double worst = 0;
    while (sim.time_s() < 6 * period) {
      sim.step();
      if (sim.time_s() < 3 * period) continue;
      const auto& x = sim.floes().x[0];
      worst = std::max(worst, std::fabs(x.z() - z_eq - sim.wave().elevation(x.x(), sim.time_s())));
    }
    // kh = 20: lambda = 16 cm, three floe sizes: the floe averages the surface over its
    // footprint (response sinc-like, ~ 20 % low); kh = 0.1: lambda = 31 m, exact following.
    EXPECT_LT(worst / 0.002, kh < 1 ? 0.02 : 0.35) << "kh " << kh;
  }
}
