#pragma once
// Steps 6 and 8 of `wavetank waves`: a pressure record turned into surface elevation through
// the linear transfer function, and the wave statistics of that surface.

#include <complex>
#include <span>
#include <vector>

namespace wavetank::transducers {

/// High-frequency policy of the pressure -> surface transfer: bins whose response factor is
/// below `response_floor` or whose frequency is above `max_frequency_hz` are set to zero
/// (they would amplify noise by more than 1 / response_floor).
struct CutoffPolicy {
  double response_floor = 0.1;
  double max_frequency_hz = 0.0;  // 0: no frequency limit but the response floor
};

struct Reconstruction {
  std::vector<double> elevation_m;
  /// The one-sided FFT bins of elevation_m (FFTW's unnormalised convention), as filtered: for
  /// wave_statistics without a second transform.
  std::vector<std::complex<double>> spectrum;
  double cutoff_hz = 0.0;  // the highest frequency kept
};

/// Surface elevation from a zero-mean pressure-head record (metres of water) at
/// `sensor_depth_m` below calm water in water of `water_depth_m`: eta(f) = p(f) / R(k(f)),
/// bin by bin on the FFT grid (Hermitian: one-sided bins, c2r inverse), k(f) from the
/// finite-depth dispersion relation.
Reconstruction pressure_to_elevation(std::span<const double> head_m, double dt_s,
                                     double water_depth_m, double sensor_depth_m,
                                     const CutoffPolicy& policy);

/// The forward model of pressure_to_elevation: pressure head from surface elevation (no cutoff).
std::vector<double> elevation_to_pressure(std::span<const double> elevation_m, double dt_s,
                                          double water_depth_m, double sensor_depth_m);

struct WaveStatistics {
  int waves = 0;  // zero up-crossing waves
  double h_mean_m = 0.0;
  double h_rms_m = 0.0;
  double h_one_third_m = 0.0;  // mean of the highest third
  double h_max_m = 0.0;
  double t_z_s = 0.0;   // mean zero up-crossing period
  double hm0_m = 0.0;   // 4 sqrt(m0)
  double tp_s = 0.0;    // 1 / peak frequency
  double tm01_s = 0.0;  // m0 / m1
  double tm02_s = 0.0;  // sqrt(m0 / m2)
};

/// Zero up-crossing statistics (crossings located by linear interpolation) and spectral
/// moments of the periodogram up to `max_frequency_hz` (0: Nyquist).
WaveStatistics wave_statistics(std::span<const double> elevation_m, double dt_s,
                               double max_frequency_hz);

/// The same from the record and its one-sided FFT bins (n/2 + 1 of them, unnormalised, e.g.
/// Reconstruction::spectrum), which spares the transform.
WaveStatistics wave_statistics(std::span<const double> elevation_m,
                               const std::vector<std::complex<double>>& spectrum, double dt_s,
                               double max_frequency_hz);

}  // namespace wavetank::transducers
