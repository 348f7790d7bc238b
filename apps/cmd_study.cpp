// wavetank study: error against run time (work-precision) tables and plots. Each subcommand lives
// in its own file.

#include "commands.hpp"

namespace wavetank::app {

void register_study(CLI::App& app, AppState& state) {
  auto* sub =
      app.add_subcommand("study", "error against run time (work-precision) tables and plots");
  sub->require_subcommand(1);
  register_study_waves(*sub, state);
  register_study_thickness(*sub, state);
  register_study_twin(*sub, state);
}

}  // namespace wavetank::app
