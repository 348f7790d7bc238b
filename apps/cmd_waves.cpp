// wavetank waves RUN_DIR: the transducer array -> frequency, wave number, incident and
// reflected amplitude (docs/waves.md). Thin: parse, call transducers::analyze_run, emit.

#include <cmath>
#include <memory>
#include <string>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/run_file.hpp"
#include "transducers/pipeline.hpp"

namespace wavetank::app {
namespace {

struct WavesArgs {
  std::string run_dir;
  std::string window;  // "t0:t1"
  transducers::WavesOptions options;
};

std::pair<double, double> parse_window(const std::string& text) {
  const auto colon = text.find(':');
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no colon");
    std::size_t used0 = 0, used1 = 0;
    const std::string a = text.substr(0, colon), b = text.substr(colon + 1);
    const double t0 = std::stod(a, &used0), t1 = std::stod(b, &used1);
    if (used0 != a.size() || used1 != b.size() || !(t1 > t0) || !std::isfinite(t0) ||
        !std::isfinite(t1)) {
      throw std::invalid_argument("order");
    }
    return {t0, t1};
  } catch (const std::exception&) {
    throw InputError("", "--window", "expected T0:T1 in seconds with T1 > T0, got '" + text + "'");
  }
}

}  // namespace

void register_waves(CLI::App& app, AppState& /*state*/) {
  auto* sub =
      app.add_subcommand("waves", "transducer array -> frequency, k, incident/reflected wave");
  auto args = std::make_shared<WavesArgs>();
  auto common = std::make_shared<CommonOptions>();
  add_common_options(*sub, *common);
  auto& o = args->options;
  sub->add_option("RUN_DIR", args->run_dir, "run directory (or its run.yaml)")->required();
  sub->add_option("--window", args->window,
                  "analysis window T0:T1 (s), overrides the steady window");
  sub->add_option("--plot", o.plot_path, "write a PNG of the records, the window and the spectrum");
  sub->add_option("--harmonics", o.harmonics, "harmonics fitted (f0, 2 f0, ...)")
      ->capture_default_str();
  sub->add_option("--steady-tolerance", o.steady_tolerance,
                  "envelope tolerance of the steady window")
      ->capture_default_str();
  sub->add_option("--min-steady-periods", o.min_steady_periods, "shortest steady window (periods)")
      ->capture_default_str();
  sub->add_option("--k-search", o.k_search, "k_array search range, fraction of the dispersion k")
      ->capture_default_str();
  sub->add_option("--response-floor", o.response_floor, "smallest pressure response inverted")
      ->capture_default_str();
  sub->add_option("--cutoff-harmonics", o.cutoff_harmonics, "statistics cutoff as a multiple of f0")
      ->capture_default_str();
  sub->add_option("--max-gap-s", o.max_gap_s, "longest NaN gap interpolated (s)")
      ->capture_default_str();
  sub->callback([args, common] {
    apply_threads(*common);
    auto& o = args->options;
    if (!args->window.empty()) o.window_s = parse_window(args->window);
    if (!(o.steady_tolerance > 0.0 && o.steady_tolerance < 1.0)) {
      throw InputError("", "--steady-tolerance", "expected a value in (0, 1)");
    }
    if (!(o.k_search > 0.0 && o.k_search < 0.9))
      throw InputError("", "--k-search", "expected (0, 0.9)");
    if (!(o.response_floor > 0.0 && o.response_floor <= 1.0)) {
      throw InputError("", "--response-floor", "expected (0, 1]");
    }
    if (!(o.cutoff_harmonics >= 1.0)) throw InputError("", "--cutoff-harmonics", "expected >= 1");
    if (!(o.max_gap_s >= 0.0)) throw InputError("", "--max-gap-s", "expected >= 0");
    if (o.min_steady_periods < 2) throw InputError("", "--min-steady-periods", "expected >= 2");
    const RunSpec run = read_run(args->run_dir);
    emit_result(*common, transducers::analyze_run(run, o));
  });
}

}  // namespace wavetank::app
