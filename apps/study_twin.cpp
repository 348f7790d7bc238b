// wavetank study twin: placeholder until issue 5 lands. It says so and exits 1; it is not done.

#include <stdexcept>

#include "commands.hpp"

namespace wavetank::app {

void register_study_twin(CLI::App& study, AppState& /*state*/) {
  auto* sub = study.add_subcommand("twin", "(not implemented yet: issue 5)");
  sub->allow_extras();
  sub->callback([] { throw std::runtime_error("'wavetank study twin' is not implemented yet (issue 5)"); });
}

}  // namespace wavetank::app
