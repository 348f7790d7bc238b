#pragma once
// A twin scene (`*.scene.yaml`, docs/scenes.md): what is simulated. A value type; the
// simulation derives its numerics (damping, time step) from it and reports what it derived.

#include <optional>
#include <string>
#include <vector>

#include "core/run_file.hpp"
#include "twin/contact_normal.hpp"
#include "twin/shapes.hpp"

namespace wavetank::twin {

enum class Fidelity { kLow, kDefault, kFull };
enum class SideBoundary { kPeriodic, kWalls };
enum class DragOn { kAllWetted, kBottomLayer };

struct DomainSpec {
  double x_min_m = 0.0;       // upwave end of the simulated strip (a soft wall floes cannot pass)
  double barrier_x_m = 10.0;  // the barrier (or pack-ice edge): stops floes, waves pass
  double width_m = 1.0;       // across the flume, y in [0, width)
  SideBoundary sides = SideBoundary::kPeriodic;
  double wall_friction = 0.0;  // Coulomb coefficient of side walls and barrier
  double water_depth_m = 1.0;  // +inf for deep water
  // Granular scenes (contact.law hooke_history): x periodic over [x_min_m, barrier_x_m) too,
  // and an optional frictional floor plane (fix wall/gran hooke/history zplane).
  bool periodic_x = false;
  bool floor = false;
  double floor_z_m = 0.0;
  double floor_friction = 0.0;
};

// linear: Airy kinematics; stokes2: second-order Stokes (finite depth, Dean & Dalrymple).
enum class WaveTheory { kLinear, kStokes2 };

struct WaveSpec {
  double amplitude_m = 0.0;
  double frequency_hz = 1.0;
  double ramp_periods = 3.0;  // smooth start-up (1 - cos) ramp over this many periods
  double phase_rad = 0.0;
  bool stokes_drift = false;  // add the surface Stokes drift to the water velocity felt by floes
  WaveTheory theory = WaveTheory::kLinear;
  // Damping by the ice (off at rate 0): A(x) = A0 exp(-rate (x - from_x)) beyond from_x.
  double attenuation_per_m = 0.0;
  double attenuation_from_x_m = 0.0;
};

struct PlacedFloe {  // an explicitly placed floe (tests, demos)
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  double vx_m_per_s = 0.0, vy_m_per_s = 0.0, vz_m_per_s = 0.0;
  double tilt_rad = 0.0;  // rotation about the body... world y axis
  double yaw_rad = 0.0;   // rotation about z
  bool fixed = false;     // infinitely massive, never moves
};

struct FloeSpec {
  ShapeKind shape = ShapeKind::kSquare;
  double size_m = 0.05;        // side (square) or diameter (disc, sphere)
  double thickness_m = 0.006;  // ignored for spheres
  double density_kg_m3 = 900.0;
  double friction = 0.0;  // floe-floe Coulomb coefficient
  double restitution = 0.25;
  std::optional<double> stiffness_n_per_m;        // normal contact stiffness, or ...
  std::optional<double> collision_time_s;         // ... the duration of a binary collision
  double tangential_stiffness_ratio = 2.0 / 7.0;  // k_t / k_n: the usual DEM choice
};

// The contact model. spring_dashpot: the floe model (contact_normal/contact_friction, from
// floes.*). hooke_history: LAMMPS's pair gran/hooke/history for spheres out of the water, run
// by the granular engine (granular.hpp), with its own constants.
enum class ContactLawKind { kSpringDashpot, kHookeHistory };
struct ContactSpec {
  ContactLawKind law = ContactLawKind::kSpringDashpot;
  double kn_n_per_m = 0.0, kt_n_per_m = 0.0;
  double gamma_n_per_s = 0.0, gamma_t_per_s = 0.0;
  double skin_m = 0.0;            // neighbour-list skin (0: a tenth of the diameter)
  FaceLaw face = FaceLaw::kJoin;  // spring_dashpot plates: contact_normal.hpp
};

// Where the feed line is (docs/scenes.md `supply.feeder.follow`).
enum class FeederFollow {
  kNone,  // fixed at feeder_x_m: the cover drifts the whole way in (the paper's setup)
  // A near feeder: the line stays feeder_gap_m upwave of the rafted zone's front (never moving
  // downwave), the single-layer free drift from feeder_x_m to there is not simulated, and the
  // clock starts at t0 = (barrier - gap - feeder_x_m) / V so the pile's history matches.
  kPile,
};

// Where the near feeder's V comes from (docs/scenes.md `supply.feeder.drift`), unless
// supply.feeder.drift_m_per_s gives it.
enum class FeederDrift {
  kLoneFloe,  // the free drift of a lone floe placed as the far feeder places it
  // The far feeder's own flux: a short far-feeder pre-run on the scene's strip measures the
  // fed cover's speed once the fed rows are in steady drift (feeder.hpp far_feeder_flux).
  kFarFlux,
};

struct SupplySpec {
  double initial_concentration = 0.0;  // areal cover C0 of the initial floes in [x_from, x_to]
  double initial_x_from_m = 0.0, initial_x_to_m = 0.0;
  int initial_layers = 1;
  bool feeder = false;                // place rows of floes at the upwave end as space frees
  double feeder_concentration = 0.8;  // C0 of the fed floes
  double feeder_x_m = 0.0;            // the feed line (with follow: where the cover enters)
  FeederFollow feeder_follow = FeederFollow::kNone;
  double feeder_gap_m = 0.0;                          // follow: pile: line to rafted-zone front
  std::optional<double> feeder_drift_m_per_s;         // follow: pile: V for t0 (none: feeder_drift)
  FeederDrift feeder_drift = FeederDrift::kLoneFloe;  // follow: pile: how V is measured
  // drift: far_flux: the pre-run's own auto step, x the stability limit (or the scene's, finer)
  double feeder_far_flux_dt_safety = 0.1;
  double position_jitter = 0.1;  // random offset of placed floes, fraction of the spacing
  // Seeded pose perturbation of the floes the initial cover and the feeder place (pose_jitter.hpp;
  // 0: off): heave offset uniform in +-heave_jitter_m, tilt up to tilt_jitter_rad about a
  // horizontal axis. Out of the plane, so a closed cover (C = 1) has room for it.
  double heave_jitter_m = 0.0;
  double tilt_jitter_rad = 0.0;
  unsigned seed = 1;
  std::vector<PlacedFloe> placed;
  std::string state_csv;  // granular scenes: initial particles (x_m, y_m, z_m, v..., w...)
};

struct HydroSpec {
  double water_density_kg_m3 = 1000.0;
  bool buoyancy = true;
  bool froude_krylov = true;
  double form_drag = 0.6;       // Table 4
  double skin_drag = 0.003;     // our choice: a smooth flat plate in turbulent flow (docs/twin.md)
  double vertical_drag = 0.0;   // quadratic heave drag coefficient on the footprint
  double linear_damping = 0.4;  // Table 4: fraction of critical heave and pitch damping
  DragOn drag_on = DragOn::kAllWetted;
  int quadrature = 2;  // Gauss points per direction in core and rim regions
  // The hydrodynamic loads' own step, in contact steps (docs/twin.md "Field cases at speed",
  // hydrodynamics every N steps): 1 computes them every step; N > 1 takes each floe's
  // quadrature and pressure loads at step counts that are multiples of N, extrapolated linearly
  // from its last two in between, and the drag every step (at the water's velocity then).
  int every_steps = 1;
  // Added mass coefficients C_a per world direction (x surge, y sway, z heave): the added mass
  // is C_a rho_w V_submerged (docs/twin.md "Added mass"); 0 everywhere: the model is off.
  double added_mass_surge = 0.0, added_mass_sway = 0.0, added_mass_heave = 0.0;
};

struct ProbeSpec {
  int points = 500;                     // thickness sampling points along the centre line
  double x_from_m = 0.0, x_to_m = 0.0;  // sampled range (0, 0: whole domain)
  double smoothing_m = 0.0;             // running-average window (0: two floe sizes)
  double interval_s = 0.5;              // thickness history sampling interval
  double plateau_window_s = 0.0;        // plateau test window (0: a quarter of the duration)
  double plateau_tolerance = 0.05;      // relative change allowed across the window
};

struct RunControl {
  double duration_s = 10.0;
  // Runs to the plateau: without a plateau at duration_s the run goes on a plateau window at a
  // time, to at most this (none: it ends at duration_s; ExtensionPlan in probes.hpp).
  std::optional<double> max_duration_s;
  std::optional<double> dt_s;  // none: auto
  double dt_safety = 0.2;      // auto dt = safety x stability limit
  double gravity_m_per_s2 = 9.81;
};

struct Scene {
  std::string name = "scene";
  std::string source;  // file it came from (messages)
  Fidelity fidelity = Fidelity::kDefault;
  DomainSpec domain;
  WaveSpec wave;
  FloeSpec floes;
  ContactSpec contact;
  SupplySpec supply;
  HydroSpec hydro;
  ProbeSpec probes;
  RunControl run;
};

/// Reads and validates a `*.scene.yaml` (unknown keys, missing or nonphysical values ->
/// InputError naming the key).
Scene read_scene(const std::string& path);
/// Parses scene YAML text; `path` is used in messages only.
Scene parse_scene(const std::string& text, const std::string& path);

/// A tank scene for a run: run.yaml (depth, floes, barrier) plus the measured waves. The strip
/// simulated and its duration depend on `fidelity` (docs/twin.md).
Scene scene_from_run(const RunSpec& run, double amplitude_m, double frequency_hz,
                     Fidelity fidelity);

/// Sets the numerics of a tank preset (collision time, quadrature, auto dt at the preset's
/// safety, probe points) and nothing else: supply, strip and duration stay as they are. The
/// study's "default strip at full numerics" row separates the numerical error of a preset from
/// its reduced supply and strip (docs/twin.md).
void apply_tank_numerics(Scene& scene, Fidelity fidelity);

/// Checks cross-field consistency (floe lighter than water, barrier beyond x_min, ...);
/// throws InputError naming the key. read_scene and scene_from_run call it.
void validate_scene(const Scene& scene);

/// The fed rows' geometry (docs/scenes.md supply.feeder): the row spacing size / sqrt(C0), and
/// the floes in a row, floor(width / spacing) but at least one.
double feeder_row_spacing_m(const Scene& scene);
int feeder_floes_per_row(const Scene& scene);
/// The near feeder's first line (supply.feeder.follow: pile): gap_m upwave of the barrier.
double near_feeder_line0_m(const Scene& scene);

const char* fidelity_name(Fidelity f);
Fidelity parse_fidelity(const std::string& text);  // low | default | full, else InputError

}  // namespace wavetank::twin
