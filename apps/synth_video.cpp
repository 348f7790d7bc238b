// wavetank synth video: a side-window video with known truth (issue 4, docs/video.md).
//   --out DIR  standalone: DIR/side_window.avi, DIR/side_camera.yaml, DIR/truth.json
//   --run DIR  augments a run made by `wavetank synth waves`: adds the video and camera, a
//              video section in DIR/run.yaml and a "thickness" key in DIR/truth.json.

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/output.hpp"
#include "core/run_file.hpp"
#include "theory/equilibrium.hpp"
#include "video_plugin.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::app {
namespace {

namespace fs = std::filesystem;

// K_c/K_r' for the plateau thickness: the toolkit default 10^2.64 (docs/theory.md).
using theory::kDefaultKcOverKr;
// When the theory's thickness is not a visible rafted zone (below this many layers), render:
// five is where the experimenters switched from reading by eye to video (PHYSICS.md s. 4).
constexpr double kMinVisibleLayers = 2.0;
constexpr double kFallbackLayers = 5.0;
// Heave amplitude when no wave amplitude is known: 1 cm, typical of the tank runs.
constexpr double kDefaultHeaveM = 0.01;
constexpr const char* kVideoName = "side_window.avi";
constexpr const char* kCameraName = "side_camera.yaml";

struct SynthArgs {
  std::string out_dir, run_dir;
  std::optional<double> h_eq_m, boundary_speed, x0_start_m, heave_m, frequency_hz, barrier_x_m;
  std::optional<double> floe_thickness_m, concentration, drift_speed;
  std::string floe_bgr;
  video::SynthVideoSpec spec;
};

cv::Scalar parse_bgr(const std::string& text) {
  std::stringstream in(text);
  std::string part;
  std::vector<double> v;
  while (std::getline(in, part, ',')) {
    try {
      v.push_back(std::stod(part));
    } catch (const std::exception&) {
      throw InputError("", "--floe-bgr", "expected B,G,R numbers in 0..255, got '" + text + "'");
    }
  }
  if (v.size() != 3) throw InputError("", "--floe-bgr", "expected three numbers B,G,R");
  for (double c : v) {
    if (!(c >= 0 && c <= 255)) throw InputError("", "--floe-bgr", "expected values in 0..255");
  }
  return {v[0], v[1], v[2]};
}

// Places the view so the barrier sits near the right edge and the boundary mid-frame.
void place_view(video::SynthVideoSpec& s, const SynthArgs& a) {
  s.view_centre_x_m = s.barrier_x_m - 0.4 * s.view_width_m;
  s.x0_start_m = a.x0_start_m.value_or(s.barrier_x_m - 0.45 * s.view_width_m);
}

nlohmann::json run_synth(SynthArgs& a) {
  if (a.out_dir.empty() == a.run_dir.empty())
    throw InputError("", "--out/--run", "give exactly one of them");
  auto& s = a.spec;
  if (!a.floe_bgr.empty()) s.floe_bgr = parse_bgr(a.floe_bgr);
  nlohmann::json notes = nlohmann::json::array();
  std::string dir = a.out_dir;
  nlohmann::json truth_file = nlohmann::json::object();
  std::string truth_path;
  if (!a.run_dir.empty()) {
    dir = a.run_dir;
    const RunSpec run = read_run(a.run_dir);
    if (a.floe_thickness_m || a.concentration || a.barrier_x_m || a.frequency_hz) {
      throw InputError("", "--run",
                       "floes, barrier and frequency come from run.yaml in --run mode");
    }
    s.floe_thickness_m = run.floes.thickness_m;
    s.floe_size_m = run.floes.size_m;
    s.concentration = run.floes.concentration;
    if (!(run.barrier_x_m > 0))
      throw InputError(run.path, "barrier_x_m", "needed to place the pile");
    s.barrier_x_m = run.barrier_x_m;
    if (!(run.nominal_frequency_hz > 0))
      throw InputError(run.path, "wave.frequency_hz", "needed for the heave");
    s.frequency_hz = run.nominal_frequency_hz;
    const double omega = 2 * waves::kPi * s.frequency_hz;
    s.wave_number_rad_per_m = waves::wave_number(omega, run.water_depth_m);
    truth_path = (fs::path(dir) / "truth.json").string();
    if (fs::exists(truth_path)) {
      try {
        truth_file = nlohmann::json::parse(read_file_text(truth_path));
      } catch (const nlohmann::json::exception& e) {
        throw InputError(truth_path, "", std::string("not valid JSON: ") + e.what());
      }
      if (!truth_file.is_object()) throw InputError(truth_path, "", "expected a JSON object");
    }
    std::optional<double> amplitude;
    if (truth_file.contains("waves") && truth_file["waves"].contains("amplitude_m") &&
        truth_file["waves"]["amplitude_m"].is_number()) {
      amplitude = truth_file["waves"]["amplitude_m"].get<double>();
    }
    const double k = s.wave_number_rad_per_m;
    s.heave_amplitude_m = a.heave_m.value_or(amplitude.value_or(kDefaultHeaveM));
    if (a.h_eq_m) {
      s.equilibrium_thickness_m = *a.h_eq_m;
      notes.push_back("h_eq from --h-eq-m");
    } else {
      double h = 0.0;
      if (amplitude) {
        const double b = theory::beta(kDefaultKcOverKr, 1.0, *amplitude * k, k * s.floe_size_m);
        h = theory::exact_thickness(b) / k;
      }
      if (h >= kMinVisibleLayers * s.floe_thickness_m) {
        s.equilibrium_thickness_m = h;
        notes.push_back(
            "h_eq from the exact root with K_c/K_r' = 10^2.64 and truth waves.amplitude_m");
      } else {
        s.equilibrium_thickness_m = kFallbackLayers * s.floe_thickness_m;
        notes.push_back("h_eq = 5 floe thicknesses: the exact root with K_c/K_r' = 10^2.64 gives " +
                        std::to_string(h) + " m, no visible rafted zone");
      }
    }
    // Drift V = Stokes drift omega k A^2 (surface), boundary speed from eq 19 (upwave: < 0).
    const double v = a.drift_speed.value_or(omega * k * s.heave_amplitude_m * s.heave_amplitude_m);
    s.drift_speed_m_per_s = v;
    if (a.boundary_speed) {
      s.boundary_speed_m_per_s = *a.boundary_speed;
    } else {
      const auto speed = theory::boundary_speed_m_per_s(v, s.floe_thickness_m, s.concentration,
                                                        s.equilibrium_thickness_m);
      s.boundary_speed_m_per_s = speed ? -*speed : 0.0;
      notes.push_back("boundary speed from eq 19 with the Stokes drift omega k A^2 of the heave");
    }
  } else {
    if (a.floe_thickness_m) s.floe_thickness_m = *a.floe_thickness_m;
    if (a.concentration) s.concentration = *a.concentration;
    if (a.barrier_x_m) s.barrier_x_m = *a.barrier_x_m;
    if (a.frequency_hz) s.frequency_hz = *a.frequency_hz;
    if (a.h_eq_m) s.equilibrium_thickness_m = *a.h_eq_m;
    if (a.boundary_speed) s.boundary_speed_m_per_s = *a.boundary_speed;
    if (a.heave_m) s.heave_amplitude_m = *a.heave_m;
    if (a.drift_speed) s.drift_speed_m_per_s = *a.drift_speed;
    ensure_directory(dir);
    truth_path = (fs::path(dir) / "truth.json").string();
  }
  place_view(s, a);
  video_plugin().validate_synth_video(s);
  const std::string video_path = (fs::path(dir) / kVideoName).string();
  const std::string camera_path = (fs::path(dir) / kCameraName).string();
  nlohmann::json truth = video_plugin().render_synthetic_video(s, video_path, camera_path);
  truth["notes"] = notes;
  truth_file["thickness"] = truth;
  if (!a.run_dir.empty()) {
    const std::string run_path = (fs::path(dir) / "run.yaml").string();
    YAML::Node root = YAML::LoadFile(run_path);
    YAML::Node video;
    video["file"] = kVideoName;
    video["camera"] = kCameraName;
    video["t0_s"] = s.t0_s;
    root["video"] = video;
    YAML::Emitter emitter;
    emitter << root;
    write_text_atomic(run_path, std::string(emitter.c_str()) + "\n");
    read_run(run_path);  // the run must stay loadable
  }
  write_json_atomic(truth_path, truth_file);
  nlohmann::json out = truth;
  out["video"] = video_path;
  out["camera"] = camera_path;
  out["truth"] = truth_path;
  out["video_bytes"] = static_cast<double>(fs::file_size(video_path));
  out["warnings"] = nlohmann::json::array();
  return out;
}

}  // namespace

void register_synth_video(CLI::App& synth, AppState& /*state*/) {
  auto* sub = synth.add_subcommand("video", "side-window video of a rafted pile with known truth");
  auto args = std::make_shared<SynthArgs>();
  auto common = std::make_shared<CommonOptions>();
  add_common_options(*sub, *common);
  auto& a = *args;
  auto& s = a.spec;
  sub->add_option("--out", a.out_dir,
                  "standalone: write side_window.avi, side_camera.yaml, truth.json here");
  sub->add_option("--run", a.run_dir, "augment this run directory (run.yaml, truth.json)");
  sub->add_option("--h-eq-m", a.h_eq_m,
                  "equilibrium (plateau) thickness (default 0.03; --run: see docs)");
  sub->add_option("--boundary-speed-m-per-s", a.boundary_speed,
                  "dx0/dt, negative = upwave (default -0.002)");
  sub->add_option("--x0-start-m", a.x0_start_m, "boundary at the first frame (default: mid-frame)");
  sub->add_option("--heave-m", a.heave_m, "heave (wave) amplitude (default 0.01)");
  sub->add_option("--frequency-hz", a.frequency_hz, "wave frequency (default 0.86)");
  sub->add_option("--barrier-x-m", a.barrier_x_m, "barrier position (default 15)");
  sub->add_option("--floe-thickness-m", a.floe_thickness_m,
                  "single floe thickness d (default 0.006)");
  sub->add_option("--concentration", a.concentration, "C0 of the incoming floes (default 0.8)");
  sub->add_option("--drift-speed-m-per-s", a.drift_speed,
                  "speed of the incoming floes (default 0.01)");
  sub->add_option("--floe-bgr", a.floe_bgr, "floe colour B,G,R (default 245,245,245)");
  sub->add_option("--width-px", s.width_px, "image width")->capture_default_str();
  sub->add_option("--height-px", s.height_px, "image height")->capture_default_str();
  sub->add_option("--fps", s.fps, "frame rate")->capture_default_str();
  sub->add_option("--duration-s", s.duration_s, "video length")->capture_default_str();
  sub->add_option("--t0-s", s.t0_s, "run time of the first frame")->capture_default_str();
  sub->add_option("--view-width-m", s.view_width_m, "window width seen across the image")
      ->capture_default_str();
  sub->add_option("--transition-length-m", s.transition_length_m, "length of the linear transition")
      ->capture_default_str();
  sub->add_option("--roll-deg", s.roll_deg, "camera roll (image tilt)")->capture_default_str();
  sub->add_option("--keystone-per-px", s.keystone_per_px, "perspective term of the homography")
      ->capture_default_str();
  sub->add_option("--k1", s.radial_k1, "radial lens distortion k1")->capture_default_str();
  sub->add_option("--noise", s.noise_sd, "Gaussian noise sd (8-bit units)")->capture_default_str();
  sub->add_option("--blur-px", s.blur_px, "optical blur sigma")->capture_default_str();
  sub->add_option("--lighting-gradient", s.lighting_gradient,
                  "relative brightness change across the image")
      ->capture_default_str();
  sub->add_option("--bubbles", s.bubbles_per_frame, "bubbles per frame")->capture_default_str();
  sub->add_option("--quality", s.jpeg_quality, "MJPG quality 10..100")->capture_default_str();
  sub->add_option("--seed", s.seed, "noise seed")->capture_default_str();
  sub->callback([sub, args, common] {
    // Every number given must be finite. Found by the bad-input battery: --h-eq-m inf (and
    // --heave-m inf, --barrier-x-m nan, ...) rendered a video and a truth.json with null
    // thickness and layers, exit 0. validate() compares, and NaN fails no comparison.
    for (const CLI::Option* opt : sub->get_options()) {
      for (const std::string& r : opt->results()) {
        char* end = nullptr;
        const double v = std::strtod(r.c_str(), &end);
        if (!r.empty() && end && *end == '\0' && !std::isfinite(v)) {
          throw InputError("", opt->get_name(), "expected a finite number, got '" + r + "'");
        }
      }
    }
    apply_threads(*common);
    emit_result(*common, run_synth(*args));
  });
}

}  // namespace wavetank::app
