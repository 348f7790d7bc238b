#pragma once
// Synthetic transducer runs with known truth (`wavetank synth waves`): an incident linear
// wave plus a reflected one and a free second harmonic, ramped up and down, seen by pressure
// sensors (or wave staffs) with noise, drift and ADC quantisation, in volt, pascal or metre.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace wavetank::transducers {

/// Flap wavemaker hinged at the bed (Biesel 1951): wave height over paddle stroke S at the
/// mean water level, H / S = 4 (sinh kh / kh) (kh sinh kh - cosh kh + 1) / (sinh 2kh + 2 kh).
double flap_height_per_stroke(double kh);

/// Paddle strokes (full stroke at the mean water level, m) assumed for Table 1's settings
/// "maximum", "middle", "low"; throws InputError for another name.
double paddle_stroke_m(const std::string& setting);

struct SynthOptions {
  std::string out_dir;
  std::string id = "synthetic";
  double water_depth_m = 0.515;
  double frequency_hz = 0.86;
  std::optional<double> amplitude_m;      // incident surface amplitude; else from the stroke
  std::string paddle_stroke = "maximum";  // setting name or a stroke in metres
  double k_factor = 1.0;                  // truth k = k_factor x dispersion k (tests of k_array)
  std::string kind = "pressure";          // pressure | elevation
  std::string units = "volt";             // volt | pascal | metre
  std::vector<double> x_m;                // empty: 8 sensors from 12 m at 0.20 m
  std::vector<double> depth_m = {0.175};  // one value or one a channel
  double reflection_coefficient = 0.05;
  double reflection_phase_rad = 0.7;
  double incident_phase_rad = 0.3;
  double second_harmonic = 0.0;  // free 2nd-harmonic amplitude / incident amplitude
  double ramp_s = 10.0;          // half-cosine ramp up at the start, down at the end
  bool ramp_down = true;         // false: the wave runs on to the end (a twin's imposed wave)
  double noise_m = 3e-4;         // white noise, metres of water (1-sigma)
  double drift_m_per_s = 0.0;    // linear sensor drift, metres of water per second
  double quantum = 0.0;          // ADC step in output units (0: none)
  double duration_s = 120.0;
  double sample_rate_hz = 50.0;
  std::uint64_t seed = 1;
  std::string calibration;  // calibration YAML for volts (path as given)
  double water_density_kg_m3 = 1000.0;
  double barrier_x_m = 15.0;
};

/// The tank's sensors as the Table-1 preset models them: PX439 noise (0.3 mm of water), a
/// slow drift, 50 Hz sampling and, when o.units is volt, a 16-bit ADC over +-10 V.
void apply_tank_sensors(SynthOptions& o);

/// Sets Table 1 (PHYSICS.md) values of run 1..8 on `o`: depth, transducer depth, frequency,
/// paddle stroke, an 8-sensor array from x = 12 m, 50 Hz for 120 s, volts, reflection 0.08,
/// noise 0.3 mm, drift, 16-bit quantisation. Throws InputError for another run number.
void apply_table1_run(int run, SynthOptions& o);

/// The truth of a synthetic wave (the "waves" object of truth.json).
nlohmann::json synth_truth(const SynthOptions& o);

/// Writes o.out_dir/{run.yaml, transducers.csv, truth.json}. An existing run.yaml keeps the
/// keys this does not write; an existing truth.json keeps its other top-level keys.
/// Returns the truth.
nlohmann::json write_synthetic_run(const SynthOptions& o);

}  // namespace wavetank::transducers
