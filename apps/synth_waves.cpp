// wavetank synth waves --out DIR: a synthetic transducer run with known truth (truth.json
// "waves"), optionally one of the eight Table-1 runs (--table1-run N).

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "core/error.hpp"
#include "transducers/synth.hpp"

namespace wavetank::app {
namespace {

struct SynthArgs {
  transducers::SynthOptions o;
  std::optional<int> table1_run;
  std::optional<double> frequency_hz, water_depth_m, amplitude_m, noise_m, reflection, duration_s,
      sample_rate_hz;
  std::optional<double> drift_m_per_s, quantum, second_harmonic, ramp_s;
  std::optional<std::string> paddle_stroke, units, kind, id;
  std::optional<std::uint64_t> seed;
  std::vector<double> x_m, depth_m;
};

// calib/transducers.yaml of the source tree, looked for from the current directory upwards.
std::string default_calibration() {
  namespace fs = std::filesystem;
  for (fs::path dir = fs::current_path(); !dir.empty(); dir = dir.parent_path()) {
    const fs::path candidate = dir / "calib" / "transducers.yaml";
    if (fs::exists(candidate)) return candidate.string();
    if (dir == dir.root_path()) break;
  }
  return "";
}

}  // namespace

void register_synth_waves(CLI::App& synth, AppState& /*state*/) {
  auto* sub = synth.add_subcommand(
      "waves", "synthetic transducer run (run.yaml, transducers.csv, truth.json)");
  auto a = std::make_shared<SynthArgs>();
  auto common = std::make_shared<CommonOptions>();
  add_common_options(*sub, *common);
  auto& o = a->o;
  sub->add_option("--out", o.out_dir, "run directory to write")->required();
  sub->add_option("--table1-run", a->table1_run, "preset: Table-1 run N (1..8) of PHYSICS.md");
  sub->add_option("--id", a->id, "run id");
  sub->add_option("--frequency-hz", a->frequency_hz, "wave frequency (default 0.86)");
  sub->add_option("--water-depth-m", a->water_depth_m, "water depth (default 0.515)");
  sub->add_option("--amplitude-m", a->amplitude_m,
                  "incident surface amplitude (else from the stroke)");
  sub->add_option("--paddle-stroke", a->paddle_stroke, "maximum | middle | low | stroke in metres");
  sub->add_option("--k-factor", o.k_factor, "truth k = factor x dispersion k")
      ->capture_default_str();
  sub->add_option("--kind", a->kind, "pressure | elevation (default pressure)");
  sub->add_option("--units", a->units, "volt | pascal | metre (default volt)");
  sub->add_option("--x-m", a->x_m, "sensor positions (default 8 from 12 m at 0.2 m)")
      ->delimiter(',');
  sub->add_option("--depth-m", a->depth_m, "sensor depth(s) below calm water (default 0.175)")
      ->delimiter(',');
  sub->add_option("--reflection", a->reflection, "reflection coefficient (default 0.05)");
  sub->add_option("--reflection-phase-rad", o.reflection_phase_rad, "reflected wave phase")
      ->capture_default_str();
  sub->add_option("--second-harmonic", a->second_harmonic,
                  "free 2nd harmonic / incident amplitude (default 0)");
  sub->add_option("--ramp-s", a->ramp_s, "ramp up and down (s, default 10)");
  sub->add_option("--noise-m", a->noise_m, "white noise, m of water (default 3e-4)");
  sub->add_option("--drift-m-per-s", a->drift_m_per_s,
                  "linear drift, m of water per s (default 0)");
  sub->add_option("--quantum", a->quantum, "ADC step in output units (default 0)");
  sub->add_option("--duration-s", a->duration_s, "record length (default 120)");
  sub->add_option("--sample-rate-hz", a->sample_rate_hz, "sampling rate (default 50)");
  sub->add_option("--seed", a->seed, "noise seed (default 1)");
  sub->add_option("--calibration", o.calibration,
                  "calibration YAML for volts (default calib/transducers.yaml)");
  sub->callback([a, common] {
    apply_threads(*common);
    auto& o = a->o;
    if (a->table1_run) transducers::apply_table1_run(*a->table1_run, o);
    if (a->id) o.id = *a->id;
    if (a->frequency_hz) o.frequency_hz = *a->frequency_hz;
    if (a->water_depth_m) o.water_depth_m = *a->water_depth_m;
    if (a->amplitude_m) o.amplitude_m = *a->amplitude_m;
    if (a->paddle_stroke) o.paddle_stroke = *a->paddle_stroke;
    if (a->kind) o.kind = *a->kind;
    if (a->units) o.units = *a->units;
    if (a->kind && *a->kind == "elevation" && !a->units) o.units = "metre";
    if (!a->x_m.empty()) o.x_m = a->x_m;
    if (!a->depth_m.empty()) o.depth_m = a->depth_m;
    if (a->reflection) o.reflection_coefficient = *a->reflection;
    if (a->second_harmonic) o.second_harmonic = *a->second_harmonic;
    if (a->ramp_s) o.ramp_s = *a->ramp_s;
    if (a->noise_m) o.noise_m = *a->noise_m;
    if (a->drift_m_per_s) o.drift_m_per_s = *a->drift_m_per_s;
    if (a->quantum) o.quantum = *a->quantum;
    if (a->duration_s) o.duration_s = *a->duration_s;
    if (a->sample_rate_hz) o.sample_rate_hz = *a->sample_rate_hz;
    if (a->seed) o.seed = *a->seed;
    if (o.units == "volt" && o.calibration.empty()) {
      o.calibration = default_calibration();
      if (o.calibration.empty()) {
        throw InputError("", "--calibration",
                         "no calib/transducers.yaml found from the current directory up");
      }
    }
    if (o.units == "volt" && !std::filesystem::exists(o.calibration)) {
      throw InputError(o.calibration, "--calibration", "file does not exist");
    }
    emit_result(*common, {{"out", o.out_dir}, {"waves", transducers::write_synthetic_run(o)}});
  });
}

}  // namespace wavetank::app
