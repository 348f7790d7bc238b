// wavetank calibrate transducers STATIC.csv --levels T0:T1=HEAD,... --out FILE.yaml:
// per-channel gain and offset of the pressure transducers from a static calibration.

#include <memory>
#include <string>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/output.hpp"
#include "transducers/static_calibration.hpp"

namespace wavetank::app {
namespace {

struct CalibrateArgs {
  std::string csv;
  std::string levels;
  std::string out;
  double water_density_kg_m3 = 1000.0;
};

}  // namespace

void register_calibrate_transducers(CLI::App& calibrate, AppState& /*state*/) {
  auto* sub =
      calibrate.add_subcommand("transducers", "static calibration -> gain and offset per channel");
  auto a = std::make_shared<CalibrateArgs>();
  auto common = std::make_shared<CommonOptions>();
  add_common_options(*sub, *common);
  sub->add_option("STATIC_CSV", a->csv, "time_s + one column of volts a channel")->required();
  sub->add_option("--levels", a->levels,
                  "holds T0:T1=HEAD_M,... (s, metres of water above the sensors)")
      ->required();
  sub->add_option("--out", a->out, "calibration YAML to write (e.g. calib/transducers.yaml)");
  sub->add_option("--water-density-kg-m3", a->water_density_kg_m3, "water density")
      ->capture_default_str();
  sub->callback([a, common] {
    apply_threads(*common);
    if (!(a->water_density_kg_m3 >= 500.0 && a->water_density_kg_m3 <= 2000.0)) {
      throw InputError("", "--water-density-kg-m3", "expected 500..2000");
    }
    const auto levels = transducers::parse_levels(a->levels);
    const auto fit = transducers::calibrate_static(a->csv, levels, a->water_density_kg_m3);
    nlohmann::json out;
    out["levels"] = levels.size();
    out["channels"] = nlohmann::json::array();
    for (const auto& f : fit.channels) {
      out["channels"].push_back({{"name", f.name},
                                 {"gain_pa_per_volt", f.gain_pa_per_volt},
                                 {"gain_sd_pa_per_volt", f.gain_sd_pa_per_volt},
                                 {"offset_volt", f.offset_volt},
                                 {"linearity_residual_pa", f.linearity_residual_pa},
                                 {"linearity_percent_span", f.linearity_percent_span},
                                 {"mean_volt", f.mean_volt},
                                 {"bad", f.bad}});
    }
    out["warnings"] = fit.warnings;
    if (!a->out.empty()) {
      write_text_atomic(a->out, transducers::calibration_yaml(fit, a->csv));
      out["calibration_file"] = a->out;
    }
    emit_result(*common, out);
  });
}

}  // namespace wavetank::app
