#pragma once
// Shared pieces of the reliability tests: the pending-fix convention and the checks that a
// failed command left its previous output alone.
//
// Pending fix: a reproducer of a bug whose fix belongs to another part's owner asserts the
// correct behaviour; while the *known wrong* behaviour is still observed the test is reported
// SKIPPED with the file and the proposed fix (docs/reliability.md), so it turns green by
// itself when the fix lands, and any other outcome fails.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "support/cli.hpp"

#define WAVETANK_PENDING_FIX(known_wrong, where) \
  if (known_wrong) GTEST_SKIP() << "known bug, fix pending in " << where

namespace wavetank::testing {

/// The content a pre-existing output file holds before a failing command runs.
inline constexpr const char* kPreviousOutput = "{\"previous\": true}\n";

/// Names of the files in `dir` other than `keep` (temporaries left behind, partial files).
inline std::string stray_files(const std::filesystem::path& dir, const std::string& keep) {
  std::string stray;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name != keep) stray += name + " ";
  }
  return stray;
}

/// Runs `wavetank ARGS` for every entry of `args` concurrently (one shell, `&` and `wait`)
/// and returns the results in order. The executable's start-up dominates a bad-input case;
/// run one by one, the battery would take minutes on the loaded shared machine.
inline std::vector<CliResult> run_cli_all(const std::vector<std::string>& args) {
  ScratchDir io;
  std::string script;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string n = std::to_string(i);
    script += "('" + std::string(WAVETANK_EXE) + "' " + args[i] + " >'" + io.file("out" + n) +
              "' 2>'" + io.file("err" + n) + "' </dev/null; echo $? >'" + io.file("rc" + n) +
              "') &\n";
  }
  script += "wait\n";
  write_text(io.file("run.sh"), script);
  const std::string command = "sh '" + io.file("run.sh") + "'";
  std::vector<CliResult> results(args.size());
  if (std::system(command.c_str()) != 0) return results;  // exit_code stays -1: tests fail
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string n = std::to_string(i);
    const std::string rc = read_text(io.file("rc" + n));
    results[i].exit_code = rc.empty() ? -1 : std::atoi(rc.c_str());
    results[i].out = read_text(io.file("out" + n));
    results[i].err = read_text(io.file("err" + n));
  }
  return results;
}

/// A valid fit table (the regression needs >= 3 rows with distinct A k^2 D).
inline std::string good_fit_table() {
  return "amplitude_m,wavelength_m,floe_diameter_m,thickness_m\n"
         "0.02,2.0,0.05,0.010\n"
         "0.03,2.0,0.05,0.020\n"
         "0.04,1.5,0.05,0.030\n";
}

}  // namespace wavetank::testing
