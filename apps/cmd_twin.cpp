// wavetank twin: placeholder until issue 5 lands. It says so and exits 1; it is not done.

#include <stdexcept>

#include "commands.hpp"

namespace wavetank::app {

void register_twin(CLI::App& app, AppState& /*state*/) {
  auto* sub = app.add_subcommand("twin", "(not implemented yet: issue 5)");
  sub->allow_extras();
  sub->callback([] { throw std::runtime_error("'wavetank twin' is not implemented yet (issue 5)"); });
}

}  // namespace wavetank::app
