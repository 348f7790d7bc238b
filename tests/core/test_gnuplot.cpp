#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/gnuplot.hpp"
#include "support/cli.hpp"

using wavetank::testing::read_text;
using wavetank::testing::ScratchDir;

TEST(Gnuplot, RendersAPngWithDataFiles) {
  if (!wavetank::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  ScratchDir dir;
  const std::string png = dir.file("f.png");
  wavetank::render_png("plot 'd.dat' using 1:2 with lines title 'line'",
                       {{"d.dat", "0 0\n1 1\n2 4\n"}}, png, {320, 240});
  const std::string bytes = read_text(png);
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");  // PNG signature \x89PNG
}

TEST(Gnuplot, ScriptErrorIsReportedAndNoFileWritten) {
  if (!wavetank::gnuplot_available()) GTEST_SKIP() << "gnuplot not installed";
  ScratchDir dir;
  const std::string png = dir.file("f.png");
  EXPECT_THROW(wavetank::render_png("plot 'missing.dat' using 1:2", {}, png), wavetank::InputError);
  EXPECT_FALSE(std::filesystem::exists(png));
}
