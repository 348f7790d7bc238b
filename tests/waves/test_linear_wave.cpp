#include <gtest/gtest.h>

#include <cmath>

#include "waves/linear_wave.hpp"

namespace w = wavetank::waves;

TEST(LinearWave, KinematicsMatchDirectFormulas) {
  auto p = w::wave_from_frequency(0.02, 0.86, 0.515);
  w::LinearWave wave(p);
  const double k = p.wave_number_rad_per_m, om = p.omega_rad_per_s, h = p.depth_m;
  const double x = 12.3, z = -0.1, t = 4.2;
  const double th = k * x - om * t;
  auto kin = wave.at(x, z, t);
  EXPECT_NEAR(kin.eta_m, 0.02 * std::cos(th), 1e-15);
  EXPECT_NEAR(kin.u_m_per_s, 0.02 * om * std::cosh(k * (z + h)) / std::sinh(k * h) * std::cos(th),
              1e-14);
  EXPECT_NEAR(kin.w_m_per_s, 0.02 * om * std::sinh(k * (z + h)) / std::sinh(k * h) * std::sin(th),
              1e-14);
  EXPECT_NEAR(kin.az_m_per_s2,
              -0.02 * om * om * std::sinh(k * (z + h)) / std::sinh(k * h) * std::cos(th), 1e-13);
}

TEST(LinearWave, SurfaceVerticalVelocityIsDetaDt) {
  // Kinematic surface condition in linear theory: w(z=0) = d eta / dt, any depth.
  for (double depth : {0.05, 0.515, 50.0, w::kDeepWater}) {
    w::LinearWave wave(w::wave_from_frequency(0.01, 1.0, depth));
    const double dt = 1e-6, x = 0.3, t = 1.1;
    const double deta = (wave.elevation(x, t + dt) - wave.elevation(x, t - dt)) / (2 * dt);
    EXPECT_NEAR(wave.at(x, 0.0, t).w_m_per_s, deta, 1e-8) << depth;
  }
}

TEST(LinearWave, DeepWaterStokesDrift) {
  w::LinearWave wave(w::wave_from_frequency(0.5, 0.125, w::kDeepWater));
  const auto& p = wave.parameters();
  EXPECT_DOUBLE_EQ(wave.stokes_drift_surface_m_per_s(),
                   p.omega_rad_per_s * p.wave_number_rad_per_m * 0.25);
  // Finite depth: cosh(2kh) / (2 sinh^2 kh) factor.
  w::LinearWave shallow(w::wave_from_frequency(0.01, 0.86, 0.515));
  const auto& q = shallow.parameters();
  const double kh = q.wave_number_rad_per_m * q.depth_m;
  const double expected = q.omega_rad_per_s * q.wave_number_rad_per_m * 1e-4 * std::cosh(2 * kh) /
                          (2 * std::sinh(kh) * std::sinh(kh));
  EXPECT_NEAR(shallow.stokes_drift_surface_m_per_s(), expected, 1e-14);
}
