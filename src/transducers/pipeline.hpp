#pragma once
// `wavetank waves RUN_DIR` as a library call: the transducer records of a run turned into the
// wave the floes felt (DESIGN.md contract keys plus window_s, harmonics, statistics,
// k_residual and 1-sigma uncertainties). Method and options: docs/waves.md.

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <utility>

#include "core/run_file.hpp"

namespace wavetank::transducers {

struct WavesOptions {
  /// Analysis window [t0, t1] in record time; overrides run.yaml's window_s and the
  /// automatic steady window. It is shortened to a whole number of periods.
  std::optional<std::pair<double, double>> window_s;
  /// Harmonics fitted and reported: f0, 2 f0, ... (limited to those below Nyquist).
  int harmonics = 3;
  /// Steady window: one-period RMS envelope within this fraction of its typical level.
  double steady_tolerance = 0.1;
  /// Steady window: at least this many periods, else the whole record is used (warned).
  int min_steady_periods = 8;
  /// false: skip the k fit and use the dispersion k (the incident/reflected split still runs).
  bool fit_array_k = true;
  /// Array fit: k searched over k_dispersion (1 +- k_search).
  double k_search = 0.3;
  /// k_array becomes the best estimate when its relative 1-sigma is at most this.
  double max_array_k_relative_sd = 0.02;
  /// Pressure -> surface: response factors below this are not inverted (noise x 10).
  double response_floor = 0.1;
  /// Pressure -> surface and spectral statistics: frequencies above cutoff_harmonics f0 dropped.
  double cutoff_harmonics = 3.5;
  /// NaN gaps up to this long are interpolated (warned); longer ones are an input error.
  double max_gap_s = 0.1;
  /// When set, a PNG of the records, the window and the spectrum (gnuplot).
  std::string plot_path;
};

/// Runs steps 1-9 of docs/waves.md on `run`. Throws InputError for bad input (exit 2) and
/// NumericalError for a flat signal or a failed fit (exit 3).
nlohmann::json analyze_run(const wavetank::RunSpec& run, const WavesOptions& options);

}  // namespace wavetank::transducers
