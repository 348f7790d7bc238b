// The orientation update against independent truth: rotate(q, omega, dt) is the exact turn
// exp(omega dt) (Eigen's AngleAxis of angle |omega| dt about omega / |omega|, through libm),
// for a step's small turns (the cos / sin series of the half angle) and for large ones (libm),
// and it keeps the quaternion unit over many steps.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

#include "twin/integrator.hpp"

namespace wavetank::twin {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

TEST(Integrator, RotateIsTheExactTurnToRounding) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  long small = 0, large = 0;
  for (int n = 0; n < 20000; ++n) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    // Half angles from 1e-9 to 0.6 rad: the series (below 1e-2) and libm beyond.
    const double half = std::pow(10.0, -9.0 + 8.8 * (0.5 + 0.5 * u(rng)));
    const double dt = 2.4e-3;
    const Eigen::Vector3d omega = (2.0 * half / dt) * axis;
    const Eigen::Quaterniond want =
        (Eigen::Quaterniond(Eigen::AngleAxisd(2.0 * half, axis)) * q).normalized();
    const Eigen::Quaterniond got = rotate(q, omega, dt);
    // The same rotation (q and -q are one): components within a few ulps.
    const double sign = got.coeffs().dot(want.coeffs()) < 0.0 ? -1.0 : 1.0;
    ASSERT_LE((sign * got.coeffs() - want.coeffs()).cwiseAbs().maxCoeff(), 8.0 * kEps)
        << "half angle " << half;
    ASSERT_LE(std::fabs(got.squaredNorm() - 1.0), 4.0 * kEps);
    (half < 1e-2 ? small : large) += 1;
  }
  EXPECT_GT(small, 10000);
  EXPECT_GT(large, 2000);
  // No turn: q itself.
  const Eigen::Quaterniond q(0.5, 0.5, 0.5, 0.5);
  EXPECT_EQ(rotate(q, Eigen::Vector3d::Zero(), 1e-3).coeffs(), q.coeffs());
}

TEST(Integrator, RotateStaysUnitOverAMillionSteps) {
  // A steady spin for 1e6 steps: the norm's rounding does not random-walk away (each step
  // normalises), and the accumulated angle is the spin's to the accumulated rounding.
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const Eigen::Vector3d omega(0.0, 0.0, 0.4);  // rad/s about z
  const double dt = 2.4e-3;
  const long steps = 1000000;
  for (long i = 0; i < steps; ++i) q = rotate(q, omega, dt);
  EXPECT_LE(std::fabs(q.squaredNorm() - 1.0), 4.0 * kEps);
  // The turn about z by 0.4 x 2400 s = 960 rad: q = (cos 480, 0, 0, sin 480). One rounding of
  // a few ulps per step, 1e6 steps: 1e-9 relative is generous and still far from a wrong angle.
  const double half = 0.5 * 0.4 * dt * steps;
  EXPECT_NEAR(q.w(), std::cos(half), 1e-9);
  EXPECT_NEAR(q.z(), std::sin(half), 1e-9);
}

}  // namespace
}  // namespace wavetank::twin
