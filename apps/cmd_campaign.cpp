// wavetank campaign [DIR]: every run through waves, thickness and twin, compared with eq 16.

#include <cstdio>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/output.hpp"
#include "report/campaign.hpp"
#include "video_plugin.hpp"

namespace wavetank::app {

void register_campaign(CLI::App& app, AppState& state) {
  auto* sub = app.add_subcommand("campaign",
                                 "the main job: every run in DIR through waves, video and twin, "
                                 "compared with the theory, in one report");
  auto options = std::make_shared<report::CampaignOptions>();
  auto common = std::make_shared<CommonOptions>();
  auto& o = *options;
  sub->add_option("DIR", o.input_dir, "directory of runs (each with a run.yaml)")
      ->capture_default_str();
  sub->add_option("--out", o.out_dir, "output directory")->capture_default_str();
  sub->add_option("--fidelity", o.fidelity, "twin fidelity: low | default | full")
      ->check(CLI::IsMember({"low", "default", "full"}))
      ->capture_default_str();
  sub->add_flag("!--no-waves", o.run_waves, "skip the transducer stage");
  sub->add_flag("!--no-video", o.run_video, "skip the video stage");
  sub->add_flag("!--no-twin", o.run_twin, "skip the twin");
  sub->add_flag("!--no-cache", o.use_cache, "recompute every stage (ignore OUT/cache)");
  sub->add_option("--field", o.field_table,
                  "field-scale results table (e.g. from `wavetank sweep`) to fit by group "
                  "(default: DIR/field_reduced/results.csv when it exists)");
  sub->add_option("--field-label", o.field_label,
                  "how the report names the field data (default: 'reduced field preset' for a "
                  "table in a field_reduced directory, else 'field table')");
  sub->add_option("--studies", o.studies_dir,
                  "directory of `wavetank study` PNGs to include (default DIR/studies)");
  sub->add_option("--runs", o.only_runs, "only these run ids")->delimiter(',');
  sub->add_option("--twin-seeds", o.twin_seeds,
                  "twin runs per run at supply.seed + 0..N-1 (N > 1: twin.ensemble, the "
                  "analysis on the ensemble mean; 1..100)")
      ->capture_default_str();
  add_common_options(*sub, *common);
  sub->callback([options, common, &state] {
    apply_threads(*common);
    options->threads = common->threads;
    options->verbosity = common->verbosity();
    // Loads the video plugin only if a run has a video to measure.
    options->measure_thickness = [](const RunSpec& run) {
      return video_plugin().measure_run(run, video::ThicknessOptions{});
    };
    auto outcome = report::run_campaign(*options);
    nlohmann::json summary = {
        {"out_dir", options->out_dir},         {"runs", outcome.results["runs"].size()},
        {"broken_runs", outcome.broken_runs},  {"report", options->out_dir + "/report.html"},
        {"wall_s", outcome.results["wall_s"]}, {"warnings", outcome.results["warnings"]},
    };
    const auto& lab = outcome.results["analysis"]["regressions"]["lab"];
    if (lab.contains("slope")) {
      summary["lab_slope"] = lab["slope"];
      summary["lab_slope_ci95"] = lab["slope_ci95"];
      summary["lab_kc_over_kr"] = lab["kc_over_kr"];
    }
    for (const auto& b : outcome.results["broken_runs"]) {
      summary["warnings"].push_back("broken run " + b["id"].get<std::string>() + ": " +
                                    b["error"].get<std::string>());
    }
    // --json gets the whole results.json; the terminal gets the short summary.
    if (!common->json_path.empty()) write_json_atomic(common->json_path, outcome.results);
    if (!common->quiet) std::fputs(summary_table(summary).c_str(), stdout);
    if (outcome.broken_runs > 0) state.exit_code = kExitBadInput;
  });
}

}  // namespace wavetank::app
