#pragma once
// One register function per subcommand, each in its own apps/cmd_*.cpp.

#include <CLI/CLI.hpp>

#include "cli_common.hpp"

namespace wavetank::app {

void register_predict(CLI::App& app, AppState& state);
void register_fit(CLI::App& app, AppState& state);
void register_waves(CLI::App& app, AppState& state);
void register_thickness(CLI::App& app, AppState& state);
void register_twin(CLI::App& app, AppState& state);
void register_campaign(CLI::App& app, AppState& state);
void register_study(CLI::App& app, AppState& state);
void register_synth(CLI::App& app, AppState& state);
void register_calibrate(CLI::App& app, AppState& state);
void register_sweep(CLI::App& app, AppState& state);

// Subcommands of synth, calibrate and study, one file each.
void register_synth_waves(CLI::App& synth, AppState& state);
void register_synth_video(CLI::App& synth, AppState& state);
void register_synth_run(CLI::App& synth, AppState& state);
void register_calibrate_transducers(CLI::App& calibrate, AppState& state);
void register_calibrate_camera(CLI::App& calibrate, AppState& state);
void register_calibrate_window(CLI::App& calibrate, AppState& state);
void register_study_waves(CLI::App& study, AppState& state);
void register_study_thickness(CLI::App& study, AppState& state);
void register_study_twin(CLI::App& study, AppState& state);

}  // namespace wavetank::app
