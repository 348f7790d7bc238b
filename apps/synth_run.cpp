// wavetank synth run RUN_YAML_OR_DIR --out DIR: a complete synthetic tank run rendered from a
// twin simulation (issue 6, "closing the loop"; docs/formats.md, docs/video.md). The twin runs
// on the run's tank scene; its imposed wave gives transducers.csv, its floe states give
// side_window.avi (the window plane's cut of the pile, synth_floes.hpp), and truth.json holds
// the wave ("waves"), the twin's own thickness ("thickness") and the twin's summary ("twin").

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/output.hpp"
#include "core/periods.hpp"
#include "core/run_file.hpp"
#include "transducers/synth.hpp"
#include "twin/twin.hpp"
#include "video_plugin.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kVideoName = "side_window.avi";
constexpr const char* kCameraName = "side_camera.yaml";
// Video length by default: the twin's own plateau window (scene.probes.plateau_window_s, 0 =
// a quarter of the run: src/twin/scene.hpp), so the video shows the window in which the twin
// measures its equilibrium and truth.json's thickness is the twin's own h_eq of that window
// (the tank scenes: 12-18 s, 1.0-1.6 MB at 720x320, 10 fps).
constexpr double kTwinPlateauFraction = 0.25;
// Transducer records: at least 120 s, as the sample runs (the imposed wave is analytic, so
// the record may outlast the simulation; `wavetank waves` wants >= 8 steady periods).
constexpr double kMinRecordS = 120.0;
// The window: 1 m of glass with the barrier near the right edge (as `synth video`).
constexpr double kBarrierFromRight = 0.4;  // view centre = barrier - this x view width
// Glass-plane profile truth: points along x, averaged over the frames of the video's reported
// profile (its last whole periods counted from the first frame, core/periods.hpp).
constexpr int kGlassPoints = 400;
// The twin's probe lines across the strip (src/twin/twin.cpp kProfileLines): y = W (l + 1/2) / 4.
// The window plane defaults to the first of them.
constexpr int kProbeLines = 4;

struct RunArgs {
  std::string input, out_dir;
  std::string fidelity = "default";
  std::optional<double> amplitude_m, duration_s, video_s, record_s, glass_y_m;
  unsigned seed = 1;
  video::FloeVideoSpec spec;
};

double amplitude_for(const RunArgs& a, const RunSpec& run) {
  if (a.amplitude_m) {
    if (!(*a.amplitude_m > 0 && std::isfinite(*a.amplitude_m)))
      throw InputError("", "--amplitude-m", "expected a positive amplitude");
    return *a.amplitude_m;
  }
  const std::string truth = (fs::path(run.dir) / "truth.json").string();
  if (fs::exists(truth)) {
    const auto j = nlohmann::json::parse(read_file_text(truth), nullptr, false);
    if (j.is_discarded()) throw InputError(truth, "", "not valid JSON");
    if (j.contains("waves") && j["waves"].contains("amplitude_m") &&
        j["waves"]["amplitude_m"].is_number()) {
      return j["waves"]["amplitude_m"].get<double>();
    }
  }
  if (run.paddle_stroke.empty()) {
    throw InputError(run.path, "wave.paddle_stroke",
                     "missing, and no truth.json waves.amplitude_m: give --amplitude-m");
  }
  // Flap wavemaker transfer (Biesel) for the stroke setting, as `synth waves` does.
  double stroke = 0.0;
  const char* b = run.paddle_stroke.data();
  const char* e = b + run.paddle_stroke.size();
  const auto [p, ec] = std::from_chars(b, e, stroke);
  if (ec != std::errc() || p != e) {
    try {
      stroke = transducers::paddle_stroke_m(run.paddle_stroke);
    } catch (const InputError& err) {
      throw InputError(run.path, "wave.paddle_stroke", err.what());
    }
  }
  const double k = waves::wave_number(2 * waves::kPi * run.nominal_frequency_hz, run.water_depth_m);
  return 0.5 * stroke * transducers::flap_height_per_stroke(k * run.water_depth_m);
}

video::FloeShape floe_shape(twin::ShapeKind k) {
  switch (k) {
    case twin::ShapeKind::kSquare:
      return video::FloeShape::kSquare;
    case twin::ShapeKind::kDisc:
      return video::FloeShape::kDisc;
    case twin::ShapeKind::kSphere:
      return video::FloeShape::kSphere;
  }
  return video::FloeShape::kSquare;
}

void to_frame(const twin::FrameState& s, video::FloeFrame& frame) {
  frame.t_s = s.time_s;
  frame.wave_ramp = s.wave_ramp;
  frame.floes.resize(s.x.size());
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    const Eigen::Matrix3d r = s.q[i].toRotationMatrix();
    auto& f = frame.floes[i];
    f.centre_m = {s.x[i].x(), s.x[i].y(), s.x[i].z()};
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) f.rotation(a, b) = r(a, b);
    }
  }
}

// Least-squares slope of y(t) over t >= t_from (NaN with fewer than 3 points).
double slope_from(const nlohmann::json& t, const nlohmann::json& y, double t_from) {
  std::vector<double> tt, yy;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i].get<double>() >= t_from) {
      tt.push_back(t[i].get<double>());
      yy.push_back(y[i].get<double>());
    }
  }
  if (tt.size() < 3) return std::nan("");
  double mt = 0, my = 0;
  for (std::size_t i = 0; i < tt.size(); ++i) {
    mt += tt[i];
    my += yy[i];
  }
  mt /= tt.size();
  my /= tt.size();
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < tt.size(); ++i) {
    sxy += (tt[i] - mt) * (yy[i] - my);
    sxx += (tt[i] - mt) * (tt[i] - mt);
  }
  return sxx > 0 ? sxy / sxx : std::nan("");
}

// A YAML scalar holding the shortest decimal that reads back as v (yaml-cpp's own emitter
// writes 17 digits: 0.05 as 0.050000000000000003).
YAML::Node yaml_number(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return YAML::Node(ec == std::errc() ? std::string(buf, end) : std::to_string(v));
}

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json run_synth(RunArgs& a, const CommonOptions& common) {
  if (a.out_dir.empty()) throw InputError("", "--out", "expected an output directory");
  if (!fs::exists(a.input)) throw InputError(a.input, "", "no such run.yaml or run directory");
  const RunSpec run = read_run(a.input);
  if (!(run.nominal_frequency_hz > 0))
    throw InputError(run.path, "wave.frequency_hz", "needed for the twin's wave");
  const double amplitude = amplitude_for(a, run);
  const twin::Fidelity fidelity = twin::parse_fidelity(a.fidelity);
  twin::Scene scene = twin::scene_from_run(run, amplitude, run.nominal_frequency_hz, fidelity);
  if (a.duration_s) {
    if (!(*a.duration_s > 0 && *a.duration_s <= 1e5))
      throw InputError("", "--duration-s", "expected a positive duration (s)");
    scene.run.duration_s = *a.duration_s;
  }
  // A rendered run has the length it was asked for (the campaign's twin may run on to its
  // plateau: run.max_duration_s).
  scene.run.max_duration_s.reset();
  scene.supply.seed = a.seed;
  const double duration = scene.run.duration_s;
  auto& s = a.spec;
  if (!(s.fps > 0 && s.fps <= 240)) throw InputError("", "--fps", "expected (0, 240]");
  const double video_s =
      a.video_s.value_or(scene.probes.plateau_window_s > 0 ? scene.probes.plateau_window_s
                                                           : kTwinPlateauFraction * duration);
  if (!(video_s > 0 && video_s <= duration)) {
    throw InputError(
        "", "--video-s",
        "expected a video length in (0, duration = " + std::to_string(duration) + " s]");
  }
  const int frames = static_cast<int>(std::floor(video_s * s.fps + 1e-9));
  if (frames < 1) throw InputError("", "--video-s", "shorter than one frame");
  // Frames on the grid k / fps, the last one at or before the end of the run.
  const double t0 = std::floor((duration - (frames - 1) / s.fps) * s.fps + 1e-9) / s.fps;
  // The twin measures its equilibrium over the window the video shows.
  scene.probes.plateau_window_s = (frames - 1) / s.fps;

  // Transducer options, validated before the (long) simulation.
  transducers::SynthOptions w;
  w.out_dir = a.out_dir;
  w.id = run.id;
  w.water_depth_m = run.water_depth_m;
  w.frequency_hz = run.nominal_frequency_hz;
  w.amplitude_m = amplitude;
  w.paddle_stroke = run.paddle_stroke.empty() ? "maximum" : run.paddle_stroke;
  w.incident_phase_rad = scene.wave.phase_rad;  // the twin's eta = A cos(k x - omega t + phase)
  w.reflection_coefficient = 0.0;               // the twin's wave is not reflected
  w.second_harmonic = 0.0;                      // ... and linear
  w.ramp_s = scene.wave.ramp_periods / scene.wave.frequency_hz;  // the twin's (1 - cos) ramp
  w.ramp_down = false;
  w.duration_s = a.record_s.value_or(std::max(duration, kMinRecordS));
  w.seed = a.seed;
  w.water_density_kg_m3 = run.water_density_kg_m3;
  w.barrier_x_m = scene.domain.barrier_x_m;
  if (run.transducers) {
    w.kind = run.transducers->kind;
    w.units = run.transducers->units;
    w.x_m = run.transducers->x_m;
    w.depth_m = run.transducers->depth_m;
    w.calibration = run.transducers->calibration;
  } else {
    w.units = "pascal";  // no calibration to turn pressure into volts
  }
  transducers::apply_tank_sensors(w);  // realistic sensors, as the Table-1 preset
  if (w.kind == "elevation") w.depth_m = {0.0};
  const nlohmann::json waves_truth = transducers::synth_truth(w);

  // The window: the barrier near the right edge, the floes' shape and the imposed wave.
  s.barrier_x_m = scene.domain.barrier_x_m;
  s.view_centre_x_m = s.barrier_x_m - kBarrierFromRight * s.view_width_m;
  s.shape = floe_shape(scene.floes.shape);
  s.floe_size_m = scene.floes.size_m;
  s.floe_thickness_m = scene.floes.thickness_m;
  s.strip_width_m = scene.domain.sides == twin::SideBoundary::kPeriodic ? scene.domain.width_m : 0;
  s.glass_y_m = a.glass_y_m.value_or(scene.domain.width_m * 0.5 / kProbeLines);
  s.wave_amplitude_m = amplitude;
  s.omega_rad_per_s = 2 * waves::kPi * scene.wave.frequency_hz;
  s.wave_number_rad_per_m = waves::wave_number(s.omega_rad_per_s, scene.domain.water_depth_m);
  s.wave_phase_rad = scene.wave.phase_rad;
  s.seed = a.seed;
  const VideoPlugin& plugin = video_plugin();
  plugin.validate_floe_video(s);

  ensure_directory(a.out_dir);
  const fs::path dir(a.out_dir);
  const std::string video_path = (dir / kVideoName).string();
  const std::string camera_path = (dir / kCameraName).string();
  const std::unique_ptr<FloeVideoWriter> video = plugin.open_floe_video(s, video_path);
  video::FloeFrame frame;
  // The glass-plane thickness the window shows, averaged over the frames the video's reported
  // profile averages (its own truth): `wavetank thickness` counts whole periods of run.yaml's
  // wave.frequency_hz from the first frame and reports the last 3 (core/periods.hpp).
  const double x_lo = s.view_centre_x_m - 0.5 * s.view_width_m;
  const double x_hi = s.barrier_x_m;
  std::vector<double> frame_t(frames);
  for (int k = 0; k < frames; ++k) frame_t[k] = t0 + k / s.fps;
  // Not a structured binding: the frame observer below captures it (clang < 16 refuses).
  const std::pair<std::size_t, std::size_t> glass =
      profile_samples(frame_t, run.nominal_frequency_hz);
  std::vector<double> glass_x(kGlassPoints), glass_h(kGlassPoints, 0.0), probe_h(kGlassPoints, 0.0);
  std::vector<int> glass_present(kGlassPoints, 0), probe_present(kGlassPoints, 0);
  video::FloeVideoSpec line = s;  // a probe line of the twin, as a window plane
  for (int i = 0; i < kGlassPoints; ++i) glass_x[i] = x_lo + (x_hi - x_lo) * i / (kGlassPoints - 1);
  int glass_frames = 0;

  twin::SimulationOptions so;
  so.threads = common.threads;
  so.verbosity = common.verbosity();
  so.frame_every_s = 1.0 / s.fps;
  so.frame_from_s = t0;
  so.on_frame = [&](double, const twin::FrameState& state) {
    const auto index = static_cast<std::size_t>(video->frames());
    if (index >= static_cast<std::size_t>(frames)) return;
    to_frame(state, frame);
    video->add(frame);
    if (index >= glass.first && index < glass.second) {
      for (int i = 0; i < kGlassPoints; ++i) {
        const double g = plugin.glass_thickness_m(s, frame.floes, glass_x[i]);
        glass_h[i] += g;
        glass_present[i] += g > 0;
        double p = 0.0;
        for (int l = 0; l < kProbeLines; ++l) {
          line.glass_y_m = scene.domain.width_m * (l + 0.5) / kProbeLines;
          p += plugin.glass_thickness_m(line, frame.floes, glass_x[i]) / kProbeLines;
        }
        probe_h[i] += p;
        probe_present[i] += p > 0;
      }
      ++glass_frames;
    }
  };
  const nlohmann::json twin_json = twin::simulate(scene, so);
  if (video->frames() != frames) {
    throw std::logic_error("the twin produced " + std::to_string(video->frames()) + " of " +
                           std::to_string(frames) + " video frames");
  }
  const nlohmann::json video_summary = video->finish(camera_path);
  // Means over the frames where ice is present at x, as the video's reported profile (null:
  // never), and the fraction of frames with ice.
  auto present_mean = [&](const std::vector<double>& sum, const std::vector<int>& n) {
    nlohmann::json m = nlohmann::json::array(), f = nlohmann::json::array();
    for (int i = 0; i < kGlassPoints; ++i) {
      m.push_back(n[i] ? nlohmann::json(sum[i] / n[i]) : nlohmann::json(nullptr));
      f.push_back(static_cast<double>(n[i]) / std::max(1, glass_frames));
    }
    return std::pair{m, f};
  };
  const auto [glass_mean, glass_fraction] = present_mean(glass_h, glass_present);
  const auto [probe_mean, probe_fraction] = present_mean(probe_h, probe_present);

  transducers::write_synthetic_run(w);

  // run.yaml: what `synth waves` wrote, with the twin's floes, barrier and the video.
  const fs::path run_path = dir / "run.yaml";
  YAML::Node root = YAML::LoadFile(run_path.string());
  YAML::Node floes(YAML::NodeType::Map);
  floes["shape"] = run.floes.shape;
  floes["size_m"] = yaml_number(run.floes.size_m);
  floes["thickness_m"] = yaml_number(run.floes.thickness_m);
  floes["density_kg_m3"] = yaml_number(run.floes.density_kg_m3);
  floes["friction"] = yaml_number(run.floes.friction);
  floes["concentration"] =
      yaml_number(scene.supply.feeder_concentration);  // C0 of the twin's supply
  root["floes"] = floes;
  root["barrier_x_m"] = yaml_number(scene.domain.barrier_x_m);
  YAML::Node vid(YAML::NodeType::Map);
  vid["file"] = kVideoName;
  vid["camera"] = kCameraName;
  vid["t0_s"] = yaml_number(t0);
  root["video"] = vid;
  YAML::Emitter emitter;
  emitter << root;
  write_text_atomic(run_path.string(),
                    std::string("# written by wavetank synth run\n") + emitter.c_str() + "\n");
  read_run(run_path.string());  // the run must stay loadable

  // truth.json: the wave, the twin's own thickness over the video's window, the twin.
  const double d = scene.floes.thickness_m;
  const double h = twin_json["equilibrium_thickness_m"].get<double>();
  const auto& bt = twin_json["boundary"]["t_s"];
  const auto& bx = twin_json["boundary"]["x0_m"];
  nlohmann::json th;
  th["source"] = "twin";
  th["equilibrium_thickness_m"] = h;
  th["equilibrium_thickness_sd_m"] = twin_json["equilibrium_thickness_sd_m"];
  th["equilibrium_reached"] = twin_json["equilibrium_reached"];
  th["layers"] = h / d;
  // The video's convention: dx0/dt, negative = upwave (the twin reports -dx0/dt).
  th["boundary_speed_m_per_s"] = number_or_null(slope_from(bt, bx, t0));
  int zone_samples = 0, samples = 0;
  for (const auto& t : twin_json["thickness_history"]["t_s"]) samples += t.get<double>() >= t0;
  for (const auto& t : bt) zone_samples += t.get<double>() >= t0;
  th["zone_fraction"] = samples ? static_cast<double>(zone_samples) / samples : 0.0;
  th["x0_start_m"] = nullptr;
  th["x0_end_m"] = nullptr;
  for (std::size_t i = 0; i < bt.size(); ++i) {
    if (bt[i].get<double>() >= t0 && th["x0_start_m"].is_null()) th["x0_start_m"] = bx[i];
  }
  if (!bx.empty() && !th["x0_start_m"].is_null()) th["x0_end_m"] = bx.back();
  th["profile"] = twin_json["profile"];
  const double glass_from = frame_t[glass.first], glass_to = frame_t[glass.second - 1];
  th["glass_profile"] = {
      {"x_m", glass_x},       {"thickness_m", glass_mean}, {"present_fraction", glass_fraction},
      {"from_s", glass_from}, {"to_s", glass_to},          {"frames", glass_frames}};
  th["probe_profile"] = {
      {"x_m", glass_x},        {"thickness_m", probe_mean}, {"present_fraction", probe_fraction},
      {"lines", kProbeLines},  {"from_s", glass_from},      {"to_s", glass_to},
      {"frames", glass_frames}};
  th["floe_thickness_m"] = d;
  th["floe_size_m"] = scene.floes.size_m;
  th["concentration"] = scene.supply.feeder_concentration;
  th["drift_speed_m_per_s"] = twin_json["drift_speed_m_per_s"];
  th["barrier_x_m"] = scene.domain.barrier_x_m;
  th["frequency_hz"] = scene.wave.frequency_hz;
  th["heave_amplitude_m"] = amplitude;
  th["wave_number_rad_per_m"] = s.wave_number_rad_per_m;
  th["fps"] = s.fps;
  th["frames"] = frames;
  th["t0_s"] = t0;
  th.update(plugin.view_and_look_truth(s, s));
  th["glass_y_m"] = s.glass_y_m;
  th["seed"] = a.seed;
  th["notes"] = nlohmann::json::array(
      {"thickness from the twin's probes over the video's window (plateau window = video length)",
       "the window shows the pile's cut by the plane y = glass_y_m of the periodic strip; "
       "glass_profile: that cut's thickness over the frames of the video's reported profile "
       "(its last 3 whole periods counted from the first frame, from_s..to_s), mean where ice "
       "is present (as the video's profile)",
       "probe_profile: the twin's probe thickness (mean of 4 lines across the strip, "
       "unsmoothed) over the same frames, mean where ice is present"});
  nlohmann::json truth = {{"waves", waves_truth}, {"thickness", th}, {"twin", twin_json}};
  const std::string truth_path = (dir / "truth.json").string();
  write_json_atomic(truth_path, truth);

  nlohmann::json out;
  out["out"] = a.out_dir;
  out["fidelity"] = twin::fidelity_name(fidelity);
  out["amplitude_m"] = amplitude;
  out["frequency_hz"] = scene.wave.frequency_hz;
  out["simulated_s"] = twin_json["simulated_s"];
  out["floes"] = twin_json["floes"];
  out["equilibrium_thickness_m"] = h;
  out["boundary_speed_m_per_s"] = th["boundary_speed_m_per_s"];
  out["video"] = video_path;
  out["video_bytes"] = static_cast<double>(fs::file_size(video_path));
  out["video_frames"] = video_summary["frames"];
  out["video_t0_s"] = t0;
  out["record_s"] = w.duration_s;
  out["truth"] = truth_path;
  out["warnings"] = twin_json["warnings"];
  return out;
}

}  // namespace

void register_synth_run(CLI::App& synth, AppState& /*state*/) {
  auto* sub = synth.add_subcommand(
      "run", "a complete synthetic tank run rendered from a twin simulation (RUN_YAML_OR_DIR)");
  auto args = std::make_shared<RunArgs>();
  auto common = std::make_shared<CommonOptions>();
  add_common_options(*sub, *common);
  auto& a = *args;
  auto& s = a.spec;
  // Sample-run defaults: 720 x 320 px, 10 fps, MJPG quality 60 (about 2.3 MB per 24 s).
  s.width_px = 720;
  s.height_px = 320;
  s.jpeg_quality = 60;
  sub->add_option("input", a.input, "run.yaml or a run directory (depth, floes, barrier, array)")
      ->required();
  sub->add_option("--out", a.out_dir, "run directory to write")->required();
  sub->add_option("--fidelity", a.fidelity, "twin tank scene: low | default | full")
      ->capture_default_str();
  sub->add_option("--amplitude-m", a.amplitude_m,
                  "incident wave amplitude (default: input truth.json, else the paddle stroke)");
  sub->add_option("--seed", a.seed, "floe placement and noise seed")->capture_default_str();
  sub->add_option("--duration-s", a.duration_s, "simulated duration (default: the fidelity's)");
  sub->add_option("--video-s", a.video_s,
                  "video length, the end of the run (default: the twin's plateau window)");
  sub->add_option("--record-s", a.record_s, "transducer record length (default max(run, 120 s))");
  sub->add_option("--glass-y-m", a.glass_y_m,
                  "window plane across the strip (default: the twin's first probe line, W/8)");
  sub->add_option("--width-px", s.width_px, "image width")->capture_default_str();
  sub->add_option("--height-px", s.height_px, "image height")->capture_default_str();
  sub->add_option("--fps", s.fps, "frame rate")->capture_default_str();
  sub->add_option("--view-width-m", s.view_width_m, "window width seen")->capture_default_str();
  sub->add_option("--noise", s.noise_sd, "image noise sd (8-bit units)")->capture_default_str();
  sub->add_option("--blur-px", s.blur_px, "optical blur sigma")->capture_default_str();
  sub->add_option("--quality", s.jpeg_quality, "MJPG quality 10..100")->capture_default_str();
  sub->callback([args, common] {
    apply_threads(*common);
    emit_result(*common, run_synth(*args, *common));
  });
}

}  // namespace wavetank::app
