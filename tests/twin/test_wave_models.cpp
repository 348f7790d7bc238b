// The twin's switchable wave models against independent truth: damping by the ice
// (wave.attenuation: A0 exp(-alpha (x - x_e)) for the surface and the orbital velocity,
// continuity at the edge, a floe under the cover heaving with the decayed amplitude) and
// second-order Stokes kinematics (wave.theory: stokes2: the Dean & Dalrymple surface and the
// finite differences of a separately coded potential, the second-order kinematic surface
// condition, the deep-water limit, zero mean level); strict scene keys; the kinematics near a
// local surface's reference (the centre of buoyancy's fast path) against LinearWave's.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "floe_experiments.hpp"
#include "twin/simulation.hpp"
#include "twin/small_angle.hpp"
#include "twin/twin.hpp"
#include "twin/wave_field.hpp"

namespace wavetank::twin {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.81;

WaveSpec spec(double amplitude, double frequency) {
  WaveSpec w;
  w.amplitude_m = amplitude;
  w.frequency_hz = frequency;
  w.ramp_periods = 0.0;  // no ramp: the field itself
  return w;
}

// The amplitude of a first-order signal s(t) = a cos(phase - omega t) from two samples a
// quarter period apart: sqrt(s(t)^2 + s(t + T/4)^2) = a exactly.
template <class F>
double quadrature_amplitude(F signal, double t, double period) {
  const double a = signal(t), b = signal(t + 0.25 * period);
  return std::hypot(a, b);
}

// ---------- the kinematics near a local surface's reference ----------

TEST(WaveKinematicsNear, AgreesWithTheLibraryKinematicsToRounding) {
  // kinematics_near (phase by angle addition from the reference, e^{kz} by its series) against
  // kinematics (LinearWave::at: std::cos / sin / exp of the phase computed at x): a field wave
  // (deep, A = 1.5 m, 80 m), a tank wave (0.515 m deep) and one with both switchable models,
  // inside the ramp and after it, at floe centres up to 600 m out, offsets within a floe's
  // reach, depths from under the floe to above calm water. Tolerance: the two phases are
  // rounded differently, by up to an ulp of |theta| each (theta ~ k x ~ 50 rad at 600 m), and
  // the angle addition and series add a few ulps: 4 eps (|theta| + 1) of each component's scale.
  struct Case {
    WaveSpec w;
    double depth, reach;
  };
  WaveSpec field = spec(1.5, std::sqrt(kG * 2.0 * kPi / 80.0) / (2.0 * kPi));
  field.ramp_periods = 3.0;
  WaveSpec tank = spec(0.02, 0.86);
  tank.ramp_periods = 3.0;
  WaveSpec models = tank;
  models.theory = WaveTheory::kStokes2;
  models.attenuation_per_m = 0.2;
  models.attenuation_from_x_m = 0.1;
  models.stokes_drift = true;
  const double inf = std::numeric_limits<double>::infinity();
  const Case cases[] = {{field, inf, 0.58}, {tank, 0.515, 0.036}, {models, 0.515, 0.036}};
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  long checked = 0, series = 0;
  for (const Case& c : cases) {
    const WaveField f(c.w, c.depth, kG);
    const auto& p = f.wave().parameters();
    const double a = p.amplitude_m, omega = p.omega_rad_per_s, k = p.wave_number_rad_per_m;
    for (double t : {0.7, 5.3, 40.1}) {
      const WaveInstant now = f.instant(t);
      EXPECT_EQ(now.ramp, f.ramp(t));
      for (double x_ref : {0.3, 17.9, 301.4, 599.2}) {
        const LocalSurface s = f.local(x_ref, now, c.reach);
        for (double dx : {-1.0, -0.6, 0.0, 0.37, 1.0}) {
          const double x = x_ref + dx * c.reach;
          const double theta = std::fabs(k * x) + omega * t + 1.0;
          series += std::fabs(k * dx * c.reach) <= 0.1;
          for (double z : {-0.3 * c.reach, -0.1 * c.reach, 0.0, 0.02 * c.reach}) {
            const waves::Kinematics want = f.kinematics(x, z, t);
            const waves::Kinematics got = f.kinematics_near(s, x, z, now);
            const double tol = 4.0 * kEps * theta;
            EXPECT_NEAR(got.eta_m, want.eta_m, tol * a);
            EXPECT_NEAR(got.u_m_per_s, want.u_m_per_s, tol * a * omega);
            EXPECT_NEAR(got.w_m_per_s, want.w_m_per_s, tol * a * omega);
            EXPECT_NEAR(got.ax_m_per_s2, want.ax_m_per_s2, tol * a * omega * omega);
            EXPECT_NEAR(got.az_m_per_s2, want.az_m_per_s2, tol * a * omega * omega);
            ++checked;
          }
        }
      }
    }
  }
  EXPECT_EQ(checked, 3 * 3 * 4 * 5 * 4);
  EXPECT_GT(series, 0);  // the fast path was taken
}

TEST(WaveKinematicsNear, PhaseTableIsTheExactPhaseToRounding) {
  // local() with the phase table: cos / sin of k x from the nearest node by the series, then
  // the time part (phase - omega t) by angle addition. Truth: the phase summed and its cos /
  // sin taken in long double (64-bit mantissa) from the same double inputs. The table path
  // rounds phase - omega t (up to an ulp of it, as the library path does) and adds a few
  // roundings for the node, the series and two angle additions, but not k x's (the nodes are
  // tabulated in long double; the library path's error grows as eps |k x|): measured at most
  // 0.92 eps (1 + |phase - omega t|); 4 eps (1 + |phase - omega t|). Points outside the table
  // take the library path: bitwise the untabulated field's.
  WaveSpec field = spec(1.5, std::sqrt(kG * 2.0 * kPi / 80.0) / (2.0 * kPi));
  field.phase_rad = 0.7;
  WaveSpec tank = spec(0.02, 0.86);
  tank.phase_rad = -2.1;
  struct Case {
    WaveSpec w;
    double depth, from, to;
  };
  const Case cases[] = {{field, std::numeric_limits<double>::infinity(), -310.0, 910.0},
                        {tank, 0.515, -2.0, 14.0}};
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  long tabulated = 0, outside = 0;
  double worst = 0.0;  // in units of eps (1 + |time phase|)
  for (const Case& c : cases) {
    WaveField plain(c.w, c.depth, kG);
    WaveField f(c.w, c.depth, kG);
    f.tabulate_phase(c.from, c.to);
    const auto& p = f.wave().parameters();
    const double kd = p.direction * p.wave_number_rad_per_m;
    for (double t : {0.0, 0.7, 40.1, 2999.3, 7999.9}) {
      const WaveInstant now = f.instant(t);
      const double time_phase = std::fabs(p.phase_rad - p.omega_rad_per_s * t);
      for (int i = 0; i <= 4000; ++i) {
        // Across the table and 5 % beyond either end, nodes and midpoints included.
        const double x = c.from + (c.to - c.from) * (-0.05 + 1.1 * i / 4000.0);
        const LocalSurface s = f.local(x, now, 0.5);
        const long double theta = static_cast<long double>(kd) * x -
                                  static_cast<long double>(p.omega_rad_per_s) * t + p.phase_rad;
        const double tol = 4.0 * kEps * (1.0 + time_phase);
        if (x < c.from || x > c.to) {
          const LocalSurface lib = plain.local(x, now, 0.5);
          EXPECT_EQ(s.cos_ref, lib.cos_ref) << x;
          EXPECT_EQ(s.sin_ref, lib.sin_ref) << x;
          ++outside;
          continue;
        }
        const double ec = std::fabs(s.cos_ref - static_cast<double>(std::cos(theta)));
        const double es = std::fabs(s.sin_ref - static_cast<double>(std::sin(theta)));
        EXPECT_LT(ec, tol) << x << " " << t;
        EXPECT_LT(es, tol) << x << " " << t;
        worst = std::max(worst, std::max(ec, es) / (kEps * (1.0 + time_phase)));
        ++tabulated;
      }
    }
  }
  EXPECT_GT(tabulated, 30000);
  EXPECT_GT(outside, 3000);
  std::printf("phase table against long double: worst %.2f eps (1 + |time phase|)\n", worst);
}

TEST(WaveKinematicsNear, SmallExpIsTheLibraryExpWithinAnUlp) {
  // The series of e^u on |u| <= 0.1 (the deep-water profile near the surface): truncation
  // 3e-17, Horner's rounding about an ulp; checked on 20001 points against std::exp.
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  double worst = 0.0;
  for (int i = -10000; i <= 10000; ++i) {
    const double u = 1e-5 * i;
    const double e = std::exp(u);
    worst = std::max(worst, std::fabs(small_exp(u) - e) / e);
  }
  EXPECT_LE(worst, 2.0 * kEps);
}

// ---------- wave.attenuation ----------

TEST(WaveAttenuation, SurfaceAndOrbitalVelocityDecayAsExpMinusAlphaX) {
  const double depth = 0.515, alpha = 0.2, x_edge = 1.0, a0 = 0.02;
  WaveSpec w = spec(a0, 0.86);
  w.attenuation_per_m = alpha;
  w.attenuation_from_x_m = x_edge;
  const WaveField field(w, depth, kG);
  const double k = field.wave().parameters().wave_number_rad_per_m;
  const double omega = field.wave().parameters().omega_rad_per_s;
  const double period = 2 * kPi / omega;
  ASSERT_LT(alpha, 0.1 * k);  // the slowly varying regime: no warning
  EXPECT_TRUE(field.validity_warnings().empty());
  const double z = -0.1;
  // Linear orbital speeds at z (independent: std::cosh / std::sinh).
  const double u_profile = omega * std::cosh(k * (z + depth)) / std::sinh(k * depth);
  const double w_profile = omega * std::sinh(k * (z + depth)) / std::sinh(k * depth);
  for (double x : {-3.0, 0.5, 1.0, 1.7, 3.0, 6.0, 11.0}) {
    const double expected = a0 * (x > x_edge ? std::exp(-alpha * (x - x_edge)) : 1.0);
    for (double t : {0.13, 2.71}) {
      const double eta =
          quadrature_amplitude([&](double s) { return field.elevation(x, s); }, t, period);
      EXPECT_NEAR(eta / expected, 1.0, 1e-12) << "x " << x;
      const double u = quadrature_amplitude(
          [&](double s) { return field.kinematics(x, z, s).u_m_per_s; }, t, period);
      EXPECT_NEAR(u / (expected * u_profile), 1.0, 1e-12) << "x " << x;
      const double wz = quadrature_amplitude(
          [&](double s) { return field.kinematics(x, z, s).w_m_per_s; }, t, period);
      EXPECT_NEAR(wz / (expected * w_profile), 1.0, 1e-12) << "x " << x;
      // The acceleration is the time derivative of the velocity (central difference).
      const double h = 1e-5;
      const waves::Kinematics kin = field.kinematics(x, z, t);
      const double dudt =
          (field.kinematics(x, z, t + h).u_m_per_s - field.kinematics(x, z, t - h).u_m_per_s) /
          (2 * h);
      EXPECT_NEAR(kin.ax_m_per_s2, dudt, 1e-8 * expected * u_profile * omega);
      // The local surface used by the buoyancy quadrature agrees point by point.
      const LocalSurface local = field.local(x, t, 0.05);
      for (double dx : {-0.04, 0.0, 0.03}) {
        EXPECT_NEAR(local.elevation(x + dx), field.elevation(x + dx, t), 1e-12 * a0);
      }
    }
  }
  EXPECT_DOUBLE_EQ(field.attenuation_factor(11.0), std::exp(-alpha * 10.0));
}

TEST(WaveAttenuation, ContinuousAtTheEdge) {
  WaveSpec w = spec(0.02, 0.86);
  w.attenuation_per_m = 0.3;
  w.attenuation_from_x_m = 2.0;
  const WaveField field(w, 0.515, kG);
  const double k = field.wave().parameters().wave_number_rad_per_m;
  for (double t : {0.0, 0.4, 1.1}) {
    const double below = field.elevation(2.0 - 1e-9, t), above = field.elevation(2.0 + 1e-9, t);
    // The surface is continuous: across 2e-9 m it changes by at most its slope A (k + alpha)
    // (the slope jumps by alpha A: a kink, not a step).
    EXPECT_NEAR(below, above, 2e-9 * 0.02 * (k + 0.3));
    const auto kb = field.kinematics(2.0 - 1e-9, -0.05, t),
               ka = field.kinematics(2.0 + 1e-9, -0.05, t);
    EXPECT_NEAR(kb.u_m_per_s, ka.u_m_per_s, 1e-9);
    EXPECT_NEAR(kb.w_m_per_s, ka.w_m_per_s, 1e-9);
  }
  EXPECT_EQ(field.attenuation_factor(2.0), 1.0);
}

TEST(WaveAttenuation, FloeUnderTheCoverHeavesWithTheDecayedAmplitude) {
  // A small floe in a long deep-water wave (lambda = 39 m, kD = 0.008) follows the surface
  // (WaveResponse.SmallFloeInALongWaveFollowsTheSurface); 30 m under a cover with alpha = 0.01
  // it heaves at A0 e^{-0.3} = 0.74 A0. alpha / k = 0.06: slowly varying.
  Scene s = testing::long_wave_block();
  s.wave.attenuation_per_m = 0.01;
  s.wave.attenuation_from_x_m = 0.0;
  const testing::SurfaceFollowing r = testing::follow_surface(s, 30.0, 12.0, 30.0);
  const double heave = r.max_heave_m, x_min = r.x_min_m, x_max = r.x_max_m;
  // The floe samples A(x) over its orbit (+-A, plus a slow drift): the expected amplitude is
  // the decay over that span; the floe's own heave error is < 1 % (the no-cover test).
  const double expected_hi = 0.1 * std::exp(-0.01 * x_min);
  const double expected_lo = 0.1 * std::exp(-0.01 * x_max);
  EXPECT_LT(heave, expected_hi * 1.01);
  EXPECT_GT(heave, expected_lo * 0.99);
  EXPECT_LT(heave, 0.8 * 0.1);  // clearly decayed (0.74 A0), not the open-water A0
}

// ---------- wave.theory: stokes2 ----------

// The second-order potential and surface, coded from Dean & Dalrymple (1991) eq 11.x directly
// with std::cosh / std::sinh (moderate kh only), theta = k x - omega t.
struct Stokes2Reference {
  double a, k, omega, h;
  double phi(double x, double z, double t) const {
    const double th = k * x - omega * t;
    return a * omega / k * std::cosh(k * (z + h)) / std::sinh(k * h) * std::sin(th) +
           3.0 / 8.0 * a * a * omega * std::cosh(2 * k * (z + h)) / std::pow(std::sinh(k * h), 4) *
               std::sin(2 * th);
  }
  double eta(double x, double t) const {
    const double th = k * x - omega * t;
    return a * std::cos(th) + k * a * a / 4 * std::cosh(k * h) * (2 + std::cosh(2 * k * h)) /
                                  std::pow(std::sinh(k * h), 3) * std::cos(2 * th);
  }
};

TEST(Stokes2, SurfaceAndKinematicsMatchTheSecondOrderPotential) {
  const double depth = 0.515, a = 0.02;
  WaveSpec w = spec(a, 0.86);
  w.theory = WaveTheory::kStokes2;
  const WaveField field(w, depth, kG);
  const auto& p = field.wave().parameters();
  const Stokes2Reference ref{a, p.wave_number_rad_per_m, p.omega_rad_per_s, depth};
  const double scale_u = a * ref.omega, scale_a = scale_u * ref.omega;
  const double dx = 1e-5, dt = 1e-4;
  for (double x : {0.0, 0.37, 1.9}) {
    for (double t : {0.0, 0.21, 0.83}) {
      EXPECT_NEAR(field.elevation(x, t), ref.eta(x, t), 1e-14);
      const LocalSurface local = field.local(x, t, 0.05);
      EXPECT_NEAR(local.elevation(x + 0.02), ref.eta(x + 0.02, t), 1e-12 * a);
      for (double z : {0.0, -0.1, -0.4}) {
        const waves::Kinematics kin = field.kinematics(x, z, t);
        auto u = [&](double tt) {
          return (ref.phi(x + dx, z, tt) - ref.phi(x - dx, z, tt)) / (2 * dx);
        };
        const double wz = (ref.phi(x, z + dx, t) - ref.phi(x, z - dx, t)) / (2 * dx);
        auto wt = [&](double tt) {
          return (ref.phi(x, z + dx, tt) - ref.phi(x, z - dx, tt)) / (2 * dx);
        };
        // Central differences: truncation (k dx)^2 / 6 ~ 2e-10, round-off ~ 1e-11 relative.
        EXPECT_NEAR(kin.u_m_per_s, u(t), 1e-8 * scale_u) << x << " " << z << " " << t;
        EXPECT_NEAR(kin.w_m_per_s, wz, 1e-8 * scale_u) << x << " " << z << " " << t;
        // (omega dt)^2 / 6 ~ 5e-8 relative for the time derivative.
        EXPECT_NEAR(kin.ax_m_per_s2, (u(t + dt) - u(t - dt)) / (2 * dt), 1e-6 * scale_a);
        EXPECT_NEAR(kin.az_m_per_s2, (wt(t + dt) - wt(t - dt)) / (2 * dt), 1e-6 * scale_a);
      }
    }
  }
  // The second harmonic is not negligible here (kh = 1.6, kA = 0.06): A2 / A = 0.043.
  EXPECT_GT(field.second_order_amplitude_m() / a, 0.04);
  EXPECT_TRUE(field.validity_warnings().empty());
}

TEST(Stokes2, SecondOrderKinematicSurfaceCondition) {
  // At second order the kinematic condition w = eta_t + u eta_x on z = eta, Taylor-expanded
  // to z = 0, reads w2 = eta2_t + u1 eta1_x - eta1 dw1/dz: it ties the surface's second
  // harmonic to the potential's. Checked from the model's own outputs, stokes2 minus linear.
  for (double depth : {0.3, 0.515, 2.0}) {
    WaveSpec lin = spec(0.015, 0.86);
    WaveSpec st = lin;
    st.theory = WaveTheory::kStokes2;
    const WaveField f1(lin, depth, kG), f2(st, depth, kG);
    const double k = f1.wave().parameters().wave_number_rad_per_m;
    const double omega = f1.wave().parameters().omega_rad_per_s;
    const double h = 1e-6;
    for (double t : {0.05, 0.3, 0.77}) {
      const double x = 0.2;
      auto eta2 = [&](double tt) { return f2.elevation(x, tt) - f1.elevation(x, tt); };
      const double eta2_t = (eta2(t + h) - eta2(t - h)) / (2 * h);
      const double eta1_x = (f1.elevation(x + h, t) - f1.elevation(x - h, t)) / (2 * h);
      const double eta1 = f1.elevation(x, t);
      const double u1 = f1.kinematics(x, 0.0, t).u_m_per_s;
      const double dw1dz =
          (f1.kinematics(x, 0.0, t).w_m_per_s - f1.kinematics(x, -h, t).w_m_per_s) / h;
      const double w2 = f2.kinematics(x, 0.0, t).w_m_per_s - f1.kinematics(x, 0.0, t).w_m_per_s;
      const double scale = k * 0.015 * 0.015 * omega / std::pow(std::tanh(k * depth), 3);
      EXPECT_NEAR(w2, eta2_t + u1 * eta1_x - eta1 * dw1dz, 1e-5 * scale) << "h " << depth;
    }
  }
}

TEST(Stokes2, DeepWaterLimitWithoutOverflow) {
  // kh -> infinity: A2 -> k A^2 / 2, the second-order velocity vanishes; kh = 25 and 1e3 give
  // the infinite-depth field (no cosh/sinh overflow: sinh^4 kh would be 1e86 and inf).
  const double a = 0.01;
  WaveSpec w = spec(a, 1.5);
  w.theory = WaveTheory::kStokes2;
  const WaveField deep(w, waves::kDeepWater, kG);
  const double k = deep.wave().parameters().wave_number_rad_per_m;
  EXPECT_NEAR(deep.second_order_amplitude_m(), 0.5 * k * a * a, 1e-15);
  for (double kh : {25.0, 1000.0}) {
    const WaveField finite(w, kh / k, kG);
    EXPECT_NEAR(finite.second_order_amplitude_m() / deep.second_order_amplitude_m(), 1.0, 1e-12);
    for (double z : {0.0, -0.05, -0.3, 0.004}) {
      for (double t : {0.1, 0.5}) {
        const auto a1 = finite.kinematics(0.3, z, t), a2 = deep.kinematics(0.3, z, t);
        EXPECT_TRUE(std::isfinite(a1.u_m_per_s) && std::isfinite(a1.az_m_per_s2));
        EXPECT_NEAR(a1.eta_m, a2.eta_m, 1e-15);
        EXPECT_NEAR(a1.u_m_per_s, a2.u_m_per_s, 1e-12);
        EXPECT_NEAR(a1.w_m_per_s, a2.w_m_per_s, 1e-12);
        EXPECT_NEAR(a1.ax_m_per_s2, a2.ax_m_per_s2, 1e-11);
        EXPECT_NEAR(a1.az_m_per_s2, a2.az_m_per_s2, 1e-11);
      }
    }
  }
  // Deep water: the second order changes the surface only, not the water's motion.
  WaveSpec lin = w;
  lin.theory = WaveTheory::kLinear;
  const WaveField deep_linear(lin, waves::kDeepWater, kG);
  const auto s = deep.kinematics(0.3, -0.02, 0.4), l = deep_linear.kinematics(0.3, -0.02, 0.4);
  EXPECT_EQ(s.u_m_per_s, l.u_m_per_s);
  EXPECT_NEAR(s.eta_m - l.eta_m, 0.5 * k * a * a * std::cos(2 * (k * 0.3 - 2 * kPi * 1.5 * 0.4)),
              1e-15);
}

TEST(Stokes2, SecondOrderTermAveragesToZeroOverAPeriod) {
  // The mean water level and the mean Eulerian velocity of the second harmonic are zero: the
  // trapezoid rule over a whole period is exact for a trigonometric polynomial of degree < N.
  WaveSpec w = spec(0.02, 0.86);
  w.theory = WaveTheory::kStokes2;
  const WaveField field(w, 0.515, kG);
  WaveSpec lin = w;
  lin.theory = WaveTheory::kLinear;
  const WaveField linear(lin, 0.515, kG);
  const double period = field.period_s();
  const int n = 64;
  double eta = 0, eta2_abs = 0, u2 = 0;
  for (int i = 0; i < n; ++i) {
    const double t = period * i / n;
    eta += field.elevation(0.4, t) / n;
    const double second = field.elevation(0.4, t) - linear.elevation(0.4, t);
    eta2_abs += std::fabs(second) / n;
    u2 +=
        (field.kinematics(0.4, -0.1, t).u_m_per_s - linear.kinematics(0.4, -0.1, t).u_m_per_s) / n;
  }
  EXPECT_NEAR(eta, 0.0, 1e-16);
  EXPECT_NEAR(u2, 0.0, 1e-16);
  EXPECT_GT(eta2_abs, 1e-4);  // the second harmonic is there (mean |A2 cos 2theta| = 2 A2 / pi)
}

TEST(Stokes2, RampedAccelerationIsTheTimeDerivativeOfTheRampedVelocity) {
  // During the start-up ramp, with both models on, the acceleration the floes feel is d/dt of
  // the velocity they feel (r a + r' u over both orders), by central differences.
  WaveSpec w = spec(0.02, 0.86);
  w.ramp_periods = 3.0;
  w.theory = WaveTheory::kStokes2;
  w.attenuation_per_m = 0.2;
  w.attenuation_from_x_m = 0.0;
  const WaveField field(w, 0.515, kG);
  const double omega = field.wave().parameters().omega_rad_per_s;
  const double h = 1e-5, scale = 0.02 * omega * omega;
  for (double t : {0.3, 1.7, 3.2}) {
    for (double x : {-0.5, 0.8}) {
      for (double z : {-0.2, 0.0}) {
        const waves::Kinematics k = field.kinematics(x, z, t);
        const auto before = field.kinematics(x, z, t - h), after = field.kinematics(x, z, t + h);
        EXPECT_NEAR(k.ax_m_per_s2, (after.u_m_per_s - before.u_m_per_s) / (2 * h), 1e-7 * scale);
        EXPECT_NEAR(k.az_m_per_s2, (after.w_m_per_s - before.w_m_per_s) / (2 * h), 1e-7 * scale);
        EXPECT_NEAR(k.eta_m, field.elevation(x, t), 1e-15);
      }
    }
  }
  EXPECT_LT(field.ramp(1.7), 1.0);  // inside the ramp
}

TEST(Stokes2, LocalSurfaceSlopeBoundHoldsWithBothModels) {
  // |d eta / dx| <= slope_bound() (sampled by central differences across the ice edge), and
  // the bound is A k exactly without the models.
  WaveSpec w = spec(0.03, 0.86);
  w.theory = WaveTheory::kStokes2;
  w.attenuation_per_m = 0.25;
  w.attenuation_from_x_m = 0.5;
  const WaveField field(w, 0.3, kG);
  double worst = 0, bound = 0;
  for (double t = 0; t < field.period_s(); t += 0.01) {
    const LocalSurface s = field.local(0.5, t, 0.05);
    bound = s.slope_bound();
    for (double x = 0.45; x <= 0.55; x += 0.001) {
      worst = std::max(worst, std::fabs(s.elevation(x + 1e-7) - s.elevation(x - 1e-7)) / 2e-7);
    }
  }
  EXPECT_LE(worst, bound);
  EXPECT_GT(worst, 0.5 * bound);  // and not a vacuous bound
  const WaveField linear(spec(0.03, 0.86), 0.3, kG);
  const LocalSurface l = linear.local(0.5, 0.2, 0.05);
  EXPECT_EQ(l.slope_bound(), 0.03 * linear.wave().parameters().wave_number_rad_per_m);
}

TEST(Stokes2, WarnsOutsideItsRange) {
  // kh = 0.3 with A = 2 cm in 10 cm of water: Ursell H L^2 / h^3 = 1.8e4 / ... >> 26 and
  // A2 / A > 1/4 (a secondary crest).
  const double depth = 0.1;
  const double k = 0.3 / depth;
  const double omega = std::sqrt(kG * k * std::tanh(k * depth));
  WaveSpec w = spec(0.02, omega / (2 * kPi));
  w.theory = WaveTheory::kStokes2;
  const WaveField shallow(w, depth, kG);
  const auto warnings = shallow.validity_warnings();
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("secondary crest"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("Ursell"), std::string::npos) << warnings[1];
}

TEST(Stokes2, RunReportsTheModelAndItsWarnings) {
  // Through simulate(): a shallow stokes2 scene with one floe, 0.2 s: the JSON carries the
  // model settings and the validity warnings (the run's `warnings`).
  const Scene s = parse_scene(R"(domain: {barrier_x_m: 5, width_m: 1, water_depth_m: 0.1}
wave: {amplitude_m: 0.02, wavelength_m: 2.0, theory: stokes2,
       attenuation: {rate_per_m: 0.05, from_x_m: 1.0}}
floes: {size_m: 0.05, thickness_m: 0.006}
hydrodynamics: {added_mass: {heave: 1.0}}
supply: {placed: [{position_m: [2.0, 0.5, 0.0]}]}
run: {duration_s: 0.2}
)",
                              "s.scene.yaml");
  const nlohmann::json j = simulate(s, SimulationOptions{});
  EXPECT_EQ(j["settings"]["wave_theory"], "stokes2");
  EXPECT_GT(j["settings"]["second_order_amplitude_m"].get<double>(), 0.25 * 0.02);
  EXPECT_EQ(j["settings"]["attenuation_per_m"], 0.05);
  EXPECT_EQ(j["settings"]["added_mass_coefficients"]["heave"], 1.0);
  int stokes_warnings = 0;
  for (const auto& w : j["warnings"])
    stokes_warnings += w.get<std::string>().rfind("stokes2", 0) == 0;
  EXPECT_EQ(stokes_warnings, 2) << j["warnings"].dump();
}

// ---------- scene keys ----------

const char* kBase = R"(domain: {barrier_x_m: 5, width_m: 1, water_depth_m: 0.5}
floes: {size_m: 0.05, thickness_m: 0.006}
)";

TEST(WaveModelKeys, ParseAndValidate) {
  const Scene s =
      parse_scene(std::string(kBase) +
                      "wave: {amplitude_m: 0.02, frequency_hz: 0.86, theory: stokes2, attenuation: "
                      "{rate_per_m: 0.1, from_x_m: 2.5}}\n"
                      "hydrodynamics: {added_mass: {heave: 1.2, surge: 0.3}}\n",
                  "m.scene.yaml");
  EXPECT_EQ(s.wave.theory, WaveTheory::kStokes2);
  EXPECT_EQ(s.wave.attenuation_per_m, 0.1);
  EXPECT_EQ(s.wave.attenuation_from_x_m, 2.5);
  EXPECT_EQ(s.hydro.added_mass_heave, 1.2);
  EXPECT_EQ(s.hydro.added_mass_surge, 0.3);
  EXPECT_EQ(s.hydro.added_mass_sway, 0.0);
  const Scene scalar = parse_scene(std::string(kBase) +
                                       "wave: {amplitude_m: 0.02, frequency_hz: 0.86}\n"
                                       "hydrodynamics: {added_mass: 0.5}\n",
                                   "m.scene.yaml");
  EXPECT_EQ(scalar.hydro.added_mass_surge, 0.5);
  EXPECT_EQ(scalar.hydro.added_mass_sway, 0.5);
  EXPECT_EQ(scalar.hydro.added_mass_heave, 0.5);
  EXPECT_EQ(scalar.wave.theory, WaveTheory::kLinear);  // defaults: every model off
  EXPECT_EQ(scalar.wave.attenuation_per_m, 0.0);
  // from_x_m defaults to the initial cover's upwave edge.
  const Scene edge = parse_scene(std::string(kBase) +
                                     "wave: {amplitude_m: 0.02, frequency_hz: 0.86, "
                                     "attenuation: {rate_per_m: 0.1}}\n"
                                     "supply: {initial: {concentration: 0.8, x_from_m: 1.5, "
                                     "x_to_m: 4.0}}\n",
                                 "m.scene.yaml");
  EXPECT_EQ(edge.wave.attenuation_from_x_m, 1.5);

  // Refused (exit 2) naming the key: the text after the wave's frequency, the key.
  const std::string wave = std::string(kBase) + "wave: {amplitude_m: 0.02, frequency_hz: 0.86";
  const struct {
    const char* rest;
    const char* key;
  } refused[] = {
      {", theory: stokes5}", "wave.theory"},
      {", attenuation: {rate_per_m: 0.1}}", "wave.attenuation"},  // no cover to default to
      {", attenuation: {rate_per_m: 0.1, from_x_m: 0, edge: 1}}", "wave.attenuation.edge"},
      {", attenuation: {rate_per_m: -0.1, from_x_m: 0}}", "wave.attenuation.rate_per_m"},
      // k = 3.0 rad/m here: a rate of 5 1/m is not slowly varying.
      {", attenuation: {rate_per_m: 5, from_x_m: 0}}", "wave.attenuation.rate_per_m"},
      {"}\nhydrodynamics: {added_mass: {heave: -1}}", "hydrodynamics.added_mass.heave"},
      {"}\nhydrodynamics: {added_mass: {pitch: 1}}", "hydrodynamics.added_mass.pitch"},
      {"}\nhydrodynamics: {added_mass: [1, 2]}", "hydrodynamics.added_mass"},
  };
  for (const auto& r : refused) {
    const std::string field = testing::refused_field(wave + r.rest + "\n", "m.scene.yaml");
    EXPECT_NE(field.find(r.key), std::string::npos) << r.rest << " -> '" << field << "'";
  }
}

}  // namespace
}  // namespace wavetank::twin
