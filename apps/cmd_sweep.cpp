// wavetank sweep CASES.yaml --out DIR: many twin cases, resumable, spread over launcher ranks.

#include <cmath>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "core/error.hpp"
#include "report/sweep.hpp"
#include "twin/scene.hpp"
#include "twin/twin.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::app {
namespace {

// The fit-table row of a case, from its scene (wave, floes) and its result (h_eq).
nlohmann::json fit_row(const report::SweepCase& c, const nlohmann::json& result) {
  const twin::Scene scene = twin::read_scene(c.scene_path);
  const double omega = 2.0 * waves::kPi * scene.wave.frequency_hz;
  const double k = waves::wave_number(omega, scene.domain.water_depth_m);
  nlohmann::json row = {{"wave_height_m", 2.0 * scene.wave.amplitude_m},
                        {"wavelength_m", 2.0 * waves::kPi / k},
                        {"floe_diameter_m", scene.floes.size_m},
                        {"friction", scene.floes.friction}};
  for (const char* key :
       {"equilibrium_thickness_m", "steps", "floes", "wall_s", "equilibrium_reached"}) {
    if (result.contains(key))
      row[key == std::string("equilibrium_thickness_m") ? "thickness_m" : key] = result[key];
  }
  // Every floe-step is free or touching (dry ones are counted among those too).
  const nlohmann::json& counts = result.value("floe_steps", nlohmann::json::object());
  if (counts.contains("free") && counts.contains("touching"))
    row["floe_steps"] = counts["free"].get<double>() + counts["touching"].get<double>();
  return row;
}

}  // namespace

void register_sweep(CLI::App& app, AppState& state) {
  auto* sub =
      app.add_subcommand("sweep", "many twin cases (resumable; spread over mpirun/Slurm ranks)");
  auto cases_path = std::make_shared<std::string>();
  auto out_dir = std::make_shared<std::string>("sweep");
  auto common = std::make_shared<CommonOptions>();
  auto checkpoint_every = std::make_shared<double>(0.0);
  sub->add_option("CASES", *cases_path, "CASES.yaml: cases: [{scene: FILE, name: N, group: G}]")
      ->required();
  sub->add_option("--out", *out_dir, "output directory (cases/*.json, results.csv, results.json)")
      ->capture_default_str();
  sub->add_option("--checkpoint-every", *checkpoint_every,
                  "simulated seconds between a case's checkpoints (0: none); a restarted sweep "
                  "continues an unfinished case from its last")
      ->check(CLI::NonNegativeNumber);
  add_common_options(*sub, *common);
  sub->callback([cases_path, out_dir, common, checkpoint_every, &state] {
    apply_threads(*common);
    const auto cases = report::read_cases(*cases_path);
    const auto rank = report::detect_rank();
    auto runner = [&](report::SweepCase& c) {
      const twin::Scene scene = twin::read_scene(c.scene_path);
      twin::SimulationOptions sim;
      sim.threads = common->threads;
      sim.verbosity = common->verbosity();
      if (*checkpoint_every > 0.0) {
        sim.checkpoint_path = c.checkpoint_path;
        sim.checkpoint_every_s = *checkpoint_every;
        if (std::filesystem::exists(c.checkpoint_path)) {
          sim.resume_path = c.checkpoint_path;
          try {
            nlohmann::json result = twin::simulate(scene, sim);
            c.resumed = true;
            return result;
          } catch (const InputError& e) {
            if (e.file() != c.checkpoint_path) throw;
            // Unusable (damaged, or of another engine's layout): the case starts again.
            if (common->verbosity() != Verbosity::kQuiet)
              std::cerr << "sweep: " << c.name << ": " << e.what() << "; starting it again\n";
            std::error_code ignored;
            std::filesystem::remove(c.checkpoint_path, ignored);
            sim.resume_path.clear();
          }
        }
      }
      return twin::simulate(scene, sim);
    };
    auto outcome = report::run_sweep(cases, *out_dir, rank, runner, fit_row);
    emit_result(*common, outcome.summary);
    // Failed cases were recorded and will be retried; the command says so by its exit code.
    if (outcome.failed > 0) state.exit_code = kExitNumerical;
  });
}

}  // namespace wavetank::app
