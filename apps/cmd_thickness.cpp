// wavetank thickness RUN_DIR | VIDEO --camera FILE: pile thickness, equilibrium thickness and
// boundary speed from side-window video (issue 4; method in docs/video.md).

#include <filesystem>
#include <optional>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/run_file.hpp"
#include "video_plugin.hpp"

namespace wavetank::app {
namespace {

struct ThicknessArgs {
  std::string input;
  std::string camera;
  double floe_thickness_m = 0.006;  // PHYSICS.md s. 4: tank floes are 6 mm thick
  double concentration = 1.0;
  std::optional<double> barrier_x_m;
  double t0_s = 0.0;
  double start_s = 0.0, end_s = 0.0;
  bool has_start = false, has_end = false;
  video::ThicknessOptions options;
  std::optional<double> frequency_hz;
};

nlohmann::json run_thickness(ThicknessArgs& a, const CommonOptions& common, CLI::App& sub) {
  a.options.verbosity = common.verbosity();
  if (sub.count("--start")) a.options.start_s = a.start_s;
  if (sub.count("--end")) a.options.end_s = a.end_s;
  a.options.frequency_hz = a.frequency_hz;
  namespace fs = std::filesystem;
  const bool is_run = fs::is_directory(a.input) || fs::path(a.input).filename() == "run.yaml";
  if (is_run) {
    for (const char* video_only :
         {"--camera", "--floe-thickness-m", "--concentration", "--barrier-x-m", "--t0-s"}) {
      if (sub.count(video_only)) {
        throw InputError("", video_only,
                         "is for a video file input; a run directory takes it from run.yaml");
      }
    }
    return video_plugin().measure_run(read_run(a.input), a.options);
  }
  if (a.camera.empty()) {
    throw InputError(a.input, "--camera",
                     "a video file input needs --camera FILE (or give a run directory)");
  }
  video::VideoInputs in;
  in.video_path = a.input;
  in.camera_path = a.camera;
  in.t0_s = a.t0_s;
  in.floe_thickness_m = a.floe_thickness_m;
  in.concentration = a.concentration;
  in.barrier_x_m = a.barrier_x_m;
  return video_plugin().measure_video(in, a.options);
}

}  // namespace

void register_thickness(CLI::App& app, AppState& /*state*/) {
  auto* sub = app.add_subcommand(
      "thickness",
      "pile thickness h(x), equilibrium thickness and boundary speed from side-window video");
  auto args = std::make_shared<ThicknessArgs>();
  auto common = std::make_shared<CommonOptions>();
  add_common_options(*sub, *common);
  auto& a = *args;
  sub->add_option("input", a.input, "run directory (run.yaml with a video section) or a video file")
      ->required();
  sub->add_option("--camera", a.camera,
                  "camera file (OpenCV FileStorage YAML) for a video file input");
  sub->add_option("--floe-thickness-m", a.floe_thickness_m, "single floe thickness d (video input)")
      ->capture_default_str();
  sub->add_option("--concentration", a.concentration, "C0 of the incoming floes (video input)")
      ->capture_default_str();
  sub->add_option("--barrier-x-m", a.barrier_x_m,
                  "barrier position; columns beyond are masked (video input)");
  sub->add_option("--t0-s", a.t0_s, "run time of the first frame (video input)")
      ->capture_default_str();
  sub->add_option("--stride", a.options.stride, "process every N-th frame (others are not decoded)")
      ->capture_default_str();
  sub->add_option("--start", a.start_s, "start of the time window (run time, s)");
  sub->add_option("--end", a.end_s, "end of the time window (run time, s)");
  sub->add_option("--overlay", a.options.overlay_path,
                  "write the detected top, bottom, waterline and x0 on frames (.png or .avi)");
  sub->add_option("--frequency-hz", a.frequency_hz,
                  "wave frequency for period averaging (default: run.yaml, else from the heave)");
  sub->add_option("--column-step-px", a.options.column_step_px,
                  "profile column spacing in image pixels")
      ->capture_default_str();
  sub->add_option("--dz-m", a.options.dz_m, "vertical sample spacing (0: one image pixel)")
      ->capture_default_str();
  sub->add_option("--fps", a.options.fps, "frame rate override (image sequences)");
  sub->callback([args, common, sub] {
    apply_threads(*common);
    emit_result(*common, run_thickness(*args, *common, *sub));
  });
}

}  // namespace wavetank::app
