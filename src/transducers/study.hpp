#pragma once
// `wavetank study waves`: error in k and A against run time, for the methods offered and a
// range of record lengths, on synthetic runs with known truth.

#include <string>
#include <vector>

namespace wavetank::transducers {

struct StudyOptions {
  std::string out_dir;                                     // study_waves.csv, study_waves.png
  std::vector<double> record_s = {30, 60, 120, 240, 480};  // record lengths
  int trials = 5;                                          // noise seeds per case
  double noise_m = 1e-3;                                   // sensor noise (m of water)
};

struct StudyRow {
  std::string method;  // pipeline_array | pipeline_dispersion | fft_peak_bin
  double record_s = 0.0;
  int trials = 0;
  double median_k_error = 0.0;  // |k - k_true| / k_true
  double median_a_error = 0.0;  // |A - A_true| / A_true
  double median_time_s = 0.0;   // analysis only (parsing included), not synthesis
};

/// Runs the study (Table-1 run 5 geometry, 50 Hz, 8 sensors, reflection 0.08) and writes
/// out_dir/study_waves.csv and, when gnuplot is present, out_dir/study_waves.png.
std::vector<StudyRow> run_wave_study(const StudyOptions& options);

}  // namespace wavetank::transducers
