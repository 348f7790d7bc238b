#pragma once
// Shared pieces of the reliability tests: the pending-fix convention and the checks that a
// failed command left its previous output alone.
//
// Pending fix: a reproducer of a bug whose fix belongs to another part's owner asserts the
// correct behaviour; while the *known wrong* behaviour is still observed the test is reported
// SKIPPED with the file and the proposed fix (docs/reliability.md), so it turns green by
// itself when the fix lands, and any other outcome fails.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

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

/// A valid fit table (the regression needs >= 3 rows with distinct A k^2 D).
inline std::string good_fit_table() {
  return "amplitude_m,wavelength_m,floe_diameter_m,thickness_m\n"
         "0.02,2.0,0.05,0.010\n"
         "0.03,2.0,0.05,0.020\n"
         "0.04,1.5,0.05,0.030\n";
}

}  // namespace wavetank::testing
