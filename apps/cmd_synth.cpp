// wavetank synth: synthetic data with known truth (truth.json). Each subcommand lives in its own
// file.

#include "commands.hpp"

namespace wavetank::app {

void register_synth(CLI::App& app, AppState& state) {
  auto* sub = app.add_subcommand("synth", "synthetic data with known truth (truth.json)");
  sub->require_subcommand(1);
  register_synth_waves(*sub, state);
  register_synth_video(*sub, state);
  register_synth_run(*sub, state);
}

}  // namespace wavetank::app
