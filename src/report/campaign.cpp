#include "report/campaign.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/output.hpp"
#include "core/run_file.hpp"
#include "report/analysis.hpp"
#include "report/cache.hpp"
#include "report/document.hpp"
#include "report/figures.hpp"
#include "theory/fit_table.hpp"
#include "transducers/pipeline.hpp"
#include "transducers/threads.hpp"
#include "twin/study.hpp"
#include "twin/twin.hpp"

#ifndef WAVETANK_VERSION
#define WAVETANK_VERSION "unknown"
#endif

namespace wavetank::report {
namespace fs = std::filesystem;
namespace {

// Stage names, also the cache file infix.
constexpr const char* kWaves = "waves";
constexpr const char* kThickness = "thickness";
constexpr const char* kTwin = "twin";

bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
        std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t ei = i, ej = j;
      while (ei < a.size() && std::isdigit(static_cast<unsigned char>(a[ei]))) ++ei;
      while (ej < b.size() && std::isdigit(static_cast<unsigned char>(b[ej]))) ++ej;
      const std::string na = a.substr(i, ei - i), nb = b.substr(j, ej - j);
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ei;
      j = ej;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

// The field table's fits (overall and per group) with where it came from and its points
// (x = log10 S D', y = log10 h', group) for the regression figure.
nlohmann::json field_fit_json(const FieldTableChoice& field, std::size_t csv_threads) {
  const theory::FitTable table = theory::read_fit_table(field.path, csv_threads);
  nlohmann::json fit = theory::fit_table_json(table);
  std::vector<double> x, y;
  theory::regression_variables(table.rows, x, y);
  // A `wavetank sweep` table says per case whether the twin reached its plateau.
  CsvOptions csv_options;
  csv_options.text_columns = {"group", "name"};
  csv_options.allow_nan = true;
  csv_options.threads = csv_threads;
  const CsvTable csv = read_csv(field.path, csv_options);
  const bool has_plateau = csv.has("equilibrium_reached") && csv.rows() == x.size();
  nlohmann::json points = nlohmann::json::array();
  int at_plateau = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    nlohmann::json p = {
        {"x", x[i]}, {"y", y[i]}, {"group", table.has_groups ? table.groups[i] : ""}};
    if (csv.has("name")) p["name"] = csv.text_column("name")[i];
    if (has_plateau) {
      const double v = csv.column("equilibrium_reached")[i];
      p["equilibrium_reached"] = std::isfinite(v) ? nlohmann::json(v > 0.5) : nlohmann::json();
      if (v > 0.5) ++at_plateau;
    }
    points.push_back(p);
  }
  fit["points"] = points;
  if (has_plateau) fit["cases_at_plateau"] = at_plateau;
  fit["table"] = field.path;
  fit["source"] = field.source;
  fit["label"] = field.label;
  return fit;
}

twin::Fidelity parse_fidelity(const std::string& f) {
  if (f == "low") return twin::Fidelity::kLow;
  if (f == "full") return twin::Fidelity::kFull;
  if (f == "default") return twin::Fidelity::kDefault;
  throw InputError("", "--fidelity", "'" + f + "' is not one of: low | default | full");
}

// Runs one stage with the cache; a failure is recorded on the run, not thrown.
template <typename Compute>
nlohmann::json run_stage(const StageCache& cache, const char* stage, RunRecord& record,
                         const std::string& key, Compute&& compute, std::size_t& reused) {
  if (auto cached = cache.load(stage, record.id, key)) {
    ++reused;
    return *cached;
  }
  try {
    nlohmann::json result = compute();
    cache.store(stage, record.id, key, result);
    return result;
  } catch (const InputError& e) {
    record.errors.push_back(std::string(stage) + ": bad input: " + e.what());
  } catch (const NumericalError& e) {
    record.errors.push_back(std::string(stage) + ": numerical failure: " + e.what());
  } catch (const std::exception& e) {
    record.errors.push_back(std::string(stage) + ": internal error: " + e.what());
  }
  return nullptr;
}

std::string figure_name(const std::string& id) {
  std::string s = id;
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  }
  return s;
}

// An ensemble whose usable seeds all gave the same h_eq has no spread to show: the tank scene
// did not depend on supply.seed (a closed cover at C = 1 leaves the in-plane jitter no room;
// the presets low and default seed it by the pose perturbation since session 10, a scene
// without supply.heave_jitter_m / tilt_jitter_deg does not: docs/campaign.md).
void warn_if_seed_inert(const RunRecord& record, const std::string& fidelity,
                        nlohmann::json& warnings) {
  if (!record.twin.is_object() || !record.twin.contains("ensemble")) return;
  const nlohmann::json& e = record.twin["ensemble"];
  if (ensemble_without_spread(e)) {
    warnings.push_back(record.id + ": the twin's " + std::to_string(e.value("seeds", 0)) +
                       " seeds gave the same h_eq: the tank scene at fidelity " + fidelity +
                       " does not depend on supply.seed, the ensemble has no spread");
  }
}

}  // namespace

nlohmann::json twin_ensemble_json(const std::vector<unsigned>& seeds,
                                  const std::vector<nlohmann::json>& results) {
  nlohmann::json per_seed = nlohmann::json::array();
  std::vector<double> usable_h;
  int plateaus = 0;
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    const nlohmann::json& r = results.at(i);
    const double h = number_or_nan(r, "equilibrium_thickness_m");
    const bool plateau = r.value("equilibrium_reached", false);
    per_seed.push_back(
        {{"seed", seeds[i]},
         {"equilibrium_thickness_m", r.value("equilibrium_thickness_m", nlohmann::json())},
         {"equilibrium_reached", plateau}});
    if (std::isfinite(h) && h > 0.0) usable_h.push_back(h);
    if (plateau) ++plateaus;
  }
  // twin::summarize_ensemble's rules (study twin): sd and standard error NaN (null) for one
  // usable seed; here also the mean null when no seed is usable.
  const double nan = std::nan("");
  twin::EnsembleSummary e;
  e.mean_m = e.sd_m = e.standard_error_m = nan;
  if (!usable_h.empty()) e = twin::summarize_ensemble(usable_h);
  return {
      {"seeds", seeds.size()},    {"per_seed", per_seed}, {"usable_seeds", usable_h.size()},
      {"mean_m", e.mean_m},       {"sd_m", e.sd_m},       {"standard_error_m", e.standard_error_m},
      {"plateau_count", plateaus}};
}

FieldTableChoice choose_field_table(const CampaignOptions& o) {
  FieldTableChoice c;
  if (!o.field_table.empty()) {
    c.path = o.field_table;
    c.source = "option";
  } else {
    const fs::path shipped = fs::path(o.input_dir) / kDefaultFieldTable;
    std::error_code ec;
    if (fs::is_regular_file(shipped, ec)) {
      c.path = shipped.string();
      c.source = "default";
    } else {
      c.source = "none";
      return c;
    }
  }
  if (!o.field_label.empty()) {
    c.label = o.field_label;
  } else {
    const std::string dir = fs::path(c.path).parent_path().filename().string();
    c.label = dir == "field_reduced" ? kReducedFieldLabel : "field table";
  }
  return c;
}

std::vector<std::string> find_run_dirs(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "", "campaign directory does not exist");
  std::vector<std::string> dirs;
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator();
       ++it) {
    if (it->is_regular_file() && it->path().filename() == "run.yaml")
      dirs.push_back(it->path().parent_path().string());
  }
  std::sort(dirs.begin(), dirs.end(), [](const std::string& a, const std::string& b) {
    return natural_less(fs::path(a).filename().string(), fs::path(b).filename().string());
  });
  return dirs;
}

CampaignOutcome run_campaign(const CampaignOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  if (o.run_video && !o.measure_thickness) {
    throw std::logic_error("run_campaign: run_video needs CampaignOptions::measure_thickness");
  }
  const twin::Fidelity fidelity = parse_fidelity(o.fidelity);
  if (o.twin_seeds < 1 || o.twin_seeds > kMaxTwinSeeds) {
    throw InputError("", "--twin-seeds",
                     std::to_string(o.twin_seeds) + " is not a seed count in 1.." +
                         std::to_string(kMaxTwinSeeds));
  }
  // The CSV parses (the field table, the records the run figures plot) on the command's
  // --threads, as the waves stage parses the records (transducers::worker_threads()).
  const std::size_t csv_threads =
      o.threads > 0 ? static_cast<std::size_t>(o.threads) : transducers::worker_threads();
  std::vector<std::string> dirs = find_run_dirs(o.input_dir);
  if (!o.only_runs.empty()) {
    std::erase_if(dirs, [&](const std::string& d) {
      return std::find(o.only_runs.begin(), o.only_runs.end(), fs::path(d).filename().string()) ==
             o.only_runs.end();
    });
  }
  if (dirs.empty()) throw InputError(o.input_dir, "", "no run directory (with a run.yaml) found");
  ensure_directory(o.out_dir);
  ensure_directory(o.out_dir + "/figures");
  const StageCache cache(o.use_cache ? o.out_dir + "/cache" : "");
  std::size_t reused = 0;

  std::vector<RunRecord> records;
  nlohmann::json broken = nlohmann::json::array();
  nlohmann::json warnings = nlohmann::json::array();
  Progress progress("campaign", static_cast<double>(dirs.size() * 3), o.verbosity);
  double done = 0.0;
  for (const auto& dir : dirs) {
    RunRecord record;
    record.dir = dir;
    record.id = fs::path(dir).filename().string();
    RunSpec run;
    try {
      run = read_run(dir);
      record.id = run.id;
    } catch (const InputError& e) {
      broken.push_back({{"id", record.id}, {"dir", dir}, {"error", e.what()}});
      record.errors.push_back(std::string("run.yaml: ") + e.what());
      records.push_back(record);
      done += 3;
      progress.update(done, record.id + ": broken run.yaml");
      continue;
    }
    record.floe_size_m = run.floes.size_m;
    record.floe_thickness_m = run.floes.thickness_m;
    record.incoming_concentration = run.floes.concentration;
    record.friction = run.floes.friction;
    record.water_depth_m = run.water_depth_m;
    const std::string truth_path = dir + "/truth.json";
    if (fs::exists(truth_path)) {
      try {
        record.truth = nlohmann::json::parse(read_file_text(truth_path));
      } catch (const std::exception& e) {
        warnings.push_back(record.id + ": truth.json unreadable: " + e.what());
      }
    }
    ContentHash base;
    base.add(WAVETANK_VERSION).add_file(run.path);
    // Waves.
    if (o.run_waves && run.transducers) {
      record.transducer_file = run.transducers->file;
      ContentHash key = base;
      key.add(kWaves).add_file(run.transducers->file).add_file(run.transducers->calibration);
      record.waves = run_stage(
          cache, kWaves, record, key.hex(),
          [&] { return transducers::analyze_run(run, transducers::WavesOptions{}); }, reused);
    }
    done += 1;
    progress.update(done, record.id + ": waves");
    // Thickness from video (left out when the run has no video).
    if (o.run_video && run.video) {
      ContentHash key = base;
      key.add(kThickness).add_file(run.video->file).add_file(run.video->camera);
      record.thickness = run_stage(
          cache, kThickness, record, key.hex(), [&] { return o.measure_thickness(run); }, reused);
    }
    done += 1;
    progress.update(done, record.id + ": thickness");
    // Twin, driven by the measured waves.
    if (o.run_twin) {
      if (record.waves.is_object() && record.waves.contains("amplitude_m")) {
        const double a = record.waves["amplitude_m"].get<double>();
        const double f = record.waves["frequency_hz"].get<double>();
        ContentHash key = base;
        key.add(kTwin).add(o.fidelity).add(std::to_string(a)).add(std::to_string(f));
        key.add("runs_to_plateau");  // since session 17: a cached twin of before ran a fixed length
        // The seed count is part of the key (N = 1 keeps the key of before the option).
        if (o.twin_seeds > 1) key.add("twin_seeds=" + std::to_string(o.twin_seeds));
        record.twin = run_stage(
            cache, kTwin, record, key.hex(),
            [&] {
              twin::SimulationOptions sim;
              sim.threads = o.threads;
              sim.verbosity = Verbosity::kQuiet;
              const twin::Scene scene = twin::scene_from_run(run, a, f, fidelity);
              nlohmann::json first = twin::simulate(scene, sim);
              if (o.twin_seeds == 1) return first;
              std::vector<unsigned> seeds{scene.supply.seed};
              std::vector<nlohmann::json> results{first};
              for (int k = 1; k < o.twin_seeds; ++k) {
                twin::Scene other = scene;
                other.supply.seed = scene.supply.seed + static_cast<unsigned>(k);
                seeds.push_back(other.supply.seed);
                results.push_back(twin::simulate(other, sim));
              }
              first["ensemble"] = twin_ensemble_json(seeds, results);
              return first;
            },
            reused);
        warn_if_seed_inert(record, o.fidelity, warnings);
      } else {
        warnings.push_back(record.id + ": no measured wave, twin not run");
      }
    }
    done += 1;
    progress.update(done, record.id + ": twin");
    records.push_back(record);
  }
  progress.finish();

  const FieldTableChoice field = choose_field_table(o);
  nlohmann::json field_fit = nullptr;
  if (field.source == "default") {
    // A damaged shipped table must not sink the campaign: reported, the rest goes on (an
    // explicit --field that is bad stays an input error, exit 2).
    try {
      field_fit = field_fit_json(field, csv_threads);
    } catch (const std::exception& e) {
      warnings.push_back(std::string("field table not fitted: ") + e.what());
      field_fit = {{"error", e.what()},
                   {"table", field.path},
                   {"source", field.source},
                   {"label", field.label}};
    }
  } else if (!field.path.empty()) {
    field_fit = field_fit_json(field, csv_threads);
  }
  const nlohmann::json analysis = compare_with_theory(records, AnalysisSettings{}, field_fit);

  nlohmann::json runs = nlohmann::json::array();
  std::size_t broken_count = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    const bool any = !r.waves.is_null() || !r.thickness.is_null() || !r.twin.is_null();
    const std::string status = r.errors.empty() ? "ok" : (any ? "partial" : "broken");
    if (status != "ok") ++broken_count;
    if (status == "partial")
      broken.push_back({{"id", r.id}, {"dir", r.dir}, {"error", r.errors.front()}});
    runs.push_back({{"id", r.id},
                    {"dir", r.dir},
                    {"status", status},
                    {"errors", r.errors},
                    {"waves", r.waves},
                    {"thickness", r.thickness},
                    {"twin", r.twin},
                    {"truth", r.truth},
                    {"theory", analysis["runs"][i]}});
  }

  std::vector<Figure> figures;
  auto figure = [&](const std::string& file, const std::string& caption, auto&& draw) {
    try {
      draw(o.out_dir + "/" + file);
      figures.push_back({file, caption});
    } catch (const std::exception& e) {
      warnings.push_back("figure " + file + " not drawn: " + e.what());
    }
  };
  figure("figures/regression.png",
         "log10 h' against log10 S D': lab and twin with the lab fit, its 95 % band and the "
         "slope-2 line",
         [&](const std::string& p) { draw_regression(analysis, p); });
  figure("figures/twin_vs_lab.png", "Twin equilibrium thickness against the lab (video) value",
         [&](const std::string& p) { draw_twin_vs_lab(analysis, p); });
  for (const auto& r : records) {
    if (r.waves.is_null() && r.thickness.is_null() && r.twin.is_null()) continue;
    figure("figures/run_" + figure_name(r.id) + ".png",
           "Run " + r.id +
               ": transducer records with the steady window; plateau thickness and boundary x0 "
               "from video and twin",
           [&](const std::string& p) { draw_run(r, p, csv_threads); });
  }
  const std::string studies = o.studies_dir.empty() ? o.input_dir + "/studies" : o.studies_dir;
  std::error_code studies_ec;
  if (fs::is_directory(studies, studies_ec)) {
    std::vector<fs::path> pngs;
    for (const auto& e : fs::directory_iterator(studies)) {
      if (e.path().extension() == ".png") pngs.push_back(e.path());
    }
    std::sort(pngs.begin(), pngs.end());
    for (const auto& p : pngs) {
      const std::string name = p.filename().string();
      const std::string file = "figures/" + (name.rfind("study_", 0) == 0 ? name : "study_" + name);
      write_text_atomic(o.out_dir + "/" + file, read_file_text(p.string()));
      figures.push_back(
          {file, "Error against run time: " + p.stem().string() + " (from wavetank study)"});
    }
  } else {
    warnings.push_back("no study figures in " + studies +
                       ": run `wavetank study waves|thickness|twin` to add them");
  }

  CampaignOutcome outcome;
  outcome.broken_runs = broken_count;
  nlohmann::json& results = outcome.results;
  results["settings"] = {{"input_dir", o.input_dir},    {"out_dir", o.out_dir},
                         {"fidelity", o.fidelity},      {"waves", o.run_waves},
                         {"video", o.run_video},        {"twin", o.run_twin},
                         {"cache", o.use_cache},        {"field_table", field.path},
                         {"version", WAVETANK_VERSION}, {"field_table_source", field.source},
                         {"field_label", field.label}};
  // Only with an ensemble: N = 1 keeps the settings of before the option.
  if (o.twin_seeds > 1) results["settings"]["twin_seeds"] = o.twin_seeds;
  results["runs"] = runs;
  results["analysis"] = analysis;
  results["broken_runs"] = broken;
  results["warnings"] = warnings;
  results["cached_stages_reused"] = reused;
  results["wall_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_json_atomic(o.out_dir + "/results.json", results);
  write_text_atomic(o.out_dir + "/results.csv", results_csv(results));
  write_text_atomic(o.out_dir + "/report.md", markdown_report(results, figures));
  write_text_atomic(o.out_dir + "/report.html", html_report(results, figures, o.out_dir));
  return outcome;
}

}  // namespace wavetank::report
