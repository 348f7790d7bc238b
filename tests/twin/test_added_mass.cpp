// Added mass (hydrodynamics.added_mass): the heave natural period with m + m_a; a small floe
// in a long wave still follows the surface; undamped heave still conserves its (exact)
// energy to order dt^2; the model off is the paper's model bit for bit; checkpoints resume.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "floe_experiments.hpp"
#include "twin/simulation.hpp"

namespace wavetank::twin {
namespace {

using testing::basin;
using testing::column_area_m2;
using testing::inviscid;

constexpr double kPi = 3.14159265358979323846;

// A block in the tank's wave (0.86 Hz, 0.515 m), set moving: a short run exercising every force.
Scene tank_wave_block() {
  Scene s = basin(ShapeKind::kSquare, 0.05, 0.006);
  s.wave.amplitude_m = 0.02;
  s.wave.frequency_hz = 0.86;
  s.domain.water_depth_m = 0.515;
  return s;
}

TEST(AddedMass, HeavePeriodIncludesTheAddedMass) {
  // Density 500: the waterline on the mid-plane crosses every column, the waterplane is the
  // whole footprint and the displaced mass at rest is m, so m_a = C_a m at equilibrium:
  // T = 2 pi sqrt((m + m_a) / (rho_w g A_wp)) (Hydrostatics.HeavePeriodIsAnalytic without).
  // Two shapes and two coefficients in two runs (the ASan suite runs this too).
  const std::pair<ShapeKind, double> cases[] = {{ShapeKind::kDisc, 1.0}, {ShapeKind::kSquare, 0.5}};
  for (const auto& [kind, c_a] : cases) {
    Scene s = basin(kind, 0.5, 0.1, 500.0);
    inviscid(s);
    s.hydro.added_mass_heave = c_a;
    s.hydro.added_mass_surge = 0.0;
    Simulation sim(s);
    const double a0 = 0.005;
    sim.add_floe({0, 0, a0}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
    sim.compute_forces();
    const double m = sim.derived().mass.mass_kg;
    const double m_a = c_a * 1000.0 * (m / 1000.0);  // C_a rho_w V_displaced at rest
    const double omega =
        std::sqrt(1000.0 * 9.81 * column_area_m2(sim, s.hydro.quadrature) / (m + m_a));
    const double period = 2 * kPi / omega;
    const std::vector<double> up = testing::heave_up_crossings(sim, 10.5 * period);
    ASSERT_GE(up.size(), 9u);
    const double measured = (up.back() - up.front()) / (up.size() - 1);
    // The existing heave test's tolerance: Verlet's phase error (omega dt)^2 / 24 ~ 1e-4;
    // the added mass varies with the wet volume (+-5 % of m + m_a at this amplitude), which
    // shifts the period by ~ (0.05)^2 / 24 ~ 1e-4.
    std::printf("added mass C_a %.1f: heave period / analytic = %.6f\n", c_a, measured / period);
    EXPECT_NEAR(measured / period, 1.0, 1e-3) << "C_a " << c_a;
    // And it is not the dry period.
    EXPECT_GT(measured / (period * std::sqrt(m / (m + m_a))), 1.1);
  }
}

TEST(AddedMass, SmallFloeInALongWaveStillFollowsTheSurface) {
  // As WaveResponse.SmallFloeInALongWaveFollowsTheSurface, with heave and surge added mass:
  // the water-acceleration force m_a a_w carries the added mass along with the water.
  Scene s = testing::long_wave_block();
  s.hydro.added_mass_heave = 1.5;
  s.hydro.added_mass_surge = 0.5;
  const testing::SurfaceFollowing r = testing::follow_surface(s, 0.0, 12.0, 30.0);
  const double max_eta = r.max_eta_m, max_err = r.max_error_m;
  EXPECT_NEAR(max_eta, 0.1, 1e-3);
  // Response 1 within 1 %: the natural period grows by sqrt(2.5) to 0.24 s, still 20 x
  // shorter than the wave's: quasi-static lag ~ (T_n / T)^2 ~ 3e-3.
  EXPECT_LT(max_err / 0.1, 0.01);
}

// Undamped heave, waterline on the mid-plane: V(z) = V0 - A z, M(z) = m + C_a rho (V0 - A z),
// force -rho g A z. The model's motion M(z) z'' = -rho g A z conserves
// E = v^2 / 2 + U(z), U(z) = integral_0^z rho g A s / M(s) ds
//   = rho g A (-z / c - M0 / c^2 ln(1 - c z / M0)), M0 = M(0), c = C_a rho A.
double energy_error(double dt, double c_a) {
  Scene s = testing::mid_plane_heave(dt);
  s.hydro.added_mass_heave = c_a;
  Simulation sim(s);
  sim.add_floe({0, 0, 0.005}, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
  sim.compute_forces();
  const double rho = 1000.0, g = 9.81;
  const double area = column_area_m2(sim, s.hydro.quadrature);
  const double m = sim.derived().mass.mass_kg;
  const double m0 = m + c_a * m;  // V0 = m / rho
  const double c = c_a * rho * area;
  const double k = rho * g * area;
  auto potential = [&](double z) { return k * (-z / c - m0 / (c * c) * std::log1p(-c * z / m0)); };
  return testing::worst_relative_drift(sim, 3.0, [&] {
    const auto& f = sim.floes();
    return 0.5 * f.v[0].squaredNorm() + potential(f.x[0].z());
  });
}

TEST(AddedMass, UndampedHeaveEnergyErrorFallsAsDtSquared) {
  const double a = energy_error(8e-3, 1.0), b = energy_error(4e-3, 1.0),
               c = energy_error(2e-3, 1.0);
  std::printf("added mass: energy error %.3g %.3g %.3g at dt 8, 4, 2 ms\n", a, b, c);
  // Order 2 within 0.1, as WaveResponse.HeaveEnergyErrorFallsAsDtSquared without added mass.
  EXPECT_NEAR(std::log2(a / b), 2.0, 0.1);
  EXPECT_NEAR(std::log2(b / c), 2.0, 0.1);
  // And small in absolute terms (2e-4 without added mass at 2 ms; omega is lower here).
  EXPECT_LT(c, 2e-4);
}

TEST(AddedMass, ZeroCoefficientsSwitchTheModelOff) {
  // Coefficients 0: the same trajectory as a scene without the key; 1: a different one.
  const Scene s = tank_wave_block();
  Scene zero = s;
  zero.hydro.added_mass_heave = 0.0;
  auto run = [](const Scene& sc) {
    Simulation sim(sc);
    sim.add_floe({0, 0, 0.0}, {0.01, 0, 0}, Eigen::Quaterniond::Identity());
    sim.compute_forces();
    for (int i = 0; i < 2000; ++i) sim.step();
    return sim.floes().x[0];
  };
  EXPECT_EQ(run(s), run(zero));
  Scene on = s;
  on.hydro.added_mass_heave = 1.0;
  EXPECT_NE(run(s), run(on));
}

TEST(AddedMass, CheckpointContinuesBitwise) {
  // The effective masses are derived from the restored state, not stored: resuming gives the
  // uninterrupted trajectory exactly.
  Scene s = tank_wave_block();
  s.hydro.added_mass_heave = 1.0;
  s.hydro.added_mass_surge = 0.3;
  Simulation a(s);
  a.add_floe({0, 0, 0.0}, {0.01, 0, 0}, Eigen::Quaterniond::Identity());
  a.compute_forces();
  for (int i = 0; i < 500; ++i) a.step();
  Simulation b(s);
  b.deserialize(a.serialize());
  for (int i = 0; i < 500; ++i) {
    a.step();
    b.step();
  }
  EXPECT_EQ(a.floes().x[0], b.floes().x[0]);
  EXPECT_EQ(a.floes().v[0], b.floes().v[0]);
}

}  // namespace
}  // namespace wavetank::twin
