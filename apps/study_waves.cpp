// wavetank study waves: placeholder until issue 3 lands. It says so and exits 1; it is not done.

#include <stdexcept>

#include "commands.hpp"

namespace wavetank::app {

void register_study_waves(CLI::App& study, AppState& /*state*/) {
  auto* sub = study.add_subcommand("waves", "(not implemented yet: issue 3)");
  sub->allow_extras();
  sub->callback([] { throw std::runtime_error("'wavetank study waves' is not implemented yet (issue 3)"); });
}

}  // namespace wavetank::app
