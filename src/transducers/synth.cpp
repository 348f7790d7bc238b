#include "transducers/synth.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/output.hpp"
#include "transducers/records.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::transducers {
namespace {

using waves::kGravity_m_per_s2;
using waves::kPi;
namespace fs = std::filesystem;

// Table 1 strokes: the paper gives only "maximum / middle / low"; these strokes (full stroke
// at the mean water level) give tank waves of 2.5-6 cm height, typical of the Clarkson flume.
constexpr double kStrokeMaximumM = 0.060;
constexpr double kStrokeMiddleM = 0.040;
constexpr double kStrokeLowM = 0.025;
// Table-1 preset: beach + barrier reflection, sensor noise (PX439 about 3 Pa RMS),
// drift, and a 16-bit ADC over +-10 V.
constexpr double kTable1Reflection = 0.08;
constexpr double kTable1ReflectionPhase = 1.1;
constexpr double kTable1NoiseM = 3e-4;
constexpr double kTable1DriftMPerS = 2e-6;
constexpr double kTable1QuantumV = 20.0 / 65536.0;
constexpr double kTable1SampleRateHz = 50.0;
constexpr double kTable1SecondHarmonic = 0.02;
// Beyond this kh the flap transfer function uses its exponential asymptote.
constexpr double kFlapAsymptoticKh = 20.0;
// Significant digits in the CSV: enough that rounding stays far below the noise.
constexpr int kCsvDigits = 9;

double ramp(double t, const SynthOptions& o) {
  if (o.ramp_s <= 0.0) return 1.0;
  const double up = std::clamp(t / o.ramp_s, 0.0, 1.0);
  const double down = o.ramp_down ? std::clamp((o.duration_s - t) / o.ramp_s, 0.0, 1.0) : 1.0;
  return 0.25 * (1.0 - std::cos(kPi * up)) * (1.0 - std::cos(kPi * down));
}

std::vector<double> positions(const SynthOptions& o) {
  if (!o.x_m.empty()) return o.x_m;
  std::vector<double> x;
  for (int i = 0; i < 8; ++i) x.push_back(12.0 + 0.2 * i);
  return x;
}

std::vector<double> depths(const SynthOptions& o, std::size_t n) {
  if (o.kind == "elevation") return std::vector<double>(n, 0.0);
  if (o.depth_m.size() == 1) return std::vector<double>(n, o.depth_m[0]);
  if (o.depth_m.size() != n) {
    throw InputError("", "--depth-m",
                     std::to_string(o.depth_m.size()) + " depths for " + std::to_string(n) +
                         " channels: give one value or one a channel");
  }
  return o.depth_m;
}

double incident_amplitude(const SynthOptions& o, double k) {
  if (o.amplitude_m) return *o.amplitude_m;
  double stroke = 0.0;
  const char* b = o.paddle_stroke.data();
  const char* e = b + o.paddle_stroke.size();
  auto [p, ec] = std::from_chars(b, e, stroke);
  if (ec != std::errc() || p != e) stroke = paddle_stroke_m(o.paddle_stroke);
  return 0.5 * stroke * flap_height_per_stroke(k * o.water_depth_m);
}

// Shortest decimal that reads back to the same double, as a YAML scalar (yaml-cpp would
// write 17 digits: 0.51500000000000001).
YAML::Node yaml_number(double v) {
  char buf[32];
  auto* end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return YAML::Node(std::string(buf, end));
}

YAML::Node yaml_numbers(const std::vector<double>& values) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (double v : values) list.push_back(yaml_number(v));
  list.SetStyle(YAML::EmitterStyle::Flow);
  return list;
}

std::string relative_path(const std::string& target, const std::string& from_dir) {
  std::error_code ec;
  const fs::path rel = fs::relative(fs::absolute(target), fs::absolute(from_dir), ec);
  return ec || rel.empty() ? fs::absolute(target).string() : rel.string();
}

void validate(const SynthOptions& o) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0 && std::isfinite(v)))
      throw InputError("", name, "expected a positive finite value");
  };
  positive(o.water_depth_m, "--water-depth-m");
  positive(o.frequency_hz, "--frequency-hz");
  positive(o.duration_s, "--duration-s");
  positive(o.sample_rate_hz, "--sample-rate-hz");
  positive(o.k_factor, "--k-factor");
  if (o.amplitude_m) positive(*o.amplitude_m, "--amplitude-m");
  if (!(o.frequency_hz < 0.5 * o.sample_rate_hz))
    throw InputError("", "--frequency-hz", "must be below Nyquist");
  if (!(o.reflection_coefficient >= 0.0 && o.reflection_coefficient <= 1.0)) {
    throw InputError("", "--reflection", "expected a coefficient in [0, 1]");
  }
  if (!(o.noise_m >= 0.0) || !(o.quantum >= 0.0) || !(o.second_harmonic >= 0.0) ||
      !(o.ramp_s >= 0.0)) {
    throw InputError("", "--noise-m/--quantum/--second-harmonic/--ramp-s",
                     "expected non-negative values");
  }
  if (o.kind != "pressure" && o.kind != "elevation")
    throw InputError("", "--kind", "expected pressure or elevation");
  if (o.units != "volt" && o.units != "pascal" && o.units != "metre") {
    throw InputError("", "--units", "expected volt, pascal or metre");
  }
  if (o.kind == "elevation" && o.units != "metre")
    throw InputError("", "--units", "wave staffs record metre");
  if (o.units == "volt" && o.calibration.empty())
    throw InputError("", "--calibration", "needed for volts");
  if (o.out_dir.empty()) throw InputError("", "--out", "expected an output directory");
  if (o.duration_s * o.sample_rate_hz > 1e8)
    throw InputError("", "--duration-s", "more than 1e8 samples");
}

}  // namespace

double flap_height_per_stroke(double kh) {
  // Deep water: sinh kh ~ cosh kh ~ e^kh / 2 gives 2 (kh - 1) / kh to a relative 1/sinh(kh)
  // (< 1e-8 beyond kh = 20), and avoids sinh(2 kh) overflowing.
  if (kh > kFlapAsymptoticKh) return 2.0 * (kh - 1.0) / kh;
  return 4.0 * (std::sinh(kh) / kh) * (kh * std::sinh(kh) - std::cosh(kh) + 1.0) /
         (std::sinh(2.0 * kh) + 2.0 * kh);
}

double paddle_stroke_m(const std::string& setting) {
  if (setting == "maximum") return kStrokeMaximumM;
  if (setting == "middle") return kStrokeMiddleM;
  if (setting == "low") return kStrokeLowM;
  throw InputError("", "paddle_stroke",
                   "'" + setting + "' is not maximum, middle, low or a stroke in metres");
}

void apply_tank_sensors(SynthOptions& o) {
  o.noise_m = kTable1NoiseM;
  o.drift_m_per_s = kTable1DriftMPerS;
  o.sample_rate_hz = kTable1SampleRateHz;
  o.quantum = o.units == "volt" ? kTable1QuantumV : 0.0;
}

void apply_table1_run(int run, SynthOptions& o) {
  struct Row {
    double depth, sensor, f;
    const char* stroke;
  };
  static constexpr Row kTable1[8] = {
      {0.560, 0.220, 0.86, "maximum"}, {0.515, 0.175, 0.90, "middle"},
      {0.515, 0.175, 0.78, "maximum"}, {0.515, 0.175, 0.82, "maximum"},
      {0.515, 0.175, 0.86, "maximum"}, {0.515, 0.175, 1.02, "middle"},
      {0.515, 0.175, 1.13, "low"},     {0.515, 0.335, 0.90, "middle"}};
  if (run < 1 || run > 8) throw InputError("", "--table1-run", "expected a run number 1..8");
  const Row& r = kTable1[run - 1];
  o.id = "run" + std::to_string(run);
  o.water_depth_m = r.depth;
  o.frequency_hz = r.f;
  o.paddle_stroke = r.stroke;
  o.amplitude_m.reset();
  o.kind = "pressure";
  o.units = "volt";
  o.depth_m = {r.sensor};
  const double k = waves::wave_number(2.0 * kPi * r.f, r.depth);
  const double spacing =
      2.0 * kPi / k >= 2.0 ? 0.25 : 0.20;  // PHYSICS.md: 0.20-0.25 m per frequency
  o.x_m.clear();
  for (int i = 0; i < 8; ++i) o.x_m.push_back(12.0 + spacing * i);
  o.reflection_coefficient = kTable1Reflection;
  o.reflection_phase_rad = kTable1ReflectionPhase;
  o.second_harmonic = kTable1SecondHarmonic;
  apply_tank_sensors(o);
  o.duration_s = 120.0;
  o.ramp_s = 10.0;
  o.seed = std::uint64_t(run);
}

nlohmann::json synth_truth(const SynthOptions& o) {
  validate(o);
  const double omega = 2.0 * kPi * o.frequency_hz;
  const double k = o.k_factor * waves::wave_number(omega, o.water_depth_m);
  const double a = incident_amplitude(o, k);
  nlohmann::json t;
  t["frequency_hz"] = o.frequency_hz;
  t["period_s"] = 1.0 / o.frequency_hz;
  t["wave_number_rad_per_m"] = k;
  t["wave_number_dispersion_rad_per_m"] = waves::wave_number(omega, o.water_depth_m);
  t["wavelength_m"] = 2.0 * kPi / k;
  t["kh"] = k * o.water_depth_m;
  t["water_depth_m"] = o.water_depth_m;
  t["amplitude_m"] = a;
  t["wave_height_m"] = 2.0 * a;
  t["reflected_amplitude_m"] = a * o.reflection_coefficient;
  t["reflection_coefficient"] = o.reflection_coefficient;
  t["steepness_ak"] = a * k;
  t["second_harmonic_amplitude_m"] = a * o.second_harmonic;
  t["paddle_stroke"] = o.paddle_stroke;
  if (!o.amplitude_m) {
    double stroke = 0.0;
    auto [p, ec] = std::from_chars(o.paddle_stroke.data(),
                                   o.paddle_stroke.data() + o.paddle_stroke.size(), stroke);
    t["paddle_stroke_m"] =
        (ec == std::errc() && p == o.paddle_stroke.data() + o.paddle_stroke.size())
            ? stroke
            : paddle_stroke_m(o.paddle_stroke);
    t["flap_height_per_stroke"] = flap_height_per_stroke(k * o.water_depth_m);
  }
  t["steady_window_s"] = {o.ramp_s, o.ramp_down ? o.duration_s - o.ramp_s : o.duration_s};
  t["noise_m"] = o.noise_m;
  t["drift_m_per_s"] = o.drift_m_per_s;
  t["quantum"] = o.quantum;
  t["kind"] = o.kind;
  t["units"] = o.units;
  t["seed"] = o.seed;
  return t;
}

nlohmann::json write_synthetic_run(const SynthOptions& o) {
  nlohmann::json truth = synth_truth(o);
  ensure_directory(o.out_dir);
  const std::vector<double> x = positions(o);
  const std::size_t nch = x.size();
  const std::vector<double> z = depths(o, nch);
  for (double d : z) {
    if (!(d >= 0.0 && d < o.water_depth_m))
      throw InputError("", "--depth-m", "sensor depth must be in [0, water depth)");
  }
  std::vector<ChannelCalibration> calibration;
  if (o.units == "volt") {
    calibration = read_calibration(o.calibration);
    if (calibration.size() < nch) {
      throw InputError(o.calibration, "channels",
                       std::to_string(nch) + " channels need as many calibrations");
    }
  }
  const double omega = 2.0 * kPi * o.frequency_hz;
  const double k = truth["wave_number_rad_per_m"];
  const double k2 = waves::wave_number(2.0 * omega, o.water_depth_m);
  const double a = truth["amplitude_m"];
  const double rho_g = o.water_density_kg_m3 * kGravity_m_per_s2;
  std::vector<double> r1(nch, 1.0), r2(nch, 1.0);
  for (std::size_t c = 0; c < nch; ++c) {
    if (o.kind == "pressure") {
      r1[c] = waves::pressure_response(k, o.water_depth_m, z[c]);
      r2[c] = waves::pressure_response(k2, o.water_depth_m, z[c]);
    }
  }
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const std::size_t n = std::size_t(std::floor(o.duration_s * o.sample_rate_hz)) + 1;
  std::string csv =
      "# synthetic transducer record (wavetank synth waves), units " + o.units + "\ntime_s";
  for (std::size_t c = 0; c < nch; ++c) csv += ",ch" + std::to_string(c + 1);
  csv += "\n";
  csv.reserve(csv.size() + n * (nch + 1) * 14);
  char buf[64];
  for (std::size_t i = 0; i < n; ++i) {
    const double t = double(i) / o.sample_rate_hz;
    auto* end = std::to_chars(buf, buf + sizeof buf, t, std::chars_format::general, kCsvDigits).ptr;
    csv.append(buf, end);
    const double g = ramp(t, o);
    for (std::size_t c = 0; c < nch; ++c) {
      const double incident = a * std::cos(k * x[c] - omega * t + o.incident_phase_rad);
      const double reflected =
          o.reflection_coefficient * a * std::cos(-k * x[c] - omega * t + o.reflection_phase_rad);
      const double second = o.second_harmonic * a * std::cos(k2 * x[c] - 2.0 * omega * t);
      double head = g * (r1[c] * (incident + reflected) + r2[c] * second) + z[c] +
                    o.drift_m_per_s * t + o.noise_m * noise(rng);
      double value = head;
      if (o.units == "pascal") value = head * rho_g;
      if (o.units == "volt")
        value = head * rho_g / calibration[c].gain_pa_per_volt + calibration[c].offset_volt;
      if (o.quantum > 0.0) value = o.quantum * std::round(value / o.quantum);
      *buf = ',';
      end = std::to_chars(buf + 1, buf + sizeof buf, value, std::chars_format::general, kCsvDigits)
                .ptr;
      csv.append(buf, end);
    }
    csv += '\n';
  }
  const fs::path dir(o.out_dir);
  write_text_atomic((dir / "transducers.csv").string(), csv);

  // run.yaml: read-modify-write so other writers' keys (video:, ...) survive.
  const fs::path run_path = dir / "run.yaml";
  YAML::Node root =
      fs::exists(run_path) ? YAML::LoadFile(run_path.string()) : YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) root = YAML::Node(YAML::NodeType::Map);
  root["id"] = o.id;
  root["water_depth_m"] = yaml_number(o.water_depth_m);
  YAML::Node wave(YAML::NodeType::Map);
  wave["frequency_hz"] = yaml_number(o.frequency_hz);
  wave["paddle_stroke"] = o.paddle_stroke;
  root["wave"] = wave;
  YAML::Node tr(YAML::NodeType::Map);
  tr["file"] = "transducers.csv";
  tr["kind"] = o.kind;
  tr["units"] = o.units;
  if (o.units == "volt") tr["calibration"] = relative_path(o.calibration, o.out_dir);
  if (o.kind == "pressure") {
    const bool same = std::all_of(z.begin(), z.end(), [&](double v) { return v == z[0]; });
    tr["depth_m"] = same ? yaml_number(z[0]) : yaml_numbers(z);
  }
  tr["x_m"] = yaml_numbers(x);
  root["transducers"] = tr;
  if (o.water_density_kg_m3 != 1000.0)
    root["water_density_kg_m3"] = yaml_number(o.water_density_kg_m3);
  if (!root["floes"]) {
    YAML::Node f(YAML::NodeType::Map);
    f["shape"] = "square";
    f["size_m"] = yaml_number(0.05);  // PHYSICS.md s. 4: 5 cm plastic squares, 6 mm thick
    f["thickness_m"] = yaml_number(0.006);
    f["density_kg_m3"] = yaml_number(900.0);  // not given in the paper: 900 assumed
    f["friction"] = yaml_number(0.0);
    root["floes"] = f;
  }
  if (!root["barrier_x_m"]) root["barrier_x_m"] = yaml_number(o.barrier_x_m);
  YAML::Emitter emitter;
  emitter << root;
  write_text_atomic(run_path.string(),
                    std::string("# written by wavetank synth waves\n") + emitter.c_str() + "\n");

  const fs::path truth_path = dir / "truth.json";
  nlohmann::json all = nlohmann::json::object();
  if (fs::exists(truth_path)) {
    try {
      all = nlohmann::json::parse(read_file_text(truth_path.string()));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(truth_path.string(), "",
                       std::string("existing truth.json is not JSON: ") + e.what());
    }
    if (!all.is_object()) all = nlohmann::json::object();
  }
  all["waves"] = truth;
  write_json_atomic(truth_path.string(), all);
  return truth;
}

}  // namespace wavetank::transducers
