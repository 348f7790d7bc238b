// wavetank synth run: placeholder until issue 6 lands. It says so and exits 1; it is not done.

#include <stdexcept>

#include "commands.hpp"

namespace wavetank::app {

void register_synth_run(CLI::App& synth, AppState& /*state*/) {
  auto* sub = synth.add_subcommand("run", "(not implemented yet: issue 6)");
  sub->allow_extras();
  sub->callback(
      [] { throw std::runtime_error("'wavetank synth run' is not implemented yet (issue 6)"); });
}

}  // namespace wavetank::app
