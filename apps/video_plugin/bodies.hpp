#pragma once
// Command bodies that live in the video plugin (apps/video_plugin.hpp).

#include <nlohmann/json.hpp>

#include "video_plugin.hpp"

namespace wavetank::app {

nlohmann::json calibrate_camera_body(const CameraArgs& args);
nlohmann::json calibrate_window_body(const WindowArgs& args);

}  // namespace wavetank::app
