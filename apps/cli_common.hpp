#pragma once
// What every subcommand shares: --json, -q/-v, --threads; writing the result atomically and
// printing a summary table. Commands stay thin: parse arguments, call src/, emit the result.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>

#include "core/progress.hpp"

namespace wavetank::app {

struct CommonOptions {
  std::string json_path;
  bool quiet = false;
  bool verbose = false;
  int threads = 0;  // 0: OpenMP's default

  Verbosity verbosity() const {
    return quiet ? Verbosity::kQuiet : (verbose ? Verbosity::kVerbose : Verbosity::kNormal);
  }
};

/// The process-wide outcome of the command that ran (set by commands, read by main).
struct AppState {
  int exit_code = 0;
};

/// Adds --json, -q/--quiet, -v/--verbose, --threads to a subcommand.
void add_common_options(CLI::App& sub, CommonOptions& options);

/// Applies --threads (OpenMP) before a command's work starts.
void apply_threads(const CommonOptions& options);

/// Writes `result` to --json (atomically) and prints its summary to stdout unless quiet.
void emit_result(const CommonOptions& options, const nlohmann::json& result);

/// A key/value summary of the top-level scalars (and short arrays) of `result`.
std::string summary_table(const nlohmann::json& result);

}  // namespace wavetank::app
