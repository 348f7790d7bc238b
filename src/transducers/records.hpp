#pragma once
// Step 1 of `wavetank waves`: transducer records read from a run, calibrated to metres
// (pressure head for pressure sensors, elevation for wave staffs), gaps filled, the mean and
// a linear drift removed.

#include <string>
#include <vector>

#include "core/run_file.hpp"

namespace wavetank::transducers {

/// One channel of a calibration file `channels: [{name, gain_pa_per_volt, offset_volt}]`.
struct ChannelCalibration {
  std::string name;
  double gain_pa_per_volt = 0.0;
  double offset_volt = 0.0;
};

/// Reads a calibration YAML file; throws InputError naming the file and key.
std::vector<ChannelCalibration> read_calibration(const std::string& path);

/// Pressure (Pa) from a reading in volts: p = gain (V - offset).
double volts_to_pascal(double volt, const ChannelCalibration& c);

struct Records {
  std::string file;                // the CSV the records came from
  std::vector<std::string> names;  // channel names (CSV header)
  std::vector<double> time_s;      // uniform, strictly increasing
  double dt_s = 0.0;
  std::vector<std::vector<double>> head_m;  // per channel: metres of water (or elevation)
  std::vector<double> mean_m;               // per channel: mean removed (mean depth of a
                                            // pressure sensor below the mean surface)
  std::vector<double> drift_m_per_s;        // per channel: linear drift removed
  std::vector<std::size_t> clipped;         // per channel: samples sitting at the raw extremes
  std::vector<std::string> warnings;

  std::size_t channels() const { return head_m.size(); }
  std::size_t samples() const { return time_s.size(); }
};

/// Reads and calibrates the transducer records of `run` (units volt|pascal|metre, kind
/// pressure|elevation), checks uniform sampling, interpolates NaN gaps no longer than
/// `max_gap_s` (longer gaps are an InputError), and removes mean and linear drift.
Records load_records(const wavetank::RunSpec& run, double max_gap_s);

/// Linearly interpolates NaN runs no longer than `max_gap_samples`; returns the number of
/// samples filled. Throws InputError(file, field, ...) for a longer gap or an all-NaN channel.
std::size_t fill_gaps(std::vector<double>& x, std::size_t max_gap_samples, const std::string& file,
                      const std::string& field);

/// Least-squares fit x = mean + slope (t - t_mid); removes it from x and returns
/// {mean, slope_per_s}.
std::pair<double, double> remove_linear_trend(std::vector<double>& x,
                                              const std::vector<double>& time_s);

}  // namespace wavetank::transducers
