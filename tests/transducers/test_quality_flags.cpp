// The waves stage's clipping and aliasing flags (issue 3, step 9) on synthetic records whose
// defect is known, each with its clean twin so the flag is shown to depend on the defect.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/run_file.hpp"
#include "support/cli.hpp"
#include "transducers/pipeline.hpp"
#include "transducers/synth.hpp"

using namespace wavetank::transducers;
using nlohmann::json;

namespace {

SynthOptions metre_run(const std::string& dir) {
  SynthOptions o;
  o.out_dir = dir;
  o.units = "metre";  // pressure head: no calibration file needed
  o.amplitude_m = 0.02;
  return o;
}

bool has_warning(const json& result, const std::string& fragment) {
  for (const auto& w : result["warnings"]) {
    if (w.get<std::string>().find(fragment) != std::string::npos) return true;
  }
  return false;
}

// Clamps column `column` of the CSV to the middle `keep` fraction of its range, as a logger
// whose input saturates would.
void clip_column(const std::string& path, std::size_t column, double keep) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  auto cells_of = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    return cells;
  };
  // Comment lines and the header (the first other line) are kept as they are.
  std::size_t header = 0;
  while (header < lines.size() && lines[header].rfind('#', 0) == 0) ++header;
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = header + 1; i < lines.size(); ++i) {
    const double v = std::stod(cells_of(lines[i])[column]);
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  const double margin = 0.5 * (1.0 - keep) * (hi - lo);
  std::ostringstream out;
  out.precision(12);
  for (std::size_t i = 0; i <= header; ++i) out << lines[i] << "\n";
  for (std::size_t i = header + 1; i < lines.size(); ++i) {
    auto cells = cells_of(lines[i]);
    const double v = std::clamp(std::stod(cells[column]), lo + margin, hi - margin);
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (c > 0) out << ",";
      if (c == column)
        out << v;
      else
        out << cells[c];
    }
    out << "\n";
  }
  wavetank::testing::write_text(path, out.str());
}

}  // namespace

TEST(QualityFlags, ClippedChannelIsNamedAndCleanOnesAreNot) {
  wavetank::testing::ScratchDir dir;
  SynthOptions o = metre_run(dir.file("run"));
  write_synthetic_run(o);
  const json clean = analyze_run(wavetank::read_run(o.out_dir), {});
  EXPECT_FALSE(has_warning(clean, "clipped")) << clean["warnings"].dump();
  // Channel 3 (column 3 after time_s) saturates at 60 % of its swing.
  clip_column(o.out_dir + "/transducers.csv", 3, 0.6);
  const json clipped = analyze_run(wavetank::read_run(o.out_dir), {});
  const std::string name = "channel " + clipped["channels"][2]["name"].get<std::string>();
  EXPECT_TRUE(has_warning(clipped, name + " looks clipped")) << clipped["warnings"].dump();
  int flagged = 0;
  for (const auto& w : clipped["warnings"])
    flagged += w.get<std::string>().find("looks clipped") != std::string::npos ? 1 : 0;
  EXPECT_EQ(flagged, 1);
}

TEST(QualityFlags, WaveNearNyquistIsFlaggedAsPossibleAliasing) {
  wavetank::testing::ScratchDir dir;
  // 0.86 Hz sampled at 1.9 Hz: Nyquist 0.95 Hz, the wave's own peak sits in the top 10 % of
  // the band and its harmonics cannot be fitted.
  SynthOptions o = metre_run(dir.file("slow"));
  o.sample_rate_hz = 1.9;
  o.duration_s = 240.0;
  o.noise_m = 1e-4;
  write_synthetic_run(o);
  const json slow = analyze_run(wavetank::read_run(o.out_dir), {});
  EXPECT_TRUE(has_warning(slow, "possible aliasing")) << slow["warnings"].dump();
  EXPECT_TRUE(has_warning(slow, "not fitted: aliasing possible")) << slow["warnings"].dump();
  // The frequency itself is still recovered (it is below Nyquist).
  EXPECT_NEAR(slow["frequency_hz"].get<double>(), 0.86, 0.86e-3);

  SynthOptions fast = metre_run(dir.file("fast"));  // 50 Hz: neither flag
  write_synthetic_run(fast);
  const json ok = analyze_run(wavetank::read_run(fast.out_dir), {});
  EXPECT_FALSE(has_warning(ok, "aliasing")) << ok["warnings"].dump();
}
