// wavetank sweep: placeholder until issue 7 lands. It says so and exits 1; it is not done.

#include <stdexcept>

#include "commands.hpp"

namespace wavetank::app {

void register_sweep(CLI::App& app, AppState& /*state*/) {
  auto* sub = app.add_subcommand("sweep", "(not implemented yet: issue 7)");
  sub->allow_extras();
  sub->callback([] { throw std::runtime_error("'wavetank sweep' is not implemented yet (issue 7)"); });
}

}  // namespace wavetank::app
