// wavetank fit TABLE.csv: the paper's regression of log10(h') on log10(S D').

#include <algorithm>

#include "commands.hpp"
#include "theory/fit_table.hpp"

namespace wavetank::app {

void register_fit(CLI::App& app, AppState& /*state*/) {
  auto* sub = app.add_subcommand("fit", "regression of log10(h') on log10(S D') as in the paper");
  auto path = std::make_shared<std::string>();
  auto common = std::make_shared<CommonOptions>();
  sub->add_option("TABLE", *path,
                  "CSV: amplitude_m|wave_height_m, wavelength_m|wave_number_rad_per_m, "
                  "floe_diameter_m, thickness_m[, group]")
      ->required();
  add_common_options(*sub, *common);
  sub->callback([path, common] {
    apply_threads(*common);
    // The CSV parse on --threads too (0: the parse's default).
    const auto csv_threads = static_cast<std::size_t>(std::max(0, common->threads));
    emit_result(*common, theory::fit_table_json(theory::read_fit_table(*path, csv_threads)));
  });
}

}  // namespace wavetank::app
