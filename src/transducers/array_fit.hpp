#pragma once
// Step 7 of `wavetank waves`: incident and reflected waves from the complex amplitudes of an
// array of sensors at any positions and depths (Zelt & Skjelbreia 1992 weighted least squares;
// Mansard & Funke 1980 is its 3-sensor case, Goda & Suzuki 1976 its 2-sensor case), and the
// wave number that fits the array best.

#include <complex>
#include <optional>
#include <vector>

namespace wavetank::transducers {

/// One sensor's complex amplitude at f0 (convention of spectral.hpp) and where it sits.
struct ArrayChannel {
  double x_m = 0.0;
  double depth_m = 0.0;            // below calm water (0: at the surface)
  std::complex<double> amplitude;  // measured (pressure head or elevation, metres)
  double variance = 0.0;           // var(Re) + var(Im) of `amplitude`
};

struct ArraySetup {
  std::vector<ArrayChannel> channels;
  double water_depth_m = 0.0;
  bool pressure = true;  // false: wave staffs (response 1)
};

/// Surface response of a channel for wave number k: cosh(k(h - z))/cosh(kh) or 1.
double channel_response(const ArraySetup& setup, std::size_t channel, double k_rad_per_m);

struct SeparationFit {
  double k_rad_per_m = 0.0;
  std::complex<double> incident;   // surface amplitude at x = x_ref, wave towards +x
  std::complex<double> reflected;  // surface amplitude at x = x_ref, wave towards -x
  double x_ref_m = 0.0;            // the array centre
  double chi2 = 0.0;               // sum of |misfit|^2 / variance
  double condition = 0.0;          // condition number of the 2x2 normal matrix
  double incident_sd_m = 0.0;      // 1-sigma of |incident| at fixed k
  double reflected_sd_m = 0.0;
};

/// Weighted least-squares incident/reflected fit at a fixed wave number (>= 2 channels).
SeparationFit separate(const ArraySetup& setup, double k_rad_per_m);

struct ArrayFit {
  SeparationFit best;           // at k_array
  double k_sd_rad_per_m = 0.0;  // 1-sigma of k_array (curvature of chi2, scaled by
                                // the reduced chi2 when it exceeds 1)
  double amplitude_sd_m = 0.0;  // 1-sigma of |incident| including the k uncertainty
  double reduced_chi2 = 0.0;
  int dof = 0;
  std::vector<double> scan_k;  // the coarse scan of chi2(k)
  std::vector<double> scan_chi2;
};

/// k_array: chi2(k) scanned over k_start (1 +- search) on a grid finer than the array's
/// resolution 2 pi / span, then minimised by GSL Brent around the best grid point. Needs
/// >= 3 channels (with 2 the fit is exact at every k).
ArrayFit fit_wave_number(const ArraySetup& setup, double k_start_rad_per_m, double search);

}  // namespace wavetank::transducers
