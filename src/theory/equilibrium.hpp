#pragma once
// Dai, Shen, Hopkins & Ackley (2004): equilibrium rafting thickness, equations (1)-(19).
// Dimensionless thickness u = h' = k h, steepness S = A k, D' = k D,
// beta = K_c C S^2 D'^2 / K_r'. See PHYSICS.md section 2.

#include <optional>

namespace wavetank::theory {

/// Default K_c/K_r' = 10^2.64: the intercept of the paper's frictionless DEM regression
/// (PHYSICS.md section 3), whose variables are h' = k h, S = A k, D' = k D as here. The
/// paper's tank intercept (-2.12) cannot be on this footing: with it a tank run (A = 2.6 cm,
/// k = 3.2 /m, D = 5 cm) would raft to h ~ 1e-6 m, while the tank piles were several layers.
inline constexpr double kDefaultKcOverKr = 436.5158322401661;

struct PileProperties {
  double porosity = 0.4;               // n; default: a loose pile of flat floes (assumption)
  double friction_angle_rad = 0.7854;  // phi; default 45 degrees (assumption)
  double ice_density_kg_m3 = 900.0;
  double water_density_kg_m3 = 1000.0;
};

/// Passive-failure coefficient (1 + sin phi) / (1 - sin phi), eq (1).
double passive_coefficient(double friction_angle_rad);
/// K = 0.5 (1 - n) rho_i g (1 - rho_i/rho_w), eq (4)-(8), in N/m^3.
double vertical_stress_coefficient(const PileProperties& pile, double g);
/// K_r = 0.5 (1+sin phi)/(1-sin phi) (1-n) rho_i g (1-rho_i/rho_w), eq (9)-(10), N/m^3.
double resistance_coefficient(const PileProperties& pile, double g);
/// K_r' = K_r / (rho_i g), dimensionless.
double resistance_coefficient_dimensionless(const PileProperties& pile);

/// beta = K_c C S^2 D'^2 / K_r' = (K_c/K_r') C (A k)^2 (k D)^2.
double beta(double kc_over_kr, double concentration, double steepness, double kd);

/// Exact equilibrium u > 0 of u^2 = (beta/2)(1 - e^{-2u}); robust for beta in [1e-300, 1e300]
/// (bracketed Newton on u - beta q(u), q(u) = (1 - e^{-2u})/(2u), no cancellation).
double exact_thickness(double beta);
/// Second-order truncation u = beta / (1 + beta), eqs (12)-(15) as derived in PHYSICS.md.
double truncated_thickness(double beta);
/// Small-amplitude law (16): u = beta.
double small_amplitude_thickness(double beta);
/// The paper's printed form u = beta / (1 - beta) (denominator K_r' - K_c S^2 D'^2).
/// Has a pole at beta = 1: returns nullopt for beta >= 1 (no physical value).
std::optional<double> as_published_thickness(double beta);

/// Driving force per unit width, eq (11): F = X (1 - e^{-2kh}) / (2k), N/m.
double driving_force_n_per_m(double kc, double concentration, double amplitude_m, double k,
                             double floe_diameter_m, double thickness_m, double ice_density,
                             double g);
/// Resisting force per unit width, eq (9): F_r = K_r h^2, N/m.
double resisting_force_n_per_m(double kr_n_per_m3, double thickness_m);

/// Boundary speed dx0/dt = V d C0 / (h - C0 d), eq (19); nullopt if h <= C0 d.
std::optional<double> boundary_speed_m_per_s(double drift_speed_m_per_s, double floe_thickness_m,
                                             double concentration0, double thickness_m);
/// Boundary position x0(t) = V d C0 t / (h - C0 d), eq (18).
std::optional<double> boundary_position_m(double drift_speed_m_per_s, double floe_thickness_m,
                                          double concentration0, double thickness_m, double t_s);

}  // namespace wavetank::theory
