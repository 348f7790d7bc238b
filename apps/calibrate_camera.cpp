// wavetank calibrate camera: placeholder until issue 4 lands. It says so and exits 1; it is not done.

#include <stdexcept>

#include "commands.hpp"

namespace wavetank::app {

void register_calibrate_camera(CLI::App& calibrate, AppState& /*state*/) {
  auto* sub = calibrate.add_subcommand("camera", "(not implemented yet: issue 4)");
  sub->allow_extras();
  sub->callback([] { throw std::runtime_error("'wavetank calibrate camera' is not implemented yet (issue 4)"); });
}

}  // namespace wavetank::app
