#pragma once
// The campaign report: report.md (figures linked) and a self-contained report.html (figures
// embedded as base64 data URIs), plus results.csv with one row per run.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace wavetank::report {

struct Figure {
  std::string file;  // relative to the output directory, e.g. "figures/regression.png"
  std::string caption;
};

/// The label of a field table from the reduced field preset (sample_data/field_reduced/):
/// the report marks it so nobody mistakes it for the paper's full-scale runs.
inline constexpr const char* kReducedFieldLabel = "reduced field preset";

/// Markdown report from the campaign's results JSON and its figures.
std::string markdown_report(const nlohmann::json& results, const std::vector<Figure>& figures);

/// HTML from the same content, figures embedded; `out_dir` is where the figure files are.
std::string html_report(const nlohmann::json& results, const std::vector<Figure>& figures,
                        const std::string& out_dir);

/// results.csv: one row per run with the numbers of the summary table.
std::string results_csv(const nlohmann::json& results);

/// Base64 of a byte string (RFC 4648), for data URIs.
std::string base64(const std::string& bytes);

}  // namespace wavetank::report
