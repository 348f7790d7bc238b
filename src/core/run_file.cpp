#include "core/run_file.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "core/output.hpp"
#include "core/yaml_fields.hpp"

namespace wavetank {
namespace {

// A tank is metres deep, a field case at most a few km; anything deeper is a units mistake.
constexpr double kMaxWaterDepthM = 1.0e4;
// Transducer records longer than a day are not a tank run.
constexpr double kMaxPositionM = 1.0e5;

// std::filesystem queries that report failure (e.g. ENAMETOOLONG) as "no" instead of throwing.
bool is_directory_quiet(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_directory(path, ec);
}

bool is_file_quiet(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

std::string run_yaml_path(const std::string& path_or_dir) {
  if (is_directory_quiet(path_or_dir))
    return (std::filesystem::path(path_or_dir) / "run.yaml").string();
  return path_or_dir;
}

void require_file(const YamlMap& map, const std::string& key, const std::string& resolved) {
  if (!is_file_quiet(resolved))
    map.fail(key, "file '" + resolved + "' does not exist or is not a file");
}

}  // namespace

RunSpec read_run(const std::string& path_or_dir) {
  RunSpec run;
  run.path = run_yaml_path(path_or_dir);
  if (!is_file_quiet(run.path)) throw InputError(run.path, "", "run file does not exist");
  run.dir = std::filesystem::path(run.path).parent_path().string();
  YamlMap root = YamlMap::load_file(run.path);
  run.id = root.text_or("id", std::filesystem::path(run.dir).filename().string());
  run.water_depth_m = root.number("water_depth_m", {0.0, kMaxWaterDepthM, true, false});
  run.water_density_kg_m3 = root.number_or("water_density_kg_m3", 1000.0, {500.0, 2000.0});
  if (root.has("wave")) {
    YamlMap wave = root.map("wave");
    run.nominal_frequency_hz = wave.number_or("frequency_hz", 0.0, Range::positive());
    run.paddle_stroke = wave.text_or("paddle_stroke", "");
    wave.finish();
  }
  if (root.has("transducers")) {
    YamlMap t = root.map("transducers");
    TransducerSpec spec;
    spec.file = resolve_beside(run.path, t.text("file"));
    require_file(t, "file", spec.file);
    spec.kind = t.choice_or("kind", {"pressure", "elevation"}, "pressure");
    spec.units = t.choice_or("units", {"volt", "pascal", "metre"}, "volt");
    spec.x_m = t.numbers("x_m", {-kMaxPositionM, kMaxPositionM});
    if (spec.x_m.empty()) t.fail("x_m", "expected at least one channel position");
    if (spec.kind == "pressure") {
      spec.depth_m = t.numbers_or_scalar("depth_m", spec.x_m.size(), Range::non_negative());
      for (double z : spec.depth_m) {
        if (!(z < run.water_depth_m)) {
          t.fail("depth_m", "transducer depth " + std::to_string(z) +
                                " m is not above the bed (water depth " +
                                std::to_string(run.water_depth_m) + " m)");
        }
      }
    } else {
      spec.depth_m = t.has("depth_m")
                         ? t.numbers_or_scalar("depth_m", spec.x_m.size(), Range::non_negative())
                         : std::vector<double>(spec.x_m.size(), 0.0);
    }
    if (spec.units == "volt") {
      spec.calibration = resolve_beside(run.path, t.text("calibration"));
      require_file(t, "calibration", spec.calibration);
    } else if (t.has("calibration")) {
      spec.calibration = resolve_beside(run.path, t.text("calibration"));
    }
    if (t.has("window_s")) {
      auto w = t.numbers("window_s", Range::non_negative());
      if (w.size() != 2 || !(w[1] > w[0])) t.fail("window_s", "expected [t0, t1] with t1 > t0");
      spec.window_s = std::make_pair(w[0], w[1]);
    }
    t.finish();
    run.transducers = spec;
  }
  if (root.has("video")) {
    YamlMap v = root.map("video");
    VideoSpec spec;
    spec.file = resolve_beside(run.path, v.text("file"));
    require_file(v, "file", spec.file);
    spec.camera = resolve_beside(run.path, v.text("camera"));
    require_file(v, "camera", spec.camera);
    spec.t0_s = v.number_or("t0_s", 0.0);
    v.finish();
    run.video = spec;
  }
  if (root.has("floes")) {
    YamlMap f = root.map("floes");
    run.floes.shape = f.choice_or("shape", {"square", "disc", "sphere"}, "square");
    run.floes.size_m = f.number_or("size_m", run.floes.size_m, Range::positive());
    run.floes.thickness_m = f.number_or("thickness_m", run.floes.thickness_m, Range::positive());
    run.floes.density_kg_m3 =
        f.number_or("density_kg_m3", run.floes.density_kg_m3, Range::positive());
    run.floes.friction = f.number_or("friction", run.floes.friction, Range::non_negative());
    run.floes.concentration =
        f.number_or("concentration", run.floes.concentration, {0.0, 1.0, true, false});
    if (!(run.floes.thickness_m < run.floes.size_m) && run.floes.shape != "sphere") {
      f.fail("thickness_m", "expected a floe thinner than its size");
    }
    f.finish();
  }
  // Checked after the floes block so that the default density is checked too.
  if (!(run.floes.density_kg_m3 < run.water_density_kg_m3)) {
    const std::string problem = "floes (" + std::to_string(run.floes.density_kg_m3) +
                                " kg/m^3) must be lighter than the water (" +
                                std::to_string(run.water_density_kg_m3) + " kg/m^3)";
    if (root.has("floes") && root.map("floes").has("density_kg_m3")) {
      root.map("floes").fail("density_kg_m3", problem);
    }
    root.fail("water_density_kg_m3", problem);
  }
  run.barrier_x_m = root.number_or("barrier_x_m", 0.0, {-kMaxPositionM, kMaxPositionM});
  root.finish();
  return run;
}

}  // namespace wavetank
