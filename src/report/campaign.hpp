#pragma once
// `wavetank campaign`: every run in a directory through waves, thickness and twin, compared
// with the theory, written as report.md, report.html, results.json, results.csv, figures/.

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

#include "core/progress.hpp"
#include "core/run_file.hpp"

namespace wavetank::report {

struct CampaignOptions {
  std::string input_dir = "sample_data";
  std::string out_dir = "results";
  std::string fidelity = "default";  // low | default | full (the twin's setting)
  bool run_waves = true;
  bool run_video = true;
  bool run_twin = true;
  bool use_cache = true;
  // A fit table (e.g. from `wavetank sweep`) for the field regression; empty: the shipped
  // table DIR/field_reduced/results.csv when it exists (kDefaultFieldTable), else none.
  std::string field_table;
  // How the report names the field data; empty: "reduced field preset" for a table in a
  // directory named field_reduced, else "field table".
  std::string field_label;
  std::string studies_dir;  // PNG/CSV outputs of `wavetank study` to include; default DIR/studies
  std::vector<std::string> only_runs;  // run ids to process; empty: all
  // Twin simulations per run (`--twin-seeds`): supply.seed = the scene's seed + k, k = 0..N-1.
  // The run's `twin` object is the first seed's; N > 1 adds `twin.ensemble` (docs/campaign.md).
  int twin_seeds = 1;
  int threads = 0;
  Verbosity verbosity = Verbosity::kNormal;
  // The video stage's measurement (`wavetank thickness RUN` with default options). Given by
  // the caller: the video part is a plugin the executable loads on first need, and report
  // does not link it (apps/video_plugin.hpp). Needed when run_video and a run has a video.
  std::function<nlohmann::json(const RunSpec& run)> measure_thickness;
};

struct CampaignOutcome {
  nlohmann::json results;  // what results.json holds
  std::size_t broken_runs = 0;
};

/// Runs the campaign and writes every output atomically. A broken run is reported and the
/// others still processed; throws InputError only when nothing can be done (no runs found,
/// output directory unwritable).
CampaignOutcome run_campaign(const CampaignOptions& options);

/// The largest --twin-seeds: each seed is a full twin run, so more is a typing error.
inline constexpr int kMaxTwinSeeds = 100;

/// The seed ensemble of one run's twin from the per-seed `wavetank twin` JSON (first the
/// scene's own seed): seeds, per_seed {seed, equilibrium_thickness_m, equilibrium_reached},
/// mean_m, sd_m, standard_error_m (over the seeds whose h_eq is usable, finite and > 0; the
/// sample sd (n - 1) and sd / sqrt(n) of twin::summarize_ensemble; null where undefined: no
/// usable seed, or only one), usable_seeds, plateau_count.
nlohmann::json twin_ensemble_json(const std::vector<unsigned>& seeds,
                                  const std::vector<nlohmann::json>& results);

/// The shipped field results table below a campaign DIR (the reduced field preset's sweep).
inline constexpr const char* kDefaultFieldTable = "field_reduced/results.csv";

struct FieldTableChoice {
  std::string path;    // empty: no field table
  std::string source;  // "option" (--field) | "default" (DIR/kDefaultFieldTable) | "none"
  std::string label;   // how the report names the data
};
/// Which field table the campaign fits: --field, else DIR/kDefaultFieldTable if it exists.
FieldTableChoice choose_field_table(const CampaignOptions& options);

/// Directories below `dir` holding a run.yaml, sorted by run id (natural order: run2 < run10).
std::vector<std::string> find_run_dirs(const std::string& dir);

}  // namespace wavetank::report
