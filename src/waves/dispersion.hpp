#pragma once
// Linear water-wave dispersion omega^2 = g k tanh(k h), inverted to machine precision for
// kh from 1e-6 to beyond 1e3, with deep (omega^2 = g k) and shallow (omega = k sqrt(g h))
// water as special cases. Shared by waves, transducers, twin and theory.

#include <limits>

namespace wavetank::waves {

inline constexpr double kGravity_m_per_s2 = 9.81;  // PHYSICS.md uses g = 9.81
inline constexpr double kPi = 3.14159265358979323846;
/// Marks infinitely deep water where a depth is expected.
inline constexpr double kDeepWater = std::numeric_limits<double>::infinity();

/// Which relation a result used, so outputs can say so.
enum class DepthRegime { kDeep, kFinite };

/// Wave number (rad/m) for angular frequency omega (rad/s) in water of depth `depth_m`
/// (kDeepWater for deep water). Throws InputError for non-positive omega or depth.
double wave_number(double omega_rad_per_s, double depth_m, double g = kGravity_m_per_s2);
/// Deep-water wave number omega^2 / g.
double wave_number_deep(double omega_rad_per_s, double g = kGravity_m_per_s2);
/// Shallow-water wave number omega / sqrt(g h).
double wave_number_shallow(double omega_rad_per_s, double depth_m, double g = kGravity_m_per_s2);
/// Angular frequency for wave number k in depth h (kDeepWater allowed).
double angular_frequency(double k_rad_per_m, double depth_m, double g = kGravity_m_per_s2);
/// Solves x tanh x = y for x >= 0 (y = omega^2 h / g >= 0) to machine precision.
double solve_x_tanh_x(double y);
/// Phase speed and group speed (m/s).
double phase_speed(double k_rad_per_m, double depth_m, double g = kGravity_m_per_s2);
double group_speed(double k_rad_per_m, double depth_m, double g = kGravity_m_per_s2);

/// Overflow-safe hyperbolic ratios used by pressure response and kinematics.
/// cosh(a) / cosh(b) for 0 <= a <= b (b may be +inf: deep water).
double cosh_ratio(double a, double b);
/// sinh(a) / sinh(b) for 0 <= a <= b, b > 0.
double sinh_ratio(double a, double b);
/// cosh(a) / sinh(b) for 0 <= a <= b, b > 0.
double cosh_over_sinh(double a, double b);

/// Pressure response factor cosh(k (h - z)) / cosh(k h) at depth z below calm water.
double pressure_response(double k_rad_per_m, double depth_m, double sensor_depth_m);

}  // namespace wavetank::waves
