// wavetank thickness: placeholder until issue 4 lands. It says so and exits 1; it is not done.

#include <stdexcept>

#include "commands.hpp"

namespace wavetank::app {

void register_thickness(CLI::App& app, AppState& /*state*/) {
  auto* sub = app.add_subcommand("thickness", "(not implemented yet: issue 4)");
  sub->allow_extras();
  sub->callback([] { throw std::runtime_error("'wavetank thickness' is not implemented yet (issue 4)"); });
}

}  // namespace wavetank::app
