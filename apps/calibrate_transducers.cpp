// wavetank calibrate transducers: placeholder until issue 3 lands. It says so and exits 1; it is not done.

#include <stdexcept>

#include "commands.hpp"

namespace wavetank::app {

void register_calibrate_transducers(CLI::App& calibrate, AppState& /*state*/) {
  auto* sub = calibrate.add_subcommand("transducers", "(not implemented yet: issue 3)");
  sub->allow_extras();
  sub->callback([] { throw std::runtime_error("'wavetank calibrate transducers' is not implemented yet (issue 3)"); });
}

}  // namespace wavetank::app
