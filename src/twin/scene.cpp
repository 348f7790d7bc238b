#include "twin/scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/yaml_fields.hpp"
#include "theory/equilibrium.hpp"
#include "waves/dispersion.hpp"
#include "waves/linear_wave.hpp"

namespace wavetank::twin {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A field case is at most a few km long; anything larger is a units mistake.
constexpr double kMaxLengthM = 1.0e5;
// Densities outside this range are a units mistake (kg/m^3, not g/cm^3).
constexpr Range kDensityRange{1.0, 2.0e4};
// An added-mass coefficient (per unit displaced mass) above this is a units mistake: a thin
// disc's heave value (4/3) rho R^3 is C_a = 4 R / (3 pi draft), ~2 for the tank's blocks.
constexpr double kMaxAddedMassCoefficient = 100.0;

// Tank scenes (scene_from_run) by fidelity (docs/twin.md "Tank scenes and fidelity").
enum class TankSupply {
  // Cover at C0 (run.yaml, else 0.8) plus a feeder at C0: the lab's drift-in, compaction and
  // rafting, all simulated. Paper-grade, but the cover drifts in at mm/s: hundreds of periods.
  kDriftIn,
  // Closed cover: the compaction the paper reports first (C -> 1) is skipped. The strip starts
  // as a single closed layer (C = 1) and a feeder at C = 1 keeps closed cover coming in at the
  // rate the cover moves; only the rafting itself is simulated.
  kClosedCover,
};
struct TankPreset {
  double width_floes;         // periodic strip width in floe sizes
  double length_wavelengths;  // shortest strip before the barrier
  double min_periods;         // shortest duration
  double max_periods;         // longest duration (the CPU budget)
  int probe_points, quadrature;
  double collision_time_s;  // the plastic's real stiffness would need microsecond steps
  double dt_safety;         // auto dt = safety x stability limit
  TankSupply supply;
};
// Low/default: dt = 0.4 of the stability limit (set by the contact rocking mode), ~15 steps
// per binary collision: the restitution's mean is calibrated (integrator.hpp), its touch-phase
// scatter is +-5 % (docs/twin.md); the full preset's 0.2 resolves a collision in ~30 steps.
constexpr TankPreset kTankLow{4.0, 0.5, 15.0, 30.0, 200, 1, 0.02, 0.4, TankSupply::kClosedCover};
constexpr TankPreset kTankDefault{
    4.0, 0.6, 30.0, 60.0, 300, 1, 0.015, 0.4, TankSupply::kClosedCover};
constexpr TankPreset kTankFull{12.0, 1.5, 400.0, 400.0, 1000, 3, 0.004, 0.2, TankSupply::kDriftIn};
constexpr double kDefaultTankBarrierXm = 15.0;
const TankPreset& tank_preset(Fidelity fidelity) {
  return fidelity == Fidelity::kLow    ? kTankLow
         : fidelity == Fidelity::kFull ? kTankFull
                                       : kTankDefault;
}
// Closed-cover sizing: the rafted zone must grow to this many floe sizes (the zone probe's
// seed length) beyond the orbital gap at the barrier before the plateau window starts ...
constexpr double kZoneTargetSizes = 3.0;
// ... and the plateau window (a quarter of the run) must span at least this many periods.
constexpr double kPlateauPeriods = 10.0;
// A tank run without a plateau at its duration may go on to this many times it
// (run.max_duration_s): on the sample runs at default fidelity the 3 piles still thickening at
// their duration reach their plateau at 1.5x (runs 1 and 6) and 2x (run 8; docs/twin.md).
constexpr double kPlateauExtension = 2.0;
// Cover beyond what the target zone consumes, in floe sizes (the zone must not starve).
constexpr double kSpareCoverSizes = 4.0;
// The closed-cover presets' pose perturbation (supply.heave_jitter_m, tilt_jitter_deg): a heave
// offset, and a tilt lifting an edge, of up to this fraction of the thickness (0.12 mm for the
// 6 mm blocks): the lab's unresolved initial pose, which seeds the pile's chaos (docs/twin.md
// "Seed ensembles of the tank presets").
constexpr double kTankPoseJitterOfThickness = 0.02;
// A pose perturbation beyond this fraction of the thickness (heave, or the lift of a tilted
// floe's edge) would change the cover, not only seed its chaos: refused.
constexpr double kMaxPoseJitterOfThickness = 0.1;

ShapeKind parse_shape(const YamlMap& m, const std::string& key, const std::string& fallback) {
  const std::string s = m.choice_or(key, {"square", "disc", "sphere"}, fallback);
  if (s == "disc") return ShapeKind::kDisc;
  if (s == "sphere") return ShapeKind::kSphere;
  return ShapeKind::kSquare;
}

void fail(const Scene& s, const std::string& key, const std::string& problem) {
  throw InputError(s.source, key, problem);
}

// The `contact:` section (granular scenes; docs/scenes.md).
void parse_contact(const YamlMap& root, Scene& s) {
  if (!root.has("contact")) return;
  YamlMap c = root.map("contact");
  const std::string law = c.choice_or("law", {"spring_dashpot", "hooke_history"}, "spring_dashpot");
  s.contact.face = c.choice_or("face", {"centroid", "join"}, "join") == "join" ? FaceLaw::kJoin
                                                                               : FaceLaw::kCentroid;
  if (law == "hooke_history") {
    s.contact.law = ContactLawKind::kHookeHistory;
    s.contact.kn_n_per_m = c.number("kn_n_per_m", Range::positive());
    s.contact.kt_n_per_m =
        c.number_or("kt_n_per_m", 2.0 / 7.0 * s.contact.kn_n_per_m, Range::positive());
    s.contact.gamma_n_per_s = c.number("gamma_n_per_s", Range::non_negative());
    s.contact.gamma_t_per_s =
        c.number_or("gamma_t_per_s", 0.5 * s.contact.gamma_n_per_s, Range::non_negative());
    s.contact.skin_m = c.number_or("skin_m", 0.1 * s.floes.size_m, Range::positive());
  }
  c.finish();
}

// `hydrodynamics.added_mass`: one coefficient for every direction, or a map of surge, sway
// and heave (each defaulting to 0).
void parse_added_mass(const YamlMap& h, HydroSpec& hydro) {
  constexpr Range kCoefficient{0.0, kMaxAddedMassCoefficient};
  if (h.node()["added_mass"].IsScalar()) {
    const double c = h.number("added_mass", kCoefficient);
    hydro.added_mass_surge = hydro.added_mass_sway = hydro.added_mass_heave = c;
    return;
  }
  YamlMap a = h.map("added_mass");
  hydro.added_mass_surge = a.number_or("surge", 0.0, kCoefficient);
  hydro.added_mass_sway = a.number_or("sway", 0.0, kCoefficient);
  hydro.added_mass_heave = a.number_or("heave", 0.0, kCoefficient);
  a.finish();
}

// Granular scenes: plain spheres out of the water in a box periodic in x and y.
void validate_granular(const Scene& s) {
  if (s.contact.law != ContactLawKind::kHookeHistory) {
    if (s.domain.periodic_x) fail(s, "domain.periodic_x", "only with contact.law hooke_history");
    if (s.domain.floor) fail(s, "domain.floor", "only with contact.law hooke_history");
    if (!s.supply.state_csv.empty()) {
      fail(s, "supply.state_csv", "only with contact.law hooke_history");
    }
    return;
  }
  if (s.floes.shape != ShapeKind::kSphere)
    fail(s, "floes.shape", "contact.law hooke_history needs spheres");
  if (s.hydro.buoyancy || s.hydro.froude_krylov || s.hydro.form_drag > 0 || s.hydro.skin_drag > 0 ||
      s.hydro.vertical_drag > 0 || s.hydro.linear_damping > 0) {
    fail(
        s, "hydrodynamics",
        "contact.law hooke_history simulates dry spheres: set buoyancy and froude_krylov false and "
        "every drag and linear_damping 0");
  }
  if (s.wave.amplitude_m > 0) fail(s, "wave.amplitude_m", "a granular scene has no waves (0)");
  if (!s.domain.periodic_x || s.domain.sides != SideBoundary::kPeriodic) {
    fail(s, "domain.periodic_x",
         "contact.law hooke_history supports boxes periodic in x and y only (periodic_x: true, "
         "sides: periodic)");
  }
  const double reach = s.floes.size_m + s.contact.skin_m;
  if (s.domain.barrier_x_m - s.domain.x_min_m < 2.0 * reach || s.domain.width_m < 2.0 * reach) {
    fail(s, "domain.width_m", "a periodic length must be at least twice diameter plus skin");
  }
  if (s.supply.initial_concentration > 0 || s.supply.feeder) {
    fail(s, "supply", "granular scenes start from supply.state_csv or supply.placed");
  }
  // Keys the granular engine has nothing to apply to: refused rather than ignored.
  if (s.run.max_duration_s) {
    fail(s, "run.max_duration_s",
         "a granular scene runs run.duration_s exactly (no pile plateau to run on to)");
  }
  if (s.hydro.every_steps != 1) {
    fail(s, "hydrodynamics.every_steps", "a granular scene has no hydrodynamics to hold (1)");
  }
}

// supply.heave_jitter_m and tilt_jitter_deg: small against the thickness, one layer only.
void validate_pose_jitter(const Scene& s) {
  const double limit_m = kMaxPoseJitterOfThickness * s.floes.thickness_m;
  const double d_mm = 1e3 * s.floes.thickness_m;
  if (!(s.supply.heave_jitter_m >= 0 && s.supply.heave_jitter_m <= limit_m)) {
    fail(s, "supply.heave_jitter_m",
         "expected 0 to a tenth of floes.thickness_m (" + std::to_string(d_mm) +
             " mm): a seed of the chaos, not a change of the cover");
  }
  const double edge_lift_m = 0.5 * s.floes.size_m * std::sin(s.supply.tilt_jitter_rad);
  if (!(s.supply.tilt_jitter_rad >= 0 && s.supply.tilt_jitter_rad < 0.5 * waves::kPi &&
        edge_lift_m <= limit_m)) {
    fail(s, "supply.tilt_jitter_deg",
         "expected a tilt from 0 whose edge lift (floes.size_m / 2) sin(tilt) is at most a tenth "
         "of floes.thickness_m (" +
             std::to_string(d_mm) + " mm)");
  }
  if (s.supply.initial_layers > 1) {
    // Stacked layers lie 1e-3 d apart: a heave or tilt would push them into each other.
    if (s.supply.heave_jitter_m > 0)
      fail(s, "supply.heave_jitter_m", "only with supply.initial.layers 1");
    if (s.supply.tilt_jitter_rad > 0)
      fail(s, "supply.tilt_jitter_deg", "only with supply.initial.layers 1");
  }
}

}  // namespace

double feeder_row_spacing_m(const Scene& scene) {
  return scene.floes.size_m / std::sqrt(scene.supply.feeder_concentration);
}

int feeder_floes_per_row(const Scene& scene) {
  return std::max(1,
                  static_cast<int>(std::floor(scene.domain.width_m / feeder_row_spacing_m(scene))));
}

double near_feeder_line0_m(const Scene& scene) {
  return scene.domain.barrier_x_m - scene.supply.feeder_gap_m;
}

const char* fidelity_name(Fidelity f) {
  switch (f) {
    case Fidelity::kLow:
      return "low";
    case Fidelity::kDefault:
      return "default";
    case Fidelity::kFull:
      return "full";
  }
  return "default";
}

Fidelity parse_fidelity(const std::string& text) {
  if (text == "low") return Fidelity::kLow;
  if (text == "default") return Fidelity::kDefault;
  if (text == "full") return Fidelity::kFull;
  throw InputError("", "--fidelity", "'" + text + "' is not one of: low | default | full");
}

void validate_scene(const Scene& s) {
  if (s.run.max_duration_s && !(*s.run.max_duration_s >= s.run.duration_s)) {
    fail(s, "run.max_duration_s",
         "expected at least run.duration_s = " + std::to_string(s.run.duration_s) + " s");
  }
  const double rho_w = s.hydro.water_density_kg_m3;
  if (!(s.floes.density_kg_m3 > 0)) fail(s, "floes.density_kg_m3", "expected a positive density");
  if (s.hydro.buoyancy && !(s.floes.density_kg_m3 < rho_w)) {
    fail(s, "floes.density_kg_m3",
         "floe density " + std::to_string(s.floes.density_kg_m3) +
             " kg/m^3 is not below the water density " + std::to_string(rho_w) +
             " kg/m^3: the floe would sink");
  }
  if (!(s.floes.restitution >= 0 && s.floes.restitution <= 1)) {
    fail(s, "floes.restitution", "expected a value in [0, 1]");
  }
  if (s.floes.shape != ShapeKind::kSphere && !(s.floes.thickness_m < s.floes.size_m)) {
    fail(s, "floes.thickness_m", "a plate must be thinner than its size");
  }
  if (!(s.domain.barrier_x_m > s.domain.x_min_m + 2.0 * s.floes.size_m)) {
    fail(s, "domain.barrier_x_m",
         "the barrier must be at least two floe sizes beyond domain.x_min_m");
  }
  if (!(s.domain.width_m >= s.floes.size_m)) fail(s, "domain.width_m", "narrower than one floe");
  validate_pose_jitter(s);
  if (s.supply.initial_concentration > 0 &&
      !(s.supply.initial_x_to_m > s.supply.initial_x_from_m)) {
    fail(s, "supply.initial.x_to_m", "expected x_to_m > x_from_m");
  }
  if (s.supply.initial_concentration > 0 && (s.supply.initial_x_from_m < s.domain.x_min_m ||
                                             s.supply.initial_x_to_m > s.domain.barrier_x_m)) {
    fail(s, "supply.initial",
         "initial cover must lie between domain.x_min_m and domain.barrier_x_m");
  }
  if (s.supply.feeder && (s.supply.feeder_x_m < s.domain.x_min_m + 0.5 * s.floes.size_m ||
                          s.supply.feeder_x_m > s.domain.barrier_x_m - s.floes.size_m)) {
    fail(s, "supply.feeder.x_m",
         "the feed line must lie inside the domain, half a floe from x_min_m");
  }
  if (s.supply.feeder && s.supply.feeder_follow == FeederFollow::kPile) {
    // The near feeder's first line, barrier - gap, must lie downwave of the far feed line (the
    // difference is the free drift not simulated) and leave room for a row before the barrier.
    const double line = near_feeder_line0_m(s);
    if (!(s.supply.feeder_gap_m >= 2.0 * s.floes.size_m) || !(line > s.supply.feeder_x_m)) {
      fail(s, "supply.feeder.gap_m",
           "the near feeder's line barrier_x_m - gap_m must lie between supply.feeder.x_m and two "
           "floe sizes before the barrier");
    }
    if (s.wave.amplitude_m <= 0 && !s.supply.feeder_drift_m_per_s) {
      fail(s, "supply.feeder.follow", "follow: pile needs a wave (or drift_m_per_s) to drift in");
    }
  }
  if (s.wave.amplitude_m > 0 && !(s.wave.frequency_hz > 0)) {
    fail(s, "wave.frequency_hz", "expected a positive frequency");
  }
  if (s.wave.attenuation_per_m > 0 && s.wave.amplitude_m > 0) {
    const double k = waves::wave_number(2.0 * waves::kPi * s.wave.frequency_hz,
                                        s.domain.water_depth_m, s.run.gravity_m_per_s2);
    if (!(s.wave.attenuation_per_m < k)) {
      fail(s, "wave.attenuation.rate_per_m",
           "rate " + std::to_string(s.wave.attenuation_per_m) +
               " 1/m is not below the wave number " + std::to_string(k) +
               " rad/m: the slowly varying amplitude model needs rate << k");
    }
  }
  if (s.probes.x_to_m < s.probes.x_from_m) fail(s, "probes.x_to_m", "expected x_to_m >= x_from_m");
  validate_granular(s);
}

Scene parse_scene(const std::string& text, const std::string& path) {
  Scene s;
  s.source = path;
  YamlMap root = YamlMap::parse(text, path);
  s.name = root.text_or("name", "scene");
  s.fidelity = parse_fidelity(root.choice_or("fidelity", {"low", "default", "full"}, "default"));

  YamlMap dom = root.map("domain");
  s.domain.x_min_m = dom.number_or("x_min_m", 0.0, {-kMaxLengthM, kMaxLengthM});
  s.domain.barrier_x_m = dom.number("barrier_x_m", {-kMaxLengthM, kMaxLengthM});
  s.domain.width_m = dom.number("width_m", {0.0, kMaxLengthM, true, false});
  s.domain.sides = dom.choice_or("sides", {"periodic", "walls"}, "periodic") == "walls"
                       ? SideBoundary::kWalls
                       : SideBoundary::kPeriodic;
  s.domain.wall_friction = dom.number_or("wall_friction", 0.0, {0.0, 10.0});
  s.domain.periodic_x = dom.boolean_or("periodic_x", false);
  if (dom.has("floor")) {
    YamlMap fl = dom.map("floor");
    s.domain.floor = true;
    s.domain.floor_z_m = fl.number_or("z_m", 0.0, {-kMaxLengthM, kMaxLengthM});
    s.domain.floor_friction = fl.number_or("friction", 0.0, {0.0, 10.0});
    fl.finish();
  }
  if (dom.has("water_depth_m") && dom.node()["water_depth_m"].IsScalar() &&
      dom.node()["water_depth_m"].Scalar() == "deep") {
    dom.text("water_depth_m");
    s.domain.water_depth_m = kInf;
  } else {
    s.domain.water_depth_m = dom.number("water_depth_m", {0.0, kMaxLengthM, true, false});
  }
  dom.finish();

  YamlMap w = root.map("wave");
  std::optional<double> attenuation_edge;
  bool attenuation_from_cover = false;
  const auto amp = w.optional_number("amplitude_m", Range::non_negative());
  const auto height = w.optional_number("height_m", Range::non_negative());
  if (amp.has_value() == height.has_value())
    w.fail("amplitude_m", "give exactly one of amplitude_m and height_m");
  s.wave.amplitude_m = amp ? *amp : 0.5 * *height;
  const auto freq = w.optional_number("frequency_hz", Range::positive());
  const auto wavelength = w.optional_number("wavelength_m", Range::positive());
  if (freq.has_value() == wavelength.has_value()) {
    w.fail("frequency_hz", "give exactly one of frequency_hz and wavelength_m");
  }
  if (freq) {
    s.wave.frequency_hz = *freq;
  } else {
    const double k = 2.0 * waves::kPi / *wavelength;
    s.wave.frequency_hz = waves::angular_frequency(k, s.domain.water_depth_m) / (2.0 * waves::kPi);
  }
  s.wave.ramp_periods = w.number_or("ramp_periods", 3.0, Range::non_negative());
  s.wave.phase_rad = w.number_or("phase_rad", 0.0);
  s.wave.stokes_drift = w.boolean_or("stokes_drift", false);
  s.wave.theory = w.choice_or("theory", {"linear", "stokes2"}, "linear") == "stokes2"
                      ? WaveTheory::kStokes2
                      : WaveTheory::kLinear;
  if (w.has("attenuation")) {
    YamlMap at = w.map("attenuation");
    s.wave.attenuation_per_m = at.number("rate_per_m", Range::non_negative());
    attenuation_edge = at.optional_number("from_x_m", {-kMaxLengthM, kMaxLengthM});
    if (!attenuation_edge) attenuation_from_cover = true;  // resolved after `supply`
    at.finish();
  }
  w.finish();

  YamlMap f = root.map("floes");
  s.floes.shape = parse_shape(f, "shape", "square");
  s.floes.size_m = f.number("size_m", Range::positive());
  s.floes.thickness_m = s.floes.shape == ShapeKind::kSphere
                            ? f.number_or("thickness_m", s.floes.size_m, Range::positive())
                            : f.number("thickness_m", Range::positive());
  s.floes.density_kg_m3 = f.number_or("density_kg_m3", 900.0, kDensityRange);
  s.floes.friction = f.number_or("friction", 0.0, {0.0, 10.0});
  s.floes.restitution = f.number_or("restitution", 0.25, Range::unit());
  s.floes.stiffness_n_per_m = f.optional_number("stiffness_n_per_m", Range::positive());
  s.floes.collision_time_s = f.optional_number("collision_time_s", Range::positive());
  if (s.floes.stiffness_n_per_m && s.floes.collision_time_s) {
    f.fail("stiffness_n_per_m", "give at most one of stiffness_n_per_m and collision_time_s");
  }
  s.floes.tangential_stiffness_ratio =
      f.number_or("tangential_stiffness_ratio", 2.0 / 7.0, {0.0, 10.0, true, false});
  f.finish();

  parse_contact(root, s);
  if (root.has("supply")) {
    YamlMap sup = root.map("supply");
    s.supply.seed = static_cast<unsigned>(sup.integer_or("seed", 1, {0, 4.0e9}));
    s.supply.position_jitter = sup.number_or("position_jitter", 0.1, {0.0, 0.5});
    // Range-checked against the thickness in validate_scene (the message names the key).
    s.supply.heave_jitter_m = sup.number_or("heave_jitter_m", 0.0, Range::non_negative());
    s.supply.tilt_jitter_rad =
        sup.number_or("tilt_jitter_deg", 0.0, {0.0, 90.0}) * waves::kPi / 180.0;
    if (sup.has("state_csv")) {  // relative to the scene file
      const std::filesystem::path p(sup.text("state_csv"));
      s.supply.state_csv =
          p.is_absolute() ? p.string() : (std::filesystem::path(path).parent_path() / p).string();
    }
    if (sup.has("initial")) {
      YamlMap in = sup.map("initial");
      s.supply.initial_concentration = in.number("concentration", {0.0, 1.0, true, false});
      s.supply.initial_x_from_m = in.number("x_from_m", {-kMaxLengthM, kMaxLengthM});
      s.supply.initial_x_to_m = in.number("x_to_m", {-kMaxLengthM, kMaxLengthM});
      s.supply.initial_layers = static_cast<int>(in.integer_or("layers", 1, {1, 100}));
      in.finish();
    }
    if (sup.has("feeder")) {
      YamlMap fe = sup.map("feeder");
      s.supply.feeder = fe.boolean_or("enabled", true);
      s.supply.feeder_concentration = fe.number_or("concentration", 0.8, {0.0, 1.0, true, false});
      s.supply.feeder_x_m =
          fe.number_or("x_m", s.domain.x_min_m + s.floes.size_m, {-kMaxLengthM, kMaxLengthM});
      s.supply.feeder_follow = fe.choice_or("follow", {"none", "pile"}, "none") == "pile"
                                   ? FeederFollow::kPile
                                   : FeederFollow::kNone;
      if (s.supply.feeder_follow == FeederFollow::kPile) {
        const double wavelength =
            2.0 * waves::kPi /
            waves::wave_number(2.0 * waves::kPi * s.wave.frequency_hz, s.domain.water_depth_m);
        s.supply.feeder_gap_m = fe.number_or("gap_m", wavelength, {0.0, kMaxLengthM, true, false});
        s.supply.feeder_drift_m_per_s = fe.optional_number("drift_m_per_s", Range::positive());
        s.supply.feeder_drift =
            fe.choice_or("drift", {"lone_floe", "far_flux"}, "lone_floe") == "far_flux"
                ? FeederDrift::kFarFlux
                : FeederDrift::kLoneFloe;
        if (fe.has("drift") && s.supply.feeder_drift_m_per_s) {
          fe.fail("drift", "either drift (how V is measured) or drift_m_per_s (V given), not both");
        }
        s.supply.feeder_far_flux_dt_safety =
            fe.number_or("far_flux_dt_safety", 0.1, {0.0, 1.0, true, false});
        if (fe.has("far_flux_dt_safety") && s.supply.feeder_drift != FeederDrift::kFarFlux) {
          fe.fail("far_flux_dt_safety", "only with drift: far_flux (the pre-run's step)");
        }
      } else {
        for (const char* key : {"gap_m", "drift_m_per_s", "drift", "far_flux_dt_safety"}) {
          if (fe.has(key)) fe.fail(key, "only with follow: pile");
        }
      }
      fe.finish();
    }
    if (sup.has("placed")) {
      for (const YamlMap& p : sup.maps("placed")) {
        PlacedFloe pf;
        const auto pos = p.numbers("position_m");
        if (pos.size() != 3) p.fail("position_m", "expected [x, y, z]");
        pf.x_m = pos[0];
        pf.y_m = pos[1];
        pf.z_m = pos[2];
        if (p.has("velocity_m_per_s")) {
          const auto v = p.numbers("velocity_m_per_s");
          if (v.size() != 3) p.fail("velocity_m_per_s", "expected [vx, vy, vz]");
          pf.vx_m_per_s = v[0];
          pf.vy_m_per_s = v[1];
          pf.vz_m_per_s = v[2];
        }
        pf.tilt_rad = p.number_or("tilt_deg", 0.0, {-180.0, 180.0}) * waves::kPi / 180.0;
        pf.yaw_rad = p.number_or("yaw_deg", 0.0, {-360.0, 360.0}) * waves::kPi / 180.0;
        pf.fixed = p.boolean_or("fixed", false);
        p.finish();
        s.supply.placed.push_back(pf);
      }
    }
    sup.finish();
  }

  if (root.has("hydrodynamics")) {
    YamlMap h = root.map("hydrodynamics");
    s.hydro.water_density_kg_m3 = h.number_or("water_density_kg_m3", 1000.0, kDensityRange);
    s.hydro.buoyancy = h.boolean_or("buoyancy", true);
    s.hydro.froude_krylov = h.boolean_or("froude_krylov", true);
    s.hydro.form_drag = h.number_or("form_drag", 0.6, {0.0, 10.0});
    s.hydro.skin_drag = h.number_or("skin_drag", 0.003, {0.0, 1.0});
    s.hydro.vertical_drag = h.number_or("vertical_drag", 0.0, {0.0, 10.0});
    s.hydro.linear_damping = h.number_or("linear_damping", 0.4, {0.0, 10.0});
    s.hydro.drag_on =
        h.choice_or("drag_on", {"all_wetted", "bottom_layer"}, "all_wetted") == "bottom_layer"
            ? DragOn::kBottomLayer
            : DragOn::kAllWetted;
    s.hydro.quadrature = static_cast<int>(h.integer_or("quadrature", 2, {1, 5}));
    s.hydro.every_steps = static_cast<int>(h.integer_or("every_steps", 1, {1, 64}));
    if (h.has("added_mass")) parse_added_mass(h, s.hydro);
    h.finish();
  }

  s.run.duration_s = 10.0;
  if (root.has("run")) {
    YamlMap r = root.map("run");
    s.run.duration_s = r.number("duration_s", Range::positive());
    if (r.has("max_duration_s"))
      s.run.max_duration_s = r.number("max_duration_s", Range::positive());
    if (r.has("dt_s") && r.node()["dt_s"].IsScalar() && r.node()["dt_s"].Scalar() == "auto") {
      r.text("dt_s");
    } else if (r.has("dt_s")) {
      s.run.dt_s = r.number("dt_s", Range::positive());
    }
    s.run.dt_safety = r.number_or("dt_safety", 0.2, {0.0, 1.0, true, false});
    s.run.gravity_m_per_s2 = r.number_or("gravity_m_per_s2", 9.81, Range::positive());
    r.finish();
  }

  if (root.has("probes")) {
    YamlMap p = root.map("probes");
    s.probes.points = static_cast<int>(p.integer_or("points", 500, {2, 1.0e6}));
    s.probes.x_from_m = p.number_or("x_from_m", 0.0, {-kMaxLengthM, kMaxLengthM});
    s.probes.x_to_m = p.number_or("x_to_m", 0.0, {-kMaxLengthM, kMaxLengthM});
    s.probes.smoothing_m = p.number_or("smoothing_m", 0.0, Range::non_negative());
    s.probes.interval_s = p.number_or("interval_s", 0.5, Range::positive());
    s.probes.plateau_window_s = p.number_or("plateau_window_s", 0.0, Range::non_negative());
    s.probes.plateau_tolerance = p.number_or("plateau_tolerance", 0.05, Range::positive());
    p.finish();
  }
  root.finish();
  if (attenuation_from_cover) {
    // Default edge of the damping: the initial cover's upwave edge.
    if (!(s.supply.initial_concentration > 0)) {
      w.fail("attenuation",
             "give from_x_m (no supply.initial cover whose upwave edge it defaults to)");
    }
    attenuation_edge = s.supply.initial_x_from_m;
  }
  if (attenuation_edge) s.wave.attenuation_from_x_m = *attenuation_edge;
  validate_scene(s);
  return s;
}

Scene read_scene(const std::string& path) { return parse_scene(read_file_text(path), path); }

Scene scene_from_run(const RunSpec& run, double amplitude_m, double frequency_hz,
                     Fidelity fidelity) {
  if (!(amplitude_m >= 0 && std::isfinite(amplitude_m))) {
    throw InputError(run.path, "amplitude_m", "expected a non-negative wave amplitude");
  }
  if (!(frequency_hz > 0 && std::isfinite(frequency_hz))) {
    throw InputError(run.path, "frequency_hz", "expected a positive wave frequency");
  }
  const TankPreset& preset = tank_preset(fidelity);
  Scene s;
  s.name = run.id;
  s.source = run.path;
  s.fidelity = fidelity;
  s.floes.shape = run.floes.shape == "disc"     ? ShapeKind::kDisc
                  : run.floes.shape == "sphere" ? ShapeKind::kSphere
                                                : ShapeKind::kSquare;
  s.floes.size_m = run.floes.size_m;
  s.floes.thickness_m = run.floes.thickness_m;
  s.floes.density_kg_m3 = run.floes.density_kg_m3;
  s.floes.friction = run.floes.friction;
  s.floes.restitution = 0.25;  // Table 4's value; the plastic's is not given
  s.hydro.water_density_kg_m3 = run.water_density_kg_m3;
  s.domain.water_depth_m = run.water_depth_m;
  // run.yaml without barrier_x_m: the Clarkson barrier stands 15 m from the paddle (flume 18 m).
  s.domain.barrier_x_m = run.barrier_x_m > 0 ? run.barrier_x_m : kDefaultTankBarrierXm;
  const double k = waves::wave_number(2.0 * waves::kPi * frequency_hz, run.water_depth_m);
  const double wavelength = 2.0 * waves::kPi / k;
  double length = std::max(8.0 * run.floes.size_m, preset.length_wavelengths * wavelength);
  s.domain.x_min_m = s.domain.barrier_x_m - length;
  s.domain.width_m = preset.width_floes * run.floes.size_m;
  s.domain.sides = SideBoundary::kPeriodic;
  s.wave.amplitude_m = amplitude_m;
  s.wave.frequency_hz = frequency_hz;
  s.wave.ramp_periods = 2.0;
  const double c0 = run.floes.concentration < 1.0 ? run.floes.concentration : 0.8;
  const double period = 1.0 / frequency_hz;
  double duration = preset.min_periods * period;
  if (preset.supply == TankSupply::kClosedCover) {
    // Size the strip and the run from the theory's prediction (exact root, default K_c/K_r',
    // C = 1): the target zone of kZoneTargetSizes floes at h_pred beyond the orbital gap
    // consumes closed cover of length L_zone h_pred / d, which must fit upwave of it; the zone
    // grows at eq 19's speed V d / (h_pred - d) with V the surface Stokes drift.
    const double d = run.floes.thickness_m;
    const double kd = k * run.floes.size_m;
    const double beta = theory::beta(theory::kDefaultKcOverKr, 1.0, amplitude_m * k, kd);
    const double h_pred = std::max(theory::exact_thickness(beta) / k, 1.5 * d);
    const double coth = 1.0 / std::tanh(k * run.water_depth_m);
    const double gap = 2.0 * amplitude_m * coth;
    const double zone = kZoneTargetSizes * run.floes.size_m + gap;
    length = std::max(length, zone * (1.0 + h_pred / d) + kSpareCoverSizes * run.floes.size_m);
    const waves::WaveParameters wp{amplitude_m, k, 2.0 * waves::kPi * frequency_hz,
                                   run.water_depth_m};
    const double v_drift = waves::LinearWave(wp).stokes_drift_surface_m_per_s();
    const double t_zone = v_drift > 0 ? zone * (h_pred - d) / (v_drift * d) : kInf;
    // The zone forms in the first 3/4 of the run, the plateau window is the last quarter.
    duration = std::clamp(std::max(4.0 / 3.0 * (s.wave.ramp_periods * period + t_zone),
                                   4.0 * kPlateauPeriods * period),
                          preset.min_periods * period, preset.max_periods * period);
    s.domain.x_min_m = s.domain.barrier_x_m - length;
    s.supply.initial_concentration = 1.0;
    s.supply.feeder_concentration = 1.0;
    // No room at C = 1 for the in-plane jitter: the seed acts through the pose perturbation.
    const double lift_m = kTankPoseJitterOfThickness * d;
    s.supply.heave_jitter_m = lift_m;
    s.supply.tilt_jitter_rad = std::asin(lift_m / (0.5 * run.floes.size_m));
  } else {
    s.supply.initial_concentration = c0;
    s.supply.feeder_concentration = c0;
  }
  s.supply.initial_x_from_m = s.domain.x_min_m + run.floes.size_m;
  s.supply.initial_x_to_m = s.domain.barrier_x_m;
  s.supply.feeder = true;
  s.supply.feeder_x_m = s.domain.x_min_m + run.floes.size_m;
  s.run.duration_s = duration;
  // Runs to the plateau: a pile still thickening at the end goes on, a plateau window at a
  // time, up to kPlateauExtension x its duration (docs/twin.md "Runs to the plateau").
  s.run.max_duration_s = kPlateauExtension * duration;
  apply_tank_numerics(s, fidelity);
  s.probes.interval_s = 0.25 / frequency_hz;
  validate_scene(s);
  return s;
}

void apply_tank_numerics(Scene& scene, Fidelity fidelity) {
  const TankPreset& preset = tank_preset(fidelity);
  scene.floes.stiffness_n_per_m.reset();
  scene.floes.collision_time_s = preset.collision_time_s;
  scene.hydro.quadrature = preset.quadrature;
  scene.run.dt_s.reset();
  scene.run.dt_safety = preset.dt_safety;
  scene.probes.points = preset.probe_points;
}

}  // namespace wavetank::twin
