// The campaign documents (report.md, report.html, results.csv) with and without the twin's seed
// ensemble (`campaign --twin-seeds N`): with N = 1 byte-identical to the documents of before
// the ensemble columns (golden files written by main 5a344ed's document.cpp from the same
// JSON), with an ensemble the extra cells, columns and sentences.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "report/document.hpp"

namespace r = wavetank::report;

namespace {

// A hand-made results.json of a campaign at N = 1: two runs with waves, video and twin (run6's
// twin without a plateau), one broken run.
nlohmann::json results_n1() {
  nlohmann::json run5 = {{"id", "run5"},
                         {"status", "ok"},
                         {"errors", nlohmann::json::array()},
                         {"waves",
                          {{"frequency_hz", 0.86},
                           {"wave_number_rad_per_m", 3.2039},
                           {"wave_number_array_rad_per_m", 3.2039},
                           {"wave_number_dispersion_rad_per_m", 3.2043},
                           {"wave_height_m", 0.0528},
                           {"amplitude_m", 0.0264},
                           {"reflection_coefficient", 0.03},
                           {"steepness_ak", 0.0846}}},
                         {"thickness",
                          {{"equilibrium_thickness_m", 0.00865},
                           {"equilibrium_thickness_sd_m", 0.0005},
                           {"layers", 1.44},
                           {"boundary_speed_m_per_s", 0.00099}}},
                         {"twin",
                          {{"equilibrium_thickness_m", 0.00797},
                           {"equilibrium_reached", true},
                           {"boundary_speed_m_per_s", -0.00044},
                           {"drift_speed_m_per_s", 0.00893}}},
                         {"theory",
                          {{"sd_prime", 0.01355},
                           {"predicted_with_lab_kc",
                            {{"small_amplitude_thickness_m", 0.0250},
                             {"truncated_thickness_m", 0.0232},
                             {"exact_thickness_m", 0.0233}}},
                           {"predicted_with_twin_kc", {{"exact_thickness_m", 0.0231}}},
                           {"boundary_speed_eq19_m_per_s", -0.0031}}}};
  nlohmann::json run6 = run5;
  run6["id"] = "run6";
  run6["waves"]["frequency_hz"] = 0.75;
  run6["thickness"]["equilibrium_thickness_m"] = 0.0085;
  run6["thickness"]["equilibrium_thickness_sd_m"] = 0.0002;
  run6["twin"]["equilibrium_thickness_m"] = 0.0101;
  run6["twin"]["equilibrium_reached"] = false;
  nlohmann::json broken = {
      {"id", "bad"}, {"status", "broken"}, {"errors", {"run.yaml: x: unknown key"}}};
  nlohmann::json a5 = {{"id", "run5"},
                       {"errors", nlohmann::json::array()},
                       {"twin", {{"thickness_m", 0.00797}, {"in_regression", true}}},
                       {"twin_vs_lab_relative_error", (0.00797 - 0.00865) / 0.00865}};
  nlohmann::json a6 = {{"id", "run6"},
                       {"errors", nlohmann::json::array()},
                       {"twin",
                        {{"thickness_m", 0.0101},
                         {"in_regression", false},
                         {"excluded_because", "no plateau: equilibrium not reached"}}},
                       {"twin_vs_lab_relative_error", (0.0101 - 0.0085) / 0.0085}};
  nlohmann::json ab = {{"id", "bad"}, {"errors", {"run.yaml: x: unknown key"}}};
  return {{"settings", {{"input_dir", "sample_data"}, {"fidelity", "low"}, {"version", "0.1.0"}}},
          {"runs", {run5, run6, broken}},
          {"broken_runs", {{{"id", "bad"}, {"error", "run.yaml: x: unknown key"}}}},
          {"warnings", {"a warning"}},
          {"wall_s", 1.5},
          {"analysis",
           {{"runs", {a5, a6, ab}},
            {"regressions", {{"lab", {{"n", 2}, {"error", "needs at least 3 rows"}}}}},
            {"kc_over_kr", {{"lab", 0.0076}, {"lab_source", "fallback"}}},
            {"form_fits_lab", nlohmann::json::object()},
            {"twin_vs_lab",
             {{"n", 2}, {"mean_relative_error", 0.0548}, {"rms_relative_error", 0.1094}}}}}};
}

std::string read_golden(const std::string& name) {
  std::ifstream in(std::string(WAVETANK_SOURCE_DIR) + "/tests/report/golden/" + name,
                   std::ios::binary);
  EXPECT_TRUE(in) << name;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::vector<r::Figure> kFigures = {{"figures/regression.png", "the regression"}};

// The same campaign at --twin-seeds 3: run5's three seeds all gave 7.97 mm (the seed-inert
// tank preset), run6's gave 10.0, 11.0 and 12.0 mm with one plateau.
nlohmann::json results_ensemble() {
  nlohmann::json j = results_n1();
  auto& run5 = j["runs"][0];
  auto& run6 = j["runs"][1];
  run5["twin"]["ensemble"] = {
      {"seeds", 3},
      {"per_seed",
       {{{"seed", 5}, {"equilibrium_thickness_m", 0.00797}, {"equilibrium_reached", true}},
        {{"seed", 6}, {"equilibrium_thickness_m", 0.00797}, {"equilibrium_reached", true}},
        {{"seed", 7}, {"equilibrium_thickness_m", 0.00797}, {"equilibrium_reached", true}}}},
      {"usable_seeds", 3},
      {"mean_m", 0.00797},
      {"sd_m", 0.0},
      {"standard_error_m", 0.0},
      {"plateau_count", 3}};
  // run6: mean 11 mm, sample sd 1 mm, standard error 1 / sqrt(3) = 0.57735 mm.
  const double se6 = 0.001 / std::sqrt(3.0);
  run6["twin"]["ensemble"] = {
      {"seeds", 3},
      {"per_seed",
       {{{"seed", 5}, {"equilibrium_thickness_m", 0.0100}, {"equilibrium_reached", false}},
        {{"seed", 6}, {"equilibrium_thickness_m", 0.0110}, {"equilibrium_reached", true}},
        {{"seed", 7}, {"equilibrium_thickness_m", 0.0120}, {"equilibrium_reached", false}}}},
      {"usable_seeds", 3},
      {"mean_m", 0.011},
      {"sd_m", 0.001},
      {"standard_error_m", se6},
      {"plateau_count", 1}};
  auto& a5 = j["analysis"]["runs"][0];
  auto& a6 = j["analysis"]["runs"][1];
  for (auto* a : {&a5, &a6}) (*a)["twin"]["h_eq_source"] = "ensemble_mean";
  a5["twin"]["seeds"] = 3;
  a5["twin"]["standard_error_m"] = 0.0;
  a5["twin"]["plateau_count"] = 3;
  a6["twin"]["seeds"] = 3;
  a6["twin"]["standard_error_m"] = se6;
  a6["twin"]["plateau_count"] = 1;
  // z = (h_twin - h_lab) / sqrt(se_twin^2 + sd_lab^2): run5 -0.68 / 0.5 = -1.36,
  // run6 2.5 / sqrt(0.57735^2 + 0.2^2) = 2.5 / 0.611010 = 4.09159.
  a5["twin_vs_lab_z"] = (0.00797 - 0.00865) / 0.0005;
  a6["twin_vs_lab_z"] = (0.011 - 0.0085) / std::sqrt(se6 * se6 + 0.0002 * 0.0002);
  j["analysis"]["twin_vs_lab"]["n_z"] = 2;
  j["analysis"]["twin_vs_lab"]["n_abs_z_above_2"] = 1;
  j["settings"]["twin_seeds"] = 3;
  return j;
}

// The cells of the markdown table row of `id`, trimmed, the run id first.
std::vector<std::string> table_row(const std::string& md, const std::string& id) {
  const auto at = md.find("\n| " + id + " |");
  EXPECT_NE(at, std::string::npos) << id << "\n" << md;
  if (at == std::string::npos) return {};
  const std::string line = md.substr(at + 3, md.find('\n', at + 1) - at - 3);
  std::vector<std::string> cells;
  std::istringstream in(line);
  std::string c;
  while (std::getline(in, c, '|')) {
    const auto b = c.find_first_not_of(' '), e = c.find_last_not_of(' ');
    cells.push_back(b == std::string::npos ? std::string() : c.substr(b, e - b + 1));
  }
  return cells;
}

std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> f;
  std::istringstream in(line);
  std::string c;
  while (std::getline(in, c, ',')) f.push_back(c);
  return f;
}

std::vector<std::string> csv_lines(const std::string& csv) {
  std::vector<std::string> lines;
  std::istringstream in(csv);
  std::string l;
  while (std::getline(in, l)) lines.push_back(l);
  return lines;
}

}  // namespace

TEST(DocumentEnsemble, WithoutEnsembleByteIdenticalToBefore) {
  const auto j = results_n1();
  EXPECT_EQ(r::markdown_report(j, kFigures), read_golden("document_n1.md"));
  EXPECT_EQ(r::html_report(j, kFigures, "/nonexistent"), read_golden("document_n1.html"));
  EXPECT_EQ(r::results_csv(j), read_golden("document_n1.csv"));
}

TEST(DocumentEnsemble, MarkdownTableHasMeanStandardErrorSeedsAndZ) {
  const std::string md = r::markdown_report(results_ensemble(), kFigures);
  const std::string header =
      "| run | status | f (Hz) | k array (rad/m) | k disp. (rad/m) | H (mm) | Kr | h video (mm) "
      "| layers | dx0/dt video (mm/s) | h twin (mm) | h twin ens. (mm) | seeds | z twin-lab | "
      "dx0/dt twin (mm/s) | drift twin (mm/s) | h eq16 (mm) | h exact (mm) | dx0/dt eq19 (mm/s) "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  EXPECT_NE(md.find(header), std::string::npos) << md;
  // Columns 10-14: h twin (first seed), the ensemble's mean +- se in mm, seeds, z, dx0/dt twin.
  const std::vector<std::string> run5 = {
      "run5", "ok",        "0.86", "3.204", "3.204", "52.8", "0.03", "8.65", "1.44", "0.99",
      "7.97", "7.97 +- 0", "3",    "-1.36", "-0.44", "8.93", "25",   "23.3", "-3.1"};
  EXPECT_EQ(table_row(md, "run5"), run5);
  const auto run6 = table_row(md, "run6");
  ASSERT_EQ(run6.size(), 19u);
  EXPECT_EQ(run6[10], "10.1");
  EXPECT_EQ(run6[11], "11 +- 0.577");
  EXPECT_EQ(run6[12], "3");
  EXPECT_EQ(run6[13], "4.09");
  const auto bad = table_row(md, "bad");
  ASSERT_EQ(bad.size(), 19u);
  for (std::size_t i = 2; i < bad.size(); ++i) EXPECT_EQ(bad[i], "-") << i;
  // The flat ensemble of run5 is named, run6's (sd 1 mm) is not.
  EXPECT_NE(md.find("No spread in the seed ensemble of run5: every seed gave the same h_eq"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("With the twin's seed-ensemble mean: |z| > 2 in 1 of 2 runs with a z"),
            std::string::npos);
  // The rest of the document is the N = 1 one.
  EXPECT_NE(md.find("## Twin against lab\n\nRuns with both: 2; mean relative error of h_eq "
                    "0.0548, rms 0.109. With"),
            std::string::npos);
}

TEST(DocumentEnsemble, SeedCountShowsUsableSeedsAndMissingStandardError) {
  auto j = results_ensemble();
  // One usable seed of three: no sd, no standard error (null), no z.
  auto& e = j["runs"][1]["twin"]["ensemble"];
  e["usable_seeds"] = 1;
  e["sd_m"] = nullptr;
  e["standard_error_m"] = nullptr;
  j["analysis"]["runs"][1]["twin_vs_lab_z"] = nullptr;
  const auto run6 = table_row(r::markdown_report(j, kFigures), "run6");
  ASSERT_EQ(run6.size(), 19u);
  EXPECT_EQ(run6[11], "11");
  EXPECT_EQ(run6[12], "3 (1 usable)");
  EXPECT_EQ(run6[13], "-");
  const auto csv = csv_lines(r::results_csv(j));
  ASSERT_EQ(csv.size(), 4u);
  const auto f = csv_fields(csv[2]);
  ASSERT_EQ(f.size(), 31u);
  EXPECT_EQ(std::vector<std::string>(f.begin() + 23, f.begin() + 30),
            (std::vector<std::string>{"3", "1", "1", "0.011", "", "", ""}));
}

TEST(DocumentEnsemble, HtmlCarriesTheEnsembleColumns) {
  const std::string html = r::html_report(results_ensemble(), kFigures, "/nonexistent");
  EXPECT_NE(html.find("<th> h twin ens. (mm) </th><th> seeds </th><th> z twin-lab </th>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<td> 11 +- 0.577 </td><td> 3 </td><td> 4.09 </td>"), std::string::npos);
  EXPECT_NE(html.find("|z| &gt; 2 in 1 of 2 runs"), std::string::npos);
}

TEST(DocumentEnsemble, CsvGainsEnsembleColumnsBeforeError) {
  const std::string csv = r::results_csv(results_ensemble());
  const auto lines = csv_lines(csv);
  ASSERT_EQ(lines.size(), 4u);
  // The N = 1 header with the ensemble's columns inserted before `error`.
  const std::string before = csv_lines(read_golden("document_n1.csv"))[0];
  const std::string head = before.substr(0, before.size() - std::string(",error").size());
  EXPECT_EQ(lines[0], head +
                          ",twin_seeds,twin_usable_seeds,twin_plateau_count,"
                          "thickness_twin_ensemble_mean_m,thickness_twin_ensemble_sd_m,"
                          "thickness_twin_ensemble_standard_error_m,twin_vs_lab_z,error");
  const auto run5 = csv_fields(lines[1]);
  const auto run6 = csv_fields(lines[2]);
  const auto bad = csv_fields(lines[3]);
  ASSERT_EQ(run5.size(), 31u);
  ASSERT_EQ(run6.size(), 31u);
  ASSERT_EQ(bad.size(), 31u);
  // precision 10: (7.97 - 8.65) / 0.5 = -1.36 (to rounding), 2.5 / 0.6110100927 = 4.0915854...
  EXPECT_EQ(std::vector<std::string>(run5.begin() + 23, run5.end()),
            (std::vector<std::string>{"3", "3", "3", "0.00797", "0", "0", "-1.36", "\"\""}));
  EXPECT_EQ(std::vector<std::string>(run6.begin() + 23, run6.begin() + 28),
            (std::vector<std::string>{"3", "3", "1", "0.011", "0.001"}));
  EXPECT_NEAR(std::stod(run6[28]), 0.001 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(std::stod(run6[29]), 4.0915854, 1e-6);  // 10 digits printed
  for (std::size_t i = 23; i < 30; ++i) EXPECT_EQ(bad[i], "") << i;
  // The columns of before keep their values.
  const auto old_run5 = csv_fields(csv_lines(read_golden("document_n1.csv"))[1]);
  EXPECT_EQ(std::vector<std::string>(run5.begin(), run5.begin() + 23),
            std::vector<std::string>(old_run5.begin(), old_run5.begin() + 23));
}

TEST(DocumentEnsemble, NoSpreadGivesTheSameCauseAtEveryFidelity) {
  // Since the presets' pose perturbation no fidelity is seed-inert by construction: the note
  // names the scene's independence of the seed, not a preset.
  auto j = results_ensemble();
  for (const char* fidelity : {"low", "default", "full"}) {
    j["settings"]["fidelity"] = fidelity;
    const std::string md = r::markdown_report(j, kFigures);
    EXPECT_NE(md.find("No spread in the seed ensemble of run5: every seed gave the same h_eq "
                      "(the twin's scene did not depend on supply.seed), so its standard error "
                      "is 0"),
              std::string::npos)
        << fidelity << "\n"
        << md;
    EXPECT_EQ(md.find("tank presets low and default"), std::string::npos) << fidelity;
  }
  // Two seeds differing in the last digit have a spread.
  j["runs"][0]["twin"]["ensemble"]["per_seed"][1]["equilibrium_thickness_m"] = 0.0079700001;
  EXPECT_EQ(r::markdown_report(j, kFigures).find("No spread"), std::string::npos);
}
