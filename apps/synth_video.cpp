// wavetank synth video: placeholder until issue 4 lands. It says so and exits 1; it is not done.

#include <stdexcept>

#include "commands.hpp"

namespace wavetank::app {

void register_synth_video(CLI::App& synth, AppState& /*state*/) {
  auto* sub = synth.add_subcommand("video", "(not implemented yet: issue 4)");
  sub->allow_extras();
  sub->callback([] { throw std::runtime_error("'wavetank synth video' is not implemented yet (issue 4)"); });
}

}  // namespace wavetank::app
