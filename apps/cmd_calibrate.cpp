// wavetank calibrate: calibration files (calib/). Each subcommand lives in its own file.

#include "commands.hpp"

namespace wavetank::app {

void register_calibrate(CLI::App& app, AppState& state) {
  auto* sub = app.add_subcommand("calibrate", "calibration files (calib/)");
  sub->require_subcommand(1);
  register_calibrate_transducers(*sub, state);
  register_calibrate_camera(*sub, state);
  register_calibrate_window(*sub, state);
}

}  // namespace wavetank::app
