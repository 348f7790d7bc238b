// wavetank synth waves: placeholder until issue 3 lands. It says so and exits 1; it is not done.

#include <stdexcept>

#include "commands.hpp"

namespace wavetank::app {

void register_synth_waves(CLI::App& synth, AppState& /*state*/) {
  auto* sub = synth.add_subcommand("waves", "(not implemented yet: issue 3)");
  sub->allow_extras();
  sub->callback([] { throw std::runtime_error("'wavetank synth waves' is not implemented yet (issue 3)"); });
}

}  // namespace wavetank::app
