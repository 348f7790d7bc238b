#include "transducers/study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/error.hpp"
#include "core/gnuplot.hpp"
#include "core/output.hpp"
#include "core/run_file.hpp"
#include "transducers/pipeline.hpp"
#include "transducers/records.hpp"
#include "transducers/spectral.hpp"
#include "transducers/synth.hpp"
#include "waves/dispersion.hpp"

namespace wavetank::transducers {
namespace {

namespace fs = std::filesystem;
using waves::kPi;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The usual quick script: FFT of one whole channel, the peak bin's frequency, its amplitude
// 2|X|/N divided by the response factor, k from dispersion. No window, no refinement, no
// reflection split.
std::pair<double, double> fft_peak_bin(const RunSpec& run) {
  Records rec = load_records(run, 0.1);
  const auto& x = rec.head_m[0];
  RealFft fft(x.size());
  auto bins = fft.forward(x.data());
  std::size_t peak = 1;
  for (std::size_t m = 2; m < bins.size(); ++m) {
    if (std::abs(bins[m]) > std::abs(bins[peak])) peak = m;
  }
  const double f = bin_frequency_hz(peak, x.size(), rec.dt_s);
  const double k = waves::wave_number(2 * kPi * f, run.water_depth_m);
  const double r = waves::pressure_response(k, run.water_depth_m, run.transducers->depth_m[0]);
  return {k, 2.0 * std::abs(bins[peak]) / double(x.size()) / r};
}

}  // namespace

std::vector<StudyRow> run_wave_study(const StudyOptions& o) {
  if (o.trials < 1) throw InputError("", "--trials", "expected at least 1");
  if (o.record_s.empty()) throw InputError("", "--record-s", "expected at least one length");
  for (double r : o.record_s) {
    if (!(r >= 30.0 && r <= 7200.0))
      throw InputError("", "--record-s", "lengths must be in [30, 7200] s");
  }
  if (!(o.noise_m >= 0.0)) throw InputError("", "--noise-m", "expected >= 0");
  ensure_directory(o.out_dir);
  const fs::path scratch = fs::path(o.out_dir) / "study_waves_runs";
  const std::vector<std::string> methods = {"pipeline_array", "pipeline_dispersion",
                                            "fft_peak_bin"};
  std::vector<StudyRow> rows;
  for (const auto& method : methods) {
    for (double length : o.record_s) {
      std::vector<double> ek, ea, times;
      for (int trial = 0; trial < o.trials; ++trial) {
        SynthOptions s;
        apply_table1_run(5, s);
        s.units = "metre";  // no calibration file needed; parsing is the same
        s.quantum = 0.0;
        s.noise_m = o.noise_m;
        s.duration_s = length;
        s.ramp_s = std::min(10.0, 0.1 * length);
        s.seed = std::uint64_t(1000 + trial);
        s.out_dir = (scratch / ("r" + std::to_string(trial))).string();
        const auto truth = write_synthetic_run(s);
        const RunSpec run = read_run(s.out_dir);
        double k = 0.0, a = 0.0;
        const auto start = std::chrono::steady_clock::now();
        if (method == "fft_peak_bin") {
          std::tie(k, a) = fft_peak_bin(run);
        } else {
          WavesOptions w;
          w.fit_array_k = method == "pipeline_array";
          const auto result = analyze_run(run, w);
          k = result["wave_number_rad_per_m"];
          a = result["amplitude_m"];
        }
        times.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        ek.push_back(std::abs(k / truth["wave_number_rad_per_m"].get<double>() - 1.0));
        ea.push_back(std::abs(a / truth["amplitude_m"].get<double>() - 1.0));
      }
      rows.push_back({method, length, o.trials, median(ek), median(ea), median(times)});
    }
  }
  std::error_code ec;
  fs::remove_all(scratch, ec);
  std::ostringstream csv;
  csv.precision(6);
  csv << "method,record_s,trials,median_k_error,median_a_error,median_time_s\n";
  for (const auto& r : rows) {
    csv << r.method << ',' << r.record_s << ',' << r.trials << ',' << r.median_k_error << ','
        << r.median_a_error << ',' << r.median_time_s << '\n';
  }
  write_text_atomic((fs::path(o.out_dir) / "study_waves.csv").string(), csv.str());
  if (gnuplot_available()) {
    std::vector<PlotFile> files;
    std::ostringstream gp;
    gp << "set multiplot layout 1,2\nset logscale xy\nset key bottom left\nset grid\n"
       << "set xlabel 'median analysis time (s)'\n";
    for (const char* what : {"k", "A"}) {
      const bool is_k = what[0] == 'k';
      gp << "set title 'relative error in " << what << " (labels: record length in s)'\n"
         << "set ylabel 'median |error| / truth'\nplot ";
      for (std::size_t m = 0; m < methods.size(); ++m) {
        std::ostringstream data;
        data.precision(6);
        for (const auto& r : rows) {
          if (r.method != methods[m]) continue;
          // Errors below 1e-9 are drawn at 1e-9 so the log axis can show them.
          data << r.median_time_s << ' '
               << std::max(1e-9, is_k ? r.median_k_error : r.median_a_error) << ' ' << r.record_s
               << '\n';
        }
        const std::string name = methods[m] + "_" + what + ".dat";
        files.push_back({name, data.str()});
        gp << (m ? ", " : "") << "'" << name << "' using 1:2 with linespoints title '" << methods[m]
           << "' noenhanced, '' using 1:2:(sprintf('%g', $3)) with labels offset 0,0.8 notitle";
      }
      gp << "\n";
    }
    gp << "unset multiplot\n";
    render_png(gp.str(), files, (fs::path(o.out_dir) / "study_waves.png").string(), {1200, 520});
  }
  return rows;
}

}  // namespace wavetank::transducers
