// wavetank predict: equilibrium thickness and boundary speed from wave and floe parameters.

#include <cmath>
#include <optional>

#include "commands.hpp"
#include "core/error.hpp"
#include "theory/equilibrium.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::app {
namespace {

using theory::kDefaultKcOverKr;

struct PredictOptions {
  std::optional<double> amplitude_m, wave_height_m;
  std::optional<double> frequency_hz, wavelength_m, wave_number_rad_per_m;
  std::optional<double> water_depth_m;
  bool deep = false;
  double floe_diameter_m = 0.05;
  std::optional<double> floe_thickness_m;
  double ice_density = 900.0;
  double water_density = 1000.0;
  double porosity = 0.4;
  double friction_angle_deg = 45.0;
  std::optional<double> kc_over_kr, kc;
  double concentration = 1.0;
  std::optional<double> drift_speed_m_per_s;
  double incoming_concentration = 1.0;
  double boundary_time_s = 0.0;
};

void fail(const std::string& option, const std::string& problem) {
  throw InputError("", option, problem);
}

void require_positive(const std::optional<double>& v, const std::string& option) {
  if (v && !(*v > 0.0 && std::isfinite(*v))) fail(option, "expected a positive finite value");
}

void require_finite(double v, const std::string& option) {
  if (!std::isfinite(v)) fail(option, "expected a finite value");
}

nlohmann::json predict(const PredictOptions& o) {
  using namespace waves;
  require_positive(o.amplitude_m, "--amplitude-m");
  require_positive(o.wave_height_m, "--wave-height-m");
  require_positive(o.frequency_hz, "--frequency-hz");
  require_positive(o.wavelength_m, "--wavelength-m");
  require_positive(o.wave_number_rad_per_m, "--wave-number-rad-per-m");
  require_positive(o.water_depth_m, "--water-depth-m");
  require_positive(o.floe_thickness_m, "--floe-thickness-m");
  require_positive(o.kc_over_kr, "--kc-over-kr");
  require_positive(o.kc, "--kc");
  if (!(o.floe_diameter_m > 0) || !std::isfinite(o.floe_diameter_m)) {
    fail("--floe-diameter-m", "expected a positive finite value");
  }
  require_finite(o.water_density, "--water-density-kg-m3");
  require_finite(o.ice_density, "--ice-density-kg-m3");
  if (o.drift_speed_m_per_s) require_finite(*o.drift_speed_m_per_s, "--drift-speed-m-per-s");
  if (!(o.porosity >= 0 && o.porosity < 1)) fail("--porosity", "expected a value in [0, 1)");
  if (!(o.friction_angle_deg >= 0 && o.friction_angle_deg < 90)) {
    fail("--friction-angle-deg", "expected an angle in [0, 90) degrees");
  }
  if (!(o.ice_density > 0 && o.ice_density < o.water_density)) {
    fail("--ice-density-kg-m3", "expected 0 < ice density < water density");
  }
  if (!(o.concentration > 0 && o.concentration <= 1)) fail("--concentration", "expected (0, 1]");
  if (!(o.incoming_concentration > 0 && o.incoming_concentration <= 1)) {
    fail("--incoming-concentration", "expected (0, 1]");
  }
  if (o.amplitude_m.has_value() == o.wave_height_m.has_value()) {
    fail("--amplitude-m/--wave-height-m", "give exactly one of them");
  }
  const int wave_inputs =
      o.frequency_hz.has_value() + o.wavelength_m.has_value() + o.wave_number_rad_per_m.has_value();
  if (wave_inputs != 1) {
    fail("--frequency-hz/--wavelength-m/--wave-number-rad-per-m", "give exactly one of them");
  }
  if (o.deep == o.water_depth_m.has_value())
    fail("--water-depth-m/--deep", "give exactly one of them");
  if (o.kc_over_kr && o.kc) fail("--kc-over-kr/--kc", "give at most one of them");

  const double depth = o.deep ? kDeepWater : *o.water_depth_m;
  const double amplitude = o.amplitude_m ? *o.amplitude_m : 0.5 * *o.wave_height_m;
  double k = 0.0, omega = 0.0;
  if (o.frequency_hz) {
    omega = 2.0 * kPi * *o.frequency_hz;
    k = wave_number(omega, depth);
  } else {
    k = o.wavelength_m ? 2.0 * kPi / *o.wavelength_m : *o.wave_number_rad_per_m;
    omega = angular_frequency(k, depth);
  }
  theory::PileProperties pile;
  pile.porosity = o.porosity;
  pile.friction_angle_rad = o.friction_angle_deg * kPi / 180.0;
  pile.ice_density_kg_m3 = o.ice_density;
  pile.water_density_kg_m3 = o.water_density;
  const double kr_prime = theory::resistance_coefficient_dimensionless(pile);
  const double kc_over_kr = o.kc ? *o.kc / kr_prime : o.kc_over_kr.value_or(kDefaultKcOverKr);
  const double steepness = amplitude * k;
  const double kd = k * o.floe_diameter_m;
  const double b = theory::beta(kc_over_kr, o.concentration, steepness, kd);

  nlohmann::json out;
  nlohmann::json warnings = nlohmann::json::array();
  out["dispersion"] = o.deep ? "deep" : "finite_depth";
  out["frequency_hz"] = omega / (2.0 * kPi);
  out["period_s"] = 2.0 * kPi / omega;
  out["wave_number_rad_per_m"] = k;
  out["wave_number_deep_rad_per_m"] = omega * omega / kGravity_m_per_s2;
  out["wavelength_m"] = 2.0 * kPi / k;
  out["water_depth_m"] = o.deep ? nlohmann::json(nullptr) : nlohmann::json(depth);
  out["kh"] = o.deep ? nlohmann::json(nullptr) : nlohmann::json(k * depth);
  out["amplitude_m"] = amplitude;
  out["wave_height_m"] = 2.0 * amplitude;
  out["steepness_ak"] = steepness;
  out["floe_diameter_m"] = o.floe_diameter_m;
  out["kd"] = kd;
  out["kr_prime"] = kr_prime;
  out["kr_n_per_m3"] = theory::resistance_coefficient(pile, kGravity_m_per_s2);
  out["kc_over_kr"] = kc_over_kr;
  out["kc"] = kc_over_kr * kr_prime;
  out["concentration"] = o.concentration;
  out["beta"] = b;
  auto form = [&](double u) {
    return nlohmann::json{{"dimensionless_thickness", u}, {"thickness_m", u / k}};
  };
  const double exact = theory::exact_thickness(b);
  out["forms"]["exact"] = form(exact);
  out["forms"]["truncated"] = form(theory::truncated_thickness(b));
  out["forms"]["small_amplitude"] = form(theory::small_amplitude_thickness(b));
  if (auto published = theory::as_published_thickness(b)) {
    out["forms"]["as_published"] = form(*published);
  } else {
    out["forms"]["as_published"] = {{"dimensionless_thickness", nullptr}, {"thickness_m", nullptr}};
    warnings.push_back("as-published form has no value for beta >= 1 (its pole)");
  }
  out["equilibrium_thickness_m"] = exact / k;
  out["dimensionless_thickness"] = exact;
  const double miche = 0.142 * (o.deep ? 1.0 : std::tanh(k * depth));
  if (2.0 * amplitude * k / (2.0 * kPi) > miche) {
    warnings.push_back("wave steeper than the Miche breaking limit H/lambda = 0.142 tanh kh");
  }
  if (o.floe_thickness_m) {
    out["floe_thickness_m"] = *o.floe_thickness_m;
    out["layers"] = exact / k / *o.floe_thickness_m;
    if (o.drift_speed_m_per_s) {
      auto v = theory::boundary_speed_m_per_s(*o.drift_speed_m_per_s, *o.floe_thickness_m,
                                              o.incoming_concentration, exact / k);
      out["drift_speed_m_per_s"] = *o.drift_speed_m_per_s;
      out["incoming_concentration"] = o.incoming_concentration;
      if (v) {
        out["boundary_speed_m_per_s"] = *v;
      } else {
        out["boundary_speed_m_per_s"] = nullptr;
        warnings.push_back("h <= C0 d: no rafted zone, the boundary does not advance (eq 19)");
      }
    }
  } else if (o.drift_speed_m_per_s) {
    fail("--floe-thickness-m", "needed with --drift-speed-m-per-s for the boundary speed (eq 19)");
  }
  out["warnings"] = warnings;
  return out;
}

}  // namespace

void register_predict(CLI::App& app, AppState& /*state*/) {
  auto* sub = app.add_subcommand(
      "predict",
      "equilibrium thickness (exact root, truncation, eq 16, as published) and boundary speed");
  auto options = std::make_shared<PredictOptions>();
  auto common = std::make_shared<CommonOptions>();
  add_common_options(*sub, *common);
  auto& o = *options;
  sub->add_option("--amplitude-m", o.amplitude_m, "wave amplitude A (m)");
  sub->add_option("--wave-height-m", o.wave_height_m, "wave height H = 2A (m)");
  sub->add_option("--frequency-hz", o.frequency_hz, "wave frequency (Hz)");
  sub->add_option("--wavelength-m", o.wavelength_m, "wavelength (m)");
  sub->add_option("--wave-number-rad-per-m", o.wave_number_rad_per_m, "wave number k (rad/m)");
  sub->add_option("--water-depth-m", o.water_depth_m, "water depth (m): finite-depth dispersion");
  sub->add_flag("--deep", o.deep, "deep water (omega^2 = g k)");
  sub->add_option("--floe-diameter-m", o.floe_diameter_m, "floe diameter or side D (m)")
      ->capture_default_str();
  sub->add_option("--floe-thickness-m", o.floe_thickness_m, "single floe thickness d (m)");
  sub->add_option("--ice-density-kg-m3", o.ice_density, "ice density")->capture_default_str();
  sub->add_option("--water-density-kg-m3", o.water_density, "water density")->capture_default_str();
  sub->add_option("--porosity", o.porosity, "pile porosity n")->capture_default_str();
  sub->add_option("--friction-angle-deg", o.friction_angle_deg, "pile friction angle phi")
      ->capture_default_str();
  sub->add_option("--kc-over-kr", o.kc_over_kr,
                  "K_c/K_r' (default 10^2.64, the paper's frictionless DEM intercept)");
  sub->add_option("--kc", o.kc, "K_c (then K_c/K_r' = K_c / K_r' from n and phi)");
  sub->add_option("--concentration", o.concentration, "areal concentration C in the rafted zone")
      ->capture_default_str();
  sub->add_option("--drift-speed-m-per-s", o.drift_speed_m_per_s,
                  "free drift speed V of incoming floes");
  sub->add_option("--incoming-concentration", o.incoming_concentration, "C0 of incoming floes")
      ->capture_default_str();
  sub->callback([options, common] {
    apply_threads(*common);
    emit_result(*common, predict(*options));
  });
}

}  // namespace wavetank::app
