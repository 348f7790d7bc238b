// wavetank study twin --out DIR: error against run time for the time-step choices (a lone
// floe in waves and a binary collision against fine-step references) and the tank result at
// each fidelity preset (CSV + PNG).

#include <memory>

#include "commands.hpp"
#include "twin/study.hpp"

namespace wavetank::app {

void register_study_twin(CLI::App& study, AppState& /*state*/) {
  auto* sub =
      study.add_subcommand("twin", "twin: error against run time for dt choices, fidelity presets");
  auto o = std::make_shared<twin::StudyOptions>();
  auto common = std::make_shared<CommonOptions>();
  add_common_options(*sub, *common);
  sub->add_option("--out", o->out_dir, "directory for study_twin.csv and study_twin.png")
      ->required();
  sub->add_option("--dt-safety", o->dt_safety, "dt as fractions of the stability limit")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--repeats", o->repeats, "timing repeats (median)")->capture_default_str();
  sub->add_option("--amplitude-m", o->tank_amplitude_m, "tank wave amplitude")
      ->capture_default_str();
  sub->add_flag("--full", o->full_fidelity, "also run the (slow) full-fidelity tank scene");
  sub->add_flag("--full-numerics", o->full_numerics,
                "also the default tank strip at the full preset's numerics (collision time, "
                "quadrature, dt, probes): the reference of study_twin_tank.png (minutes of CPU)");
  sub->add_flag("--feeder", o->feeder,
                "also the near-feeder error study: a reduced field case with the far feeder "
                "against the near feeder, and the near feeder at dt / 4 (minutes of CPU)");
  sub->add_option("--feeder-scene", o->feeder_scene,
                  "far-feeder scene for --feeder (default: the built-in reduced field case)");
  sub->add_option("--feeder-gap-m", o->feeder_gap_m, "the near feeder's gap_m for --feeder")
      ->capture_default_str();
  sub->add_option("--seeds", o->feeder_seeds,
                  "--feeder's dt check as an ensemble: the near row and its dt / 4 row each at "
                  "N values of supply.seed (the scene's, + 1, ...); reports each row's mean h_eq "
                  "with its standard error and the difference of the means (docs/twin.md)")
      ->capture_default_str();
  auto no_quarter = std::make_shared<bool>(false);
  sub->add_flag("--no-quarter-dt", *no_quarter, "skip the dt / 4 run of --feeder");
  auto no_tank = std::make_shared<bool>(false);
  sub->add_flag("--no-tank", *no_tank, "skip the tank fidelity runs");
  sub->callback([o, common, no_tank, no_quarter] {
    apply_threads(*common);
    o->tank = !*no_tank;
    o->feeder_quarter_dt = !*no_quarter;
    emit_result(*common, twin::run_twin_study(*o));
  });
}

}  // namespace wavetank::app
