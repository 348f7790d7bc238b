// wavetank study thickness: placeholder until issue 4 lands. It says so and exits 1; it is not done.

#include <stdexcept>

#include "commands.hpp"

namespace wavetank::app {

void register_study_thickness(CLI::App& study, AppState& /*state*/) {
  auto* sub = study.add_subcommand("thickness", "(not implemented yet: issue 4)");
  sub->allow_extras();
  sub->callback([] { throw std::runtime_error("'wavetank study thickness' is not implemented yet (issue 4)"); });
}

}  // namespace wavetank::app
