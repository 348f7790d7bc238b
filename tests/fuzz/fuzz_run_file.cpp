// libFuzzer target: run.yaml (core/run_file.hpp). read_run takes a path, so the input is
// written to run.yaml in a per-process scratch directory that also holds the files a run
// refers to (transducers.csv, a calibration, a video and a camera file), so valid runs get
// past the existence checks. Expected outcomes: a RunSpec, or InputError naming a file.
// On success the spec's invariants are checked; a violation aborts.

#include <cmath>
#include <cstdlib>

#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "core/error.hpp"
#include "core/run_file.hpp"
#include "fuzz_support.hpp"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

bool finite_all(const std::vector<double>& v) {
  for (double x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

const wavetank::fuzz::ScratchDir& scratch() {
  static const wavetank::fuzz::ScratchDir dir;
  static const bool ready = [] {
    dir.write("transducers.csv", "time_s,p1,p2\n0,0,0\n0.1,1,1\n");
    dir.write("calibration.yaml", "p1: {gain_pa_per_volt: 1000, offset_volt: 0}\n");
    dir.write("side_window.avi", "not a real video: only its existence is checked here");
    dir.write("side_camera.yaml", "%YAML:1.0\n");
    return true;
  }();
  (void)ready;
  return dir;
}

void check_run(const wavetank::RunSpec& run) {
  check(std::isfinite(run.water_depth_m) && run.water_depth_m > 0.0);
  check(run.water_density_kg_m3 > 0.0);
  check(std::isfinite(run.barrier_x_m));
  check(run.floes.size_m > 0.0 && run.floes.thickness_m > 0.0);
  // Known bug 6: without a floes: section the default floe density (900) is not checked
  // against water_density_kg_m3 (500..2000), src/core/run_file.cpp (floes block).
  const wavetank::FloeSpec defaults;
  const bool default_floes = run.floes.density_kg_m3 == defaults.density_kg_m3 &&
                             run.floes.size_m == defaults.size_m &&
                             run.floes.shape == defaults.shape;
  check(run.floes.density_kg_m3 < run.water_density_kg_m3 ||
        (default_floes && !wavetank::fuzz::kKnownBugsFatal));
  check(run.floes.concentration > 0.0 && run.floes.concentration <= 1.0);
  if (run.transducers) {
    const auto& t = *run.transducers;
    check(!t.x_m.empty() && t.depth_m.size() == t.x_m.size());
    check(finite_all(t.x_m) && finite_all(t.depth_m));
    if (t.kind == "pressure") {
      for (double z : t.depth_m) check(z >= 0.0 && z < run.water_depth_m);
    }
    if (t.window_s) check(t.window_s->second > t.window_s->first);
  }
  if (run.video) check(std::isfinite(run.video->t0_s));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& dir = scratch();
  dir.write("run.yaml", wavetank::fuzz::as_text(data, size));
  try {
    check_run(wavetank::read_run(dir.path().string()));
  } catch (const wavetank::InputError& e) {
    check(!e.file().empty());
  } catch (const YAML::BadConversion&) {
    // Known bug 1: a non-scalar key makes finish() throw (src/core/yaml_fields.cpp:195).
    if (wavetank::fuzz::kKnownBugsFatal) throw;
  } catch (const std::filesystem::filesystem_error&) {
    // Known bug 2: unchecked std::filesystem calls throw on ENAMETOOLONG/EACCES/ELOOP
    // (src/core/run_file.cpp:19,24,32).
    if (wavetank::fuzz::kKnownBugsFatal) throw;
  }
  return 0;
}
