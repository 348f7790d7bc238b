#include "report/sweep.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>
#include <sstream>
#include <string_view>

#include "core/cpu.hpp"
#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/output.hpp"
#include "core/yaml_fields.hpp"
#include "report/cache.hpp"

namespace wavetank::report {
namespace fs = std::filesystem;
namespace {

std::string case_file(const std::string& out_dir, const SweepCase& c) {
  return out_dir + "/cases/" + c.name + ".json";
}

std::string scene_hash(const SweepCase& c) {
  return ContentHash().add_file(c.scene_path).add(c.group).hex();
}

constexpr std::string_view kCheckpointSuffix = ".ckpt";

// DIR/cases/<name>.<scene hash>.ckpt
std::string case_checkpoint(const std::string& out_dir, const SweepCase& c) {
  return out_dir + "/cases/" + c.name + "." + scene_hash(c) + std::string(kCheckpointSuffix);
}

// Removes every checkpoint of case c (of its scene now and of any earlier one): the files
// <name>.<hash>.ckpt, the hash without a dot (so not those of a case named <name>.<more>).
void remove_checkpoints(const std::string& out_dir, const SweepCase& c) {
  std::error_code ec;
  const std::string prefix = c.name + ".";
  for (const auto& e : fs::directory_iterator(out_dir + "/cases", ec)) {
    const std::string f = e.path().filename().string();
    if (f.size() <= prefix.size() + kCheckpointSuffix.size() || !f.starts_with(prefix) ||
        !f.ends_with(kCheckpointSuffix))
      continue;
    const std::string_view hash = std::string_view(f).substr(
        prefix.size(), f.size() - prefix.size() - kCheckpointSuffix.size());
    if (hash.find('.') == std::string_view::npos) fs::remove(e.path(), ec);
  }
}

// A finished case file with the current scene hash, or null.
nlohmann::json finished(const std::string& out_dir, const SweepCase& c) {
  const std::string path = case_file(out_dir, c);
  if (!fs::exists(path)) return nullptr;
  try {
    nlohmann::json j = nlohmann::json::parse(read_file_text(path));
    if (j.value("scene_hash", std::string()) == scene_hash(c) && j.contains("result")) return j;
  } catch (const std::exception&) {
  }
  return nullptr;  // stale or damaged: run again
}

std::optional<int> env_int(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return std::nullopt;
  char* end = nullptr;
  long x = std::strtol(v, &end, 10);
  if (*end != '\0' || x < 0 || x > 1000000) return std::nullopt;
  return static_cast<int>(x);
}

std::string env_text(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

// The name every rank of one launch shares, from the launcher that gave the rank ("": none).
std::string launch_name(std::string_view source) {
  const std::string given = env_text("WAVETANK_SWEEP_LAUNCH");
  if (!given.empty()) return given;
  if (source == "OMPI_COMM_WORLD_RANK") {
    std::string job = env_text("PMIX_NAMESPACE");
    if (job.empty()) job = env_text("OMPI_MCA_ess_base_jobid");
    // A job id can come again in a later launch; mpirun's contact URI (address and port) tells
    // the two apart.
    return job.empty() ? "" : "ompi:" + job + ":" + env_text("OMPI_MCA_orte_hnp_uri");
  }
  if (source == "SLURM_PROCID") {
    const std::string job = env_text("SLURM_JOB_ID");
    return job.empty() ? "" : "slurm:" + job + "." + env_text("SLURM_STEP_ID");
  }
  return "";
}

std::string claims_dir(const std::string& out_dir) { return out_dir + "/claims"; }

// Claims case c for this rank's launch by creating its claim file exclusively: true if this
// rank now holds it, false if another rank of the launch does.
bool claim(const std::string& out_dir, const SweepCase& c, const RankInfo& rank) {
  ensure_directory(claims_dir(out_dir));
  const std::string path =
      claims_dir(out_dir) + "/" + c.name + "." + ContentHash().add(rank.launch).hex();
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) {
    if (errno == EEXIST) return false;
    throw InputError(path, "",
                     std::string("cannot create the case's claim: ") + std::strerror(errno));
  }
  // For a reader only: the file's existence is the claim.
  const std::string note = nlohmann::json{{"case", c.name},
                                          {"launch", rank.launch},
                                          {"rank", rank.rank},
                                          {"pid", static_cast<long>(::getpid())}}
                               .dump() +
                           "\n";
  [[maybe_unused]] const ssize_t written = ::write(fd, note.data(), note.size());
  ::close(fd);
  return true;
}

}  // namespace

std::vector<SweepCase> read_cases(const std::string& path) {
  YamlMap root = YamlMap::load_file(path);
  std::vector<SweepCase> cases;
  std::set<std::string> names;
  for (const auto& entry : root.maps("cases")) {
    SweepCase c;
    c.scene_path = resolve_beside(path, entry.text("scene"));
    if (!fs::exists(c.scene_path))
      entry.fail("scene", "file '" + c.scene_path + "' does not exist");
    c.name = entry.text_or("name", fs::path(c.scene_path).stem().string());
    if (c.name.size() > 6 && c.name.substr(c.name.size() - 6) == ".scene")
      c.name.resize(c.name.size() - 6);
    for (char ch : c.name) {
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '-' && ch != '_' && ch != '.') {
        entry.fail("name", "'" + c.name + "' may hold only letters, digits, '-', '_' and '.'");
      }
    }
    if (!names.insert(c.name).second) entry.fail("name", "duplicate case name '" + c.name + "'");
    c.group = entry.text_or("group", "");
    entry.finish();
    cases.push_back(c);
  }
  root.finish();
  if (cases.empty()) root.fail("cases", "expected at least one case");
  return cases;
}

RankInfo detect_rank() {
  const std::pair<const char*, const char*> sources[] = {
      {"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE"},
      {"PMI_RANK", "PMI_SIZE"},
      {"SLURM_PROCID", "SLURM_NTASKS"}};
  for (auto [r, s] : sources) {
    auto rank = env_int(r);
    auto size = env_int(s);
    if (rank && size && *size > 0 && *rank < *size) return {*rank, *size, r, launch_name(r)};
  }
  return {};
}

SweepOutcome run_sweep(const std::vector<SweepCase>& cases, const std::string& out_dir,
                       const RankInfo& rank, const CaseRunner& run_case,
                       const RowExtractor& row_of) {
  ensure_directory(out_dir + "/cases");
  SweepOutcome outcome;
  nlohmann::json failures = nlohmann::json::array();
  // The ranks of a named launch claim cases as they come free; otherwise a fixed round robin.
  const bool claims = rank.size > 1 && !rank.launch.empty();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    if (!claims && static_cast<int>(i % rank.size) != rank.rank) {
      ++outcome.other_ranks;
      continue;
    }
    if (!finished(out_dir, c).is_null()) {
      ++outcome.skipped;
      continue;
    }
    if (claims) {
      if (!claim(out_dir, c, rank)) {
        ++outcome.other_ranks;
        continue;
      }
      // Finished between the look above and the claim (its claim already removed with the
      // table): nothing to run.
      if (!finished(out_dir, c).is_null()) {
        ++outcome.skipped;
        continue;
      }
    }
    outcome.ran_cases.push_back(c.name);
    SweepCase job = c;
    job.checkpoint_path = case_checkpoint(out_dir, c);
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = process_cpu_s();
    try {
      nlohmann::json result = run_case(job);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double cpu = process_cpu_s() - cpu_start;
      write_json_atomic(case_file(out_dir, c), {{"name", c.name},
                                                {"scene", c.scene_path},
                                                {"group", c.group},
                                                {"scene_hash", scene_hash(c)},
                                                {"rank", rank.rank},
                                                {"case_wall_s", wall},
                                                {"case_cpu_s", cpu},
                                                {"resumed", job.resumed},
                                                {"result", result}});
      remove_checkpoints(out_dir, c);  // after the case file: a kill between keeps the work
      ++outcome.ran;
    } catch (const std::exception& e) {
      // A failed case is recorded and the sweep goes on; it is retried on the next start.
      ++outcome.failed;
      failures.push_back({{"name", c.name}, {"error", e.what()}});
    }
  }
  // Whoever finds every case finished writes the table (identical content from any rank).
  nlohmann::json rows = nlohmann::json::array();
  std::ostringstream csv;
  csv.precision(10);
  csv << "name,group,wave_height_m,wavelength_m,floe_diameter_m,thickness_m,case_wall_s,steps,"
         "floes,equilibrium_reached\n";
  bool complete = true;
  double total_wall = 0.0, total_cpu = 0.0;
  for (const auto& c : cases) {
    nlohmann::json done = finished(out_dir, c);
    if (done.is_null()) {
      complete = false;
      continue;
    }
    nlohmann::json row = row_of(c, done["result"]);
    row["name"] = c.name;
    row["group"] = c.group;
    row["case_wall_s"] = done["case_wall_s"];
    total_wall += done["case_wall_s"].get<double>();
    if (done.contains("case_cpu_s")) {  // case files of before session 21 have none
      row["case_cpu_s"] = done["case_cpu_s"];
      total_cpu += done["case_cpu_s"].get<double>();
    }
    rows.push_back(row);
    auto cell = [&](const char* key) -> std::string {
      if (row.contains(key) && row[key].is_boolean()) return row[key].get<bool>() ? "1" : "0";
      if (!row.contains(key) || !row[key].is_number()) return "";
      std::ostringstream s;
      s.precision(10);
      s << row[key].get<double>();
      return s.str();
    };
    csv << c.name << "," << c.group << "," << cell("wave_height_m") << "," << cell("wavelength_m")
        << "," << cell("floe_diameter_m") << "," << cell("thickness_m") << ","
        << cell("case_wall_s") << "," << cell("steps") << "," << cell("floes") << ","
        << cell("equilibrium_reached") << "\n";
  }
  outcome.summary = {{"cases", cases.size()},
                     {"ran", outcome.ran},
                     {"skipped_finished", outcome.skipped},
                     {"failed", outcome.failed},
                     {"on_other_ranks", outcome.other_ranks},
                     {"rank", rank.rank},
                     {"ranks", rank.size},
                     {"rank_source", rank.source},
                     {"distribution", rank.size == 1 ? "local"
                                      : claims       ? "claims"
                                                     : "round_robin"},
                     {"launch", rank.launch},
                     {"ran_cases", outcome.ran_cases},
                     {"complete", complete},
                     {"failures", failures}};
  if (complete) {
    write_text_atomic(out_dir + "/results.csv", csv.str());
    write_json_atomic(
        out_dir + "/results.json",
        {{"cases", rows}, {"total_case_wall_s", total_wall}, {"total_case_cpu_s", total_cpu}});
    outcome.table_written = true;
    std::error_code ignored;  // every case is done: no claim is needed any more
    fs::remove_all(claims_dir(out_dir), ignored);
    outcome.summary["results_csv"] = out_dir + "/results.csv";
    outcome.summary["total_case_wall_s"] = total_wall;
    outcome.summary["total_case_cpu_s"] = total_cpu;
  }
  return outcome;
}

}  // namespace wavetank::report
