#pragma once
// From per-frame column thicknesses to the pile's equilibrium thickness, profile and boundary
// (eq 17-19 of Dai et al. 2004). The pile heaves with the waves, so everything is averaged
// over whole wave periods first.

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace wavetank::video {

struct FrameColumns {
  double t_s = 0.0;
  std::vector<float> top_z_m;     // per grid column, NaN where no ice
  std::vector<float> bottom_z_m;  // per grid column, NaN where no ice
};

struct AnalysisInputs {
  std::vector<double> x_m;             // grid column positions (increasing towards the barrier)
  double floe_thickness_m = 0.006;     // d
  double concentration = 1.0;          // C0 of the incoming floes
  std::optional<double> frequency_hz;  // wave frequency; estimated from the heave when absent
};

struct PeriodResult {
  double t_s = 0.0;  // centre of the period
  double plateau_thickness_m = 0.0;
  std::optional<double> x0_m;     // boundary (transition midpoint)
  std::vector<double> profile_m;  // per column, NaN where no ice
};

struct Analysis {
  double frequency_hz = 0.0;
  std::string frequency_source;  // "given" | "heave"
  double heave_amplitude_m = 0.0;
  std::vector<PeriodResult> periods;
  std::vector<double> profile_m;  // mean of the last periods (core/periods.hpp kProfilePeriods)
  double profile_t_from_s = 0.0, profile_t_to_s = 0.0;  // first and last frame in profile_m
  double equilibrium_thickness_m = 0.0;
  double equilibrium_thickness_sd_m = 0.0;  // spatial sd over the plateau
  double equilibrium_thickness_se_m = 0.0;  // sd of per-period values / sqrt(periods)
  double plateau_x_min_m = 0.0, plateau_x_max_m = 0.0;
  std::optional<double> boundary_speed_m_per_s;
  std::optional<std::array<double, 2>> boundary_speed_ci95_m_per_s;
  int boundary_periods_used = 0;  // periods in the regression after outlier rejection
  double ice_column_fraction = 0.0;
  std::vector<std::string> warnings;
};

/// Analyses the frames (in time order). Throws NumericalError when no frame shows ice.
Analysis analyse(const std::vector<FrameColumns>& frames, const AnalysisInputs& inputs);

/// Plateau and boundary of one profile: h_plateau and the position where the profile crosses
/// (h_plateau + C0 d) / 2 coming from the barrier side; exposed for tests.
struct ProfileFeatures {
  double plateau_thickness_m = 0.0;
  double plateau_sd_m = 0.0;
  int plateau_first = 0, plateau_last = -1;  // column range
  std::optional<double> x0_m;
};
ProfileFeatures profile_features(const std::vector<double>& x_m, const std::vector<double>& h_m,
                                 double floe_thickness_m, double concentration);

/// Dominant frequency of a sampled signal from its mean-crossings (with hysteresis);
/// nullopt when fewer than two full oscillations are seen.
std::optional<double> crossing_frequency_hz(const std::vector<double>& t_s,
                                            const std::vector<double>& value);

}  // namespace wavetank::video
