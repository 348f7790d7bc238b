// wavetank calibrate window: placeholder until issue 4 lands. It says so and exits 1; it is not done.

#include <stdexcept>

#include "commands.hpp"

namespace wavetank::app {

void register_calibrate_window(CLI::App& calibrate, AppState& /*state*/) {
  auto* sub = calibrate.add_subcommand("window", "(not implemented yet: issue 4)");
  sub->allow_extras();
  sub->callback([] { throw std::runtime_error("'wavetank calibrate window' is not implemented yet (issue 4)"); });
}

}  // namespace wavetank::app
