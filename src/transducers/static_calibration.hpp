#pragma once
// `wavetank calibrate transducers`: the lab's static calibration. The water is held at known
// levels above the sensors for some seconds each; per channel, the mean voltage of every hold
// is fitted by least squares to V = offset + p / gain, p = rho g head.

#include <string>
#include <vector>

namespace wavetank::transducers {

/// One hold: samples with t0_s <= t <= t1_s, water head_m above the sensors.
struct CalibrationLevel {
  double t0_s = 0.0;
  double t1_s = 0.0;
  double head_m = 0.0;
};

/// Parses "T0:T1=HEAD,T0:T1=HEAD,..." (seconds, metres of water); InputError names --levels.
std::vector<CalibrationLevel> parse_levels(const std::string& text);

struct StaticChannelFit {
  std::string name;
  double gain_pa_per_volt = 0.0;
  double offset_volt = 0.0;
  double gain_sd_pa_per_volt = 0.0;     // 1-sigma from the fit residuals (0 with 2 levels)
  double linearity_residual_pa = 0.0;   // largest |fit residual| over the levels
  double linearity_percent_span = 0.0;  // the same, in % of the calibrated pressure span
  std::vector<double> mean_volt;        // per level
  bool bad = false;
};

struct StaticCalibration {
  std::vector<StaticChannelFit> channels;
  std::vector<std::string> warnings;
};

/// Fits every channel of `csv_path` (time_s + one column of volts a channel).
StaticCalibration calibrate_static(const std::string& csv_path,
                                   const std::vector<CalibrationLevel>& levels,
                                   double water_density_kg_m3);

/// The calibration YAML read by read_calibration(): channels: [{name, gain_pa_per_volt,
/// offset_volt}].
std::string calibration_yaml(const StaticCalibration& c, const std::string& source);

}  // namespace wavetank::transducers
