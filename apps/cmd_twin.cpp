// wavetank twin SCENE.yaml|RUN_DIR: the digital twin (src/twin). A run directory becomes a
// tank scene from its run.yaml and the measured waves (--amplitude-m, --frequency-hz, or the
// run's truth.json / run.yaml).

#include <filesystem>
#include <optional>

#include "commands.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/run_file.hpp"
#include "twin/twin.hpp"

namespace wavetank::app {
namespace {

struct TwinOptions {
  std::string input;
  std::optional<double> amplitude_m, frequency_hz, duration_s, max_duration_s;
  std::string fidelity = "default";
  std::string vtk_dir, checkpoint, resume;
  double every_s = 0.0;
};

twin::Scene scene_for(const TwinOptions& o) {
  namespace fs = std::filesystem;
  if (!fs::exists(o.input)) throw InputError(o.input, "", "no such scene file or run directory");
  const bool run_dir = fs::is_directory(o.input) || fs::path(o.input).filename() == "run.yaml";
  twin::Scene scene;
  if (!run_dir) {
    scene = twin::read_scene(o.input);
    if (o.amplitude_m || o.frequency_hz) {
      throw InputError("", "--amplitude-m/--frequency-hz",
                       "only for a RUN_DIR; a scene file states its wave");
    }
  } else {
    const RunSpec run = read_run(o.input);
    double amplitude = 0.0;
    if (o.amplitude_m) {
      amplitude = *o.amplitude_m;
    } else {
      const std::string truth = (fs::path(run.dir) / "truth.json").string();
      if (!fs::exists(truth)) {
        throw InputError("", "--amplitude-m",
                         "required for a run directory without truth.json (waves.amplitude_m)");
      }
      const auto j = nlohmann::json::parse(read_file_text(truth), nullptr, false);
      if (j.is_discarded() || !j.contains("waves") || !j["waves"].contains("amplitude_m") ||
          !j["waves"]["amplitude_m"].is_number()) {
        throw InputError(truth, "waves.amplitude_m", "missing; give --amplitude-m");
      }
      amplitude = j["waves"]["amplitude_m"].get<double>();
    }
    const double frequency = o.frequency_hz.value_or(run.nominal_frequency_hz);
    if (!(frequency > 0)) {
      throw InputError(run.path, "wave.frequency_hz", "missing; give --frequency-hz");
    }
    scene = twin::scene_from_run(run, amplitude, frequency, twin::parse_fidelity(o.fidelity));
  }
  if (o.duration_s) {
    if (!(*o.duration_s > 0)) throw InputError("", "--duration-s", "expected a positive duration");
    scene.run.duration_s = *o.duration_s;
    scene.run.max_duration_s.reset();  // this long exactly, unless --max-duration-s says more
  }
  if (o.max_duration_s) {
    if (scene.contact.law == twin::ContactLawKind::kHookeHistory) {
      throw InputError("", "--max-duration-s",
                       "a granular scene runs its duration exactly (no pile plateau to run on to)");
    }
    if (!(*o.max_duration_s >= scene.run.duration_s)) {
      throw InputError(
          "", "--max-duration-s",
          "expected at least the duration, " + std::to_string(scene.run.duration_s) + " s");
    }
    scene.run.max_duration_s = *o.max_duration_s;
  }
  return scene;
}

}  // namespace

void register_twin(CLI::App& app, AppState& /*state*/) {
  auto* sub = app.add_subcommand(
      "twin",
      "3-D discrete element twin of floes in the flume's wave field (SCENE.yaml or RUN_DIR)");
  auto o = std::make_shared<TwinOptions>();
  auto common = std::make_shared<CommonOptions>();
  add_common_options(*sub, *common);
  sub->add_option("input", o->input, "a *.scene.yaml or a run directory")->required();
  sub->add_option("--amplitude-m", o->amplitude_m, "incident wave amplitude (RUN_DIR only)");
  sub->add_option("--frequency-hz", o->frequency_hz, "wave frequency (RUN_DIR; default run.yaml)");
  sub->add_option("--fidelity", o->fidelity, "low | default | full (RUN_DIR)")
      ->capture_default_str();
  sub->add_option("--duration-s", o->duration_s,
                  "override the simulated duration (and run exactly that long)");
  sub->add_option("--max-duration-s", o->max_duration_s,
                  "without a plateau at the duration, go on a plateau window at a time to this");
  sub->add_option("--vtk", o->vtk_dir, "write ParaView .vtp frames to DIR");
  sub->add_option("--checkpoint", o->checkpoint, "write a checkpoint to FILE (with --every)");
  sub->add_option("--every", o->every_s, "simulated seconds between checkpoints");
  sub->add_option("--resume", o->resume, "continue from a checkpoint FILE");
  sub->callback([o, common] {
    apply_threads(*common);
    if (!o->checkpoint.empty() && !(o->every_s > 0)) {
      throw InputError("", "--every", "a positive interval is needed with --checkpoint");
    }
    const twin::Scene scene = scene_for(*o);
    twin::SimulationOptions so;
    so.threads = common->threads;
    so.verbosity = common->verbosity();
    so.vtk_dir = o->vtk_dir;
    so.checkpoint_path = o->checkpoint;
    so.checkpoint_every_s = o->every_s;
    so.resume_path = o->resume;
    emit_result(*common, twin::simulate(scene, so));
  });
}

}  // namespace wavetank::app
