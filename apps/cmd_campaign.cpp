// wavetank campaign: placeholder until issue 6 lands. It says so and exits 1; it is not done.

#include <stdexcept>

#include "commands.hpp"

namespace wavetank::app {

void register_campaign(CLI::App& app, AppState& /*state*/) {
  auto* sub = app.add_subcommand("campaign", "(not implemented yet: issue 6)");
  sub->allow_extras();
  sub->callback([] { throw std::runtime_error("'wavetank campaign' is not implemented yet (issue 6)"); });
}

}  // namespace wavetank::app
