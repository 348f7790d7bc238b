#include <gtest/gtest.h>

#include "report/document.hpp"

namespace r = wavetank::report;

namespace {

nlohmann::json sample_results() {
  nlohmann::json run = {
      {"id", "run5"},
      {"status", "ok"},
      {"errors", nlohmann::json::array()},
      {"waves", {{"frequency_hz", 0.86}, {"wave_height_m", 0.04}}},
      {"thickness", {{"equilibrium_thickness_m", 0.0123}}},
      {"twin", nullptr},
      {"theory", {{"sd_prime", 0.01}, {"predicted_with_lab_kc", {{"exact_thickness_m", 0.011}}}}}};
  nlohmann::json broken = {
      {"id", "bad"}, {"status", "broken"}, {"errors", {"run.yaml: x: unknown key"}}};
  return {{"settings", {{"input_dir", "sample_data"}, {"fidelity", "low"}, {"version", "0.1.0"}}},
          {"runs", {run, broken}},
          {"broken_runs", {{{"id", "bad"}, {"error", "run.yaml: x: unknown key"}}}},
          {"warnings", {"a warning"}},
          {"wall_s", 1.5},
          {"analysis",
           {{"regressions", {{"lab", {{"n", 2}, {"error", "needs at least 3 rows"}}}}},
            {"kc_over_kr", {{"lab", 0.0076}, {"lab_source", "fallback"}}},
            {"form_fits_lab", nlohmann::json::object()},
            {"twin_vs_lab", {{"n", 0}}}}}};
}

}  // namespace

TEST(Document, Base64KnownVectors) {
  // RFC 4648 section 10 test vectors.
  EXPECT_EQ(r::base64(""), "");
  EXPECT_EQ(r::base64("f"), "Zg==");
  EXPECT_EQ(r::base64("fo"), "Zm8=");
  EXPECT_EQ(r::base64("foo"), "Zm9v");
  EXPECT_EQ(r::base64("foobar"), "Zm9vYmFy");
}

TEST(Document, MarkdownHasTablesBrokenRunsAndUnits) {
  const std::string md = r::markdown_report(sample_results(), {{"figures/x.png", "caption x"}});
  EXPECT_NE(md.find("| run5 | ok |"), std::string::npos) << md;
  EXPECT_NE(md.find("12.3"), std::string::npos);  // h video in mm
  EXPECT_NE(md.find("## Broken runs"), std::string::npos);
  EXPECT_NE(md.find("unknown key"), std::string::npos);
  EXPECT_NE(md.find("![caption x](figures/x.png)"), std::string::npos);
}

// The twin runs that went on to their plateau (run.max_duration_s) are named with the windows
// added and the time simulated; a run without the key (an older result) or with none added is
// not.
TEST(Document, MarkdownNamesTheTwinRunsThatWentOnToTheirPlateau) {
  auto results = sample_results();
  results["runs"][0]["twin"] = {{"simulated_s", 97.71},
                                {"plateau", {{"extensions", 2}, {"max_duration_s", 130.3}}}};
  nlohmann::json other = results["runs"][0];
  other["id"] = "run6";
  other["twin"]["plateau"]["extensions"] = 0;
  results["runs"].push_back(other);
  nlohmann::json old = results["runs"][0];
  old["id"] = "run7";
  old["twin"] = {{"simulated_s", 50.0}, {"plateau", {{"window_s", 12.5}}}};
  results["runs"].push_back(old);
  const std::string md = r::markdown_report(results, {});
  EXPECT_NE(md.find("to reach their plateau or their maximum"), std::string::npos) << md;
  EXPECT_NE(md.find("run5 (+2 to 97.71 s)."), std::string::npos) << md;
  EXPECT_EQ(md.find("run6 (+"), std::string::npos) << md;
  EXPECT_EQ(md.find("run7 (+"), std::string::npos) << md;
  EXPECT_EQ(r::markdown_report(sample_results(), {}).find("to reach their plateau"),
            std::string::npos);
}

TEST(Document, HtmlEscapesAndEmbeds) {
  auto results = sample_results();
  results["warnings"] = {"<script>"};
  const std::string html = r::html_report(results, {{"figures/missing.png", "c"}}, "/nonexistent");
  EXPECT_NE(html.find("&lt;script&gt;"), std::string::npos);
  EXPECT_EQ(html.find("<script>"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html.find("<table>"), std::string::npos);
}

TEST(Document, CsvOneRowPerRunWithEmptyCellsForMissing) {
  const std::string csv = r::results_csv(sample_results());
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_NE(csv.find("run5,ok,0.86"), std::string::npos) << csv;
  EXPECT_NE(csv.find("bad,broken,"), std::string::npos);
}
