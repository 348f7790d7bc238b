// The per-run figure is drawn whatever the stages found: a run whose video and twin found no
// boundary in any period (the thin twin piles of sample_data runs 2 and 3) still gets its PNG.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "report/figures.hpp"
#include "support/cli.hpp"

namespace r = wavetank::report;

TEST(Figures, RunWithoutBoundaryOrRecordsIsStillDrawn) {
  wavetank::testing::ScratchDir dir;
  r::RunRecord run;
  run.id = "thin";
  // A video with plateau values in some periods (null in others) and no boundary at all.
  run.thickness = {
      {"thickness_history", {{"t_s", {1.0, 2.0, 3.0}}, {"h_m", {0.008, nullptr, 0.0081}}}},
      {"boundary", {{"t_s", nlohmann::json::array()}, {"x0_m", nlohmann::json::array()}}}};
  // A twin whose boundary series holds only nulls.
  run.twin = {{"boundary", {{"t_s", {1.0, 2.0}}, {"x0_m", {nullptr, nullptr}}}}};
  const std::string png = dir.file("run.png");
  ASSERT_NO_THROW(r::draw_run(run, png));
  ASSERT_TRUE(std::filesystem::exists(png));
  std::ifstream in(png, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}
