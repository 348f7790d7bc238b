// wavetank study waves --out DIR: error in k and A against run time for the methods and
// record lengths offered (CSV + PNG).

#include <memory>

#include "commands.hpp"
#include "transducers/study.hpp"

namespace wavetank::app {

void register_study_waves(CLI::App& study, AppState& /*state*/) {
  auto* sub =
      study.add_subcommand("waves", "error in k and A against run time (methods x record lengths)");
  auto o = std::make_shared<transducers::StudyOptions>();
  auto common = std::make_shared<CommonOptions>();
  add_common_options(*sub, *common);
  sub->add_option("--out", o->out_dir, "directory for study_waves.csv and study_waves.png")
      ->required();
  sub->add_option("--record-s", o->record_s, "record lengths (s)")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--trials", o->trials, "noise seeds per case")->capture_default_str();
  sub->add_option("--noise-m", o->noise_m, "sensor noise (m of water)")->capture_default_str();
  sub->callback([o, common] {
    apply_threads(*common);
    const auto rows = transducers::run_wave_study(*o);
    nlohmann::json out;
    out["csv"] = o->out_dir + "/study_waves.csv";
    out["rows"] = nlohmann::json::array();
    for (const auto& r : rows) {
      out["rows"].push_back({{"method", r.method},
                             {"record_s", r.record_s},
                             {"median_k_error", r.median_k_error},
                             {"median_a_error", r.median_a_error},
                             {"median_time_s", r.median_time_s}});
    }
    emit_result(*common, out);
  });
}

}  // namespace wavetank::app
