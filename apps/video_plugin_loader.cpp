// Loads wavetank_video_plugin.so on first need (apps/video_plugin.hpp, docs/video.md).

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/error.hpp"
#include "video_plugin.hpp"

namespace wavetank::app {
namespace {

constexpr const char* kPluginFile = "wavetank_video_plugin.so";
constexpr const char* kPluginEnv = "WAVETANK_VIDEO_PLUGIN";
constexpr const char* kEntry = "wavetank_video_plugin_entry";

// Next to the executable (the build tree), else the install layout bin/../lib/wavetank/.
std::string plugin_path() {
  if (const char* env = std::getenv(kPluginEnv); env && *env) return env;
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path dir = fs::read_symlink("/proc/self/exe", ec).parent_path();
  const fs::path beside = dir / kPluginFile;
  if (ec || fs::exists(beside, ec)) return beside.string();
  const fs::path installed = dir.parent_path() / "lib" / "wavetank" / kPluginFile;
  return fs::exists(installed, ec) ? installed.string() : beside.string();
}

VideoPlugin load() {
  const std::string path = plugin_path();
  // RTLD_LOCAL: the plugin's copies of core and OpenCV stay its own. Never closed: objects it
  // made (FloeVideoWriter) may live until exit.
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = ::dlerror();
    throw InputError(path, "",
                     std::string("cannot load the video plugin (needed by the video commands; "
                                 "set ") +
                         kPluginEnv + " to its path): " + (why ? why : "unknown error"));
  }
  auto* entry = reinterpret_cast<int (*)(VideoPlugin*)>(::dlsym(handle, kEntry));
  if (!entry) throw InputError(path, kEntry, "not a wavetank video plugin (no entry point)");
  VideoPlugin plugin{};
  const int abi = entry(&plugin);
  if (abi != kVideoPluginAbi || plugin.abi != kVideoPluginAbi) {
    throw InputError(path, "abi",
                     "video plugin built for interface " + std::to_string(abi) +
                         ", this wavetank needs " + std::to_string(kVideoPluginAbi) +
                         ": rebuild or reinstall both together");
  }
  return plugin;
}

}  // namespace

const VideoPlugin& video_plugin() {
  static const VideoPlugin plugin = load();
  return plugin;
}

}  // namespace wavetank::app
