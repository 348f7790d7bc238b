#pragma once
// run.yaml: one tank run (DESIGN.md "File formats"). Paths are resolved relative to the
// run file's directory. Unknown keys are an error naming the key.

#include <optional>
#include <string>
#include <vector>

namespace wavetank {

struct TransducerSpec {
  std::string file;               // resolved path of the CSV (time_s + one column a channel)
  std::string kind = "pressure";  // pressure | elevation
  std::string units = "volt";     // volt | pascal | metre (pressure head or elevation)
  std::string calibration;        // resolved path; required when units == volt
  std::vector<double> depth_m;    // below calm water, one per channel (scalar broadcast)
  std::vector<double> x_m;        // along the tank, one per channel
  std::optional<std::pair<double, double>> window_s;  // user-chosen steady window
};

struct VideoSpec {
  std::string file;    // resolved path
  std::string camera;  // resolved path of the OpenCV FileStorage camera file
  double t0_s = 0.0;   // run time of the first frame
};

struct FloeSpec {
  std::string shape = "square";  // square | disc | sphere
  double size_m = 0.05;          // side (square) or diameter (disc, sphere)
  double thickness_m = 0.006;
  double density_kg_m3 = 900.0;  // PHYSICS.md: not given for the tank plastic, 900 assumed
  double friction = 0.0;
  double concentration = 1.0;  // C0 of the incoming floes (eq 17-19)
};

struct RunSpec {
  std::string path;  // the run.yaml itself
  std::string dir;   // its directory
  std::string id;
  double water_depth_m = 0.0;
  double nominal_frequency_hz = 0.0;  // wave.frequency_hz (setting, not a measurement)
  std::string paddle_stroke;          // wave.paddle_stroke: maximum | middle | low | a number
  std::optional<TransducerSpec> transducers;
  std::optional<VideoSpec> video;
  FloeSpec floes;
  double barrier_x_m = 0.0;
  double water_density_kg_m3 = 1000.0;
};

/// Reads and validates `path_or_dir` (a run.yaml or a directory holding one).
RunSpec read_run(const std::string& path_or_dir);

}  // namespace wavetank
