#include "report/document.hpp"

#include <cmath>
#include <sstream>

#include "core/csv.hpp"
#include "report/analysis.hpp"

namespace wavetank::report {
namespace {

// One column of the summary table: a header and a path into a per-run row of results.json.
struct Column {
  const char* header;
  std::vector<const char*> path;
  double scale;  // e.g. 1000 for m -> mm in the table
  int precision;
  bool ensemble_after = false;  // the seed ensemble's columns follow this one (when present)
};

const std::vector<Column>& summary_columns() {
  static const std::vector<Column> columns = {
      {"f (Hz)", {"waves", "frequency_hz"}, 1.0, 4},
      {"k array (rad/m)", {"waves", "wave_number_array_rad_per_m"}, 1.0, 4},
      {"k disp. (rad/m)", {"waves", "wave_number_dispersion_rad_per_m"}, 1.0, 4},
      {"H (mm)", {"waves", "wave_height_m"}, 1000.0, 3},
      {"Kr", {"waves", "reflection_coefficient"}, 1.0, 3},
      {"h video (mm)", {"thickness", "equilibrium_thickness_m"}, 1000.0, 3},
      {"layers", {"thickness", "layers"}, 1.0, 3},
      {"dx0/dt video (mm/s)", {"thickness", "boundary_speed_m_per_s"}, 1000.0, 3},
      {"h twin (mm)", {"twin", "equilibrium_thickness_m"}, 1000.0, 3, true},
      {"dx0/dt twin (mm/s)", {"twin", "boundary_speed_m_per_s"}, 1000.0, 3},
      {"drift twin (mm/s)", {"twin", "drift_speed_m_per_s"}, 1000.0, 3},
      {"h eq16 (mm)",
       {"theory", "predicted_with_lab_kc", "small_amplitude_thickness_m"},
       1000.0,
       3},
      {"h exact (mm)", {"theory", "predicted_with_lab_kc", "exact_thickness_m"}, 1000.0, 3},
      {"dx0/dt eq19 (mm/s)", {"theory", "boundary_speed_eq19_m_per_s"}, 1000.0, 3},
  };
  return columns;
}

const nlohmann::json* lookup(const nlohmann::json& row, const std::vector<const char*>& path) {
  const nlohmann::json* j = &row;
  for (const char* key : path) {
    if (!j->is_object() || !j->contains(key)) return nullptr;
    j = &(*j)[key];
  }
  return j;
}

// A number scaled and with `precision` significant digits, "-" when not a number.
std::string scaled(const nlohmann::json* v, double scale, int precision) {
  if (!v || !v->is_number()) return "-";
  std::ostringstream out;
  out.precision(precision);
  out << v->get<double>() * scale;
  return out.str();
}

std::string cell(const nlohmann::json& row, const Column& c) {
  return scaled(lookup(row, c.path), c.scale, c.precision);
}

// j[key] for a const object without the undefined behaviour of a missing key: null then.
const nlohmann::json& member(const nlohmann::json& j, const char* key) {
  static const nlohmann::json kNull;
  return j.is_object() && j.contains(key) ? j[key] : kNull;
}

// The twin's seed ensemble of a run row (`campaign --twin-seeds N`, N > 1), else null.
const nlohmann::json& ensemble_of(const nlohmann::json& row) {
  return member(member(row, "twin"), "ensemble");
}

bool any_ensemble(const nlohmann::json& results) {
  for (const auto& row : member(results, "runs")) {
    if (ensemble_of(row).is_object()) return true;
  }
  return false;
}

// The analysis row (analysis.runs[]) of a run, else null.
const nlohmann::json& analysis_row(const nlohmann::json& results, const nlohmann::json& row) {
  static const nlohmann::json kNull;
  const std::string id = row.value("id", std::string());
  for (const auto& a : member(member(results, "analysis"), "runs")) {
    if (a.value("id", std::string()) == id) return a;
  }
  return kNull;
}

constexpr const char* kEnsembleHeaders = " h twin ens. (mm) | seeds | z twin-lab |";

// The ensemble's cells of a run: mean +- standard error in mm (the precision of the twin's
// h column), the seed count (and the usable ones when fewer) and z against the lab.
std::string ensemble_cells(const nlohmann::json& results, const nlohmann::json& row) {
  const nlohmann::json& e = ensemble_of(row);
  const std::string z = scaled(&member(analysis_row(results, row), "twin_vs_lab_z"), 1.0, 3);
  if (!e.is_object()) return " - | - | " + z + " |";
  std::string mean = scaled(&member(e, "mean_m"), 1000.0, 3);
  if (member(e, "mean_m").is_number() && member(e, "standard_error_m").is_number())
    mean += " +- " + scaled(&member(e, "standard_error_m"), 1000.0, 3);
  const std::string seeds = scaled(&member(e, "seeds"), 1.0, 6);
  std::string count = seeds;
  if (member(e, "usable_seeds").is_number() && member(e, "seeds").is_number() &&
      e["usable_seeds"].get<double>() < e["seeds"].get<double>())
    count += " (" + scaled(&member(e, "usable_seeds"), 1.0, 6) + " usable)";
  return " " + mean + " | " + count + " | " + z + " |";
}

std::string num(const nlohmann::json& j, const char* key, int precision = 4) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number()) return "-";
  std::ostringstream out;
  out.precision(precision);
  out << j[key].get<double>();
  return out.str();
}

std::string interval(const nlohmann::json& j, const char* key, int precision = 3) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_array()) return "-";
  std::ostringstream out;
  out.precision(precision);
  out << "(" << j[key][0].get<double>() << ", " << j[key][1].get<double>() << ")";
  return out.str();
}

void regression_rows(std::ostringstream& md, const std::string& name, const nlohmann::json& fit) {
  if (fit.contains("error")) {
    md << "| " << name << " | " << fit.value("n", 0) << " | " << fit["error"].get<std::string>()
       << " | | | | | |\n";
    return;
  }
  md << "| " << name << " | " << fit.value("n", 0) << " | " << num(fit, "slope", 3) << " "
     << interval(fit, "slope_ci95") << " | " << num(fit, "intercept", 3) << " "
     << interval(fit, "intercept_ci95") << " | " << num(fit, "r2", 3) << " | "
     << num(fit, "f_statistic", 4) << " vs " << num(fit, "f_critical_99", 4) << " | "
     << num(fit, "kc_over_kr", 3) << " " << interval(fit, "kc_over_kr_ci95") << " |\n";
}

// Our regressions next to the paper's stated ones (src/report/paper.cpp).
void paper_rows(std::ostringstream& md, const nlohmann::json& analysis) {
  if (!analysis.contains("paper_comparison")) return;
  md << "\n### Side by side with the paper\n\n"
     << "| data | source | n | slope (95 % CI) | intercept (95 % CI) | F | K_c/K_r' (slope 2) | "
        "slope CIs overlap |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : analysis["paper_comparison"]) {
    const auto& p = r["paper"];
    md << "| " << r["data"].get<std::string>() << " | paper: " << p["source"].get<std::string>()
       << " | | " << (p["slope"].is_number() ? num(p, "slope", 3) + " " : std::string())
       << interval(p, "slope_ci95") << " | " << num(p, "intercept", 3) << " "
       << interval(p, "intercept_ci95") << " | " << num(p, "f_statistic", 4) << " | | |\n";
    if (r.contains("ours")) {
      const auto& o = r["ours"];
      md << "| | ours | " << o.value("n", 0) << " | " << num(o, "slope", 3) << " "
         << interval(o, "slope_ci95") << " | " << num(o, "intercept", 3) << " "
         << interval(o, "intercept_ci95") << " | " << num(o, "f_statistic", 4) << " (crit "
         << num(o, "f_critical_99", 4) << ") | " << num(o, "kc_over_kr", 3) << " "
         << interval(o, "kc_over_kr_ci95") << " | "
         << (r.value("slope_ci_overlap", false) ? "yes" : "no") << " |\n";
    } else {
      md << "| | ours | | " << r.value("ours_missing", std::string()) << " | | | | |\n";
    }
  }
  md << "\nThe paper's quoted critical value 16.26 for its tank fit is F(0.99; 1, 5); with n - 2 "
        "= 6 degrees of freedom it is 13.75. Its tank intercept is not on the same footing as "
        "its DEM intercepts; ours are all the intercepts of y = log10(k h) on x = log10(S D') "
        "(log10 K_c/K_r' when the slope is 2).\n\n";
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A small Markdown-to-HTML pass for what markdown_report writes: headings, tables, lists,
// paragraphs, images (embedded) and inline code.
std::string inline_html(const std::string& text) {
  std::string e = html_escape(text);
  std::string out;
  bool code = false;
  for (char c : e) {
    if (c == '`') {
      out += code ? "</code>" : "<code>";
      code = !code;
    } else {
      out += c;
    }
  }
  if (code) out += "</code>";
  return out;
}

}  // namespace

std::string base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string markdown_report(const nlohmann::json& results, const std::vector<Figure>& figures) {
  std::ostringstream md;
  md << "# wavetank campaign report\n\n";
  const auto& settings = results["settings"];
  md << "Input `" << settings.value("input_dir", std::string("?")) << "`, fidelity `"
     << settings.value("fidelity", std::string("?")) << "`, wavetank "
     << settings.value("version", std::string("?")) << ", " << results["runs"].size() << " runs ("
     << results.value("broken_runs", nlohmann::json::array()).size() << " broken), wall time "
     << num(results, "wall_s", 3) << " s.\n\n";
  // The seed ensemble's columns only with one (N = 1 keeps the table of before).
  const bool ensemble = any_ensemble(results);
  md << "## Summary\n\n| run | status |";
  for (const auto& c : summary_columns()) {
    md << " " << c.header << " |";
    if (ensemble && c.ensemble_after) md << kEnsembleHeaders;
  }
  md << "\n|---|---|";
  for (std::size_t i = 0; i < summary_columns().size(); ++i) md << "---|";
  if (ensemble) md << "---|---|---|";
  md << "\n";
  for (const auto& row : results["runs"]) {
    md << "| " << row["id"].get<std::string>() << " | " << row.value("status", std::string("?"))
       << " |";
    for (const auto& c : summary_columns()) {
      md << " " << cell(row, c) << " |";
      if (ensemble && c.ensemble_after) md << ensemble_cells(results, row);
    }
    md << "\n";
  }
  md << "\nh eq16 and h exact use K_c/K_r' from the lab's slope-2 fit ("
     << num(member(member(results, "analysis"), "kc_over_kr"), "lab", 4) << ", "
     << member(member(results, "analysis"), "kc_over_kr").value("lab_source", std::string())
     << "). "
     << "Negative boundary speeds move upwave.";
  std::string unfitted;
  for (const auto& row : member(member(results, "analysis"), "runs")) {
    if (row.contains("twin") && !row["twin"].value("in_regression", true))
      unfitted += (unfitted.empty() ? "" : ", ") + row["id"].get<std::string>();
  }
  if (!unfitted.empty()) {
    md << " Twin runs without a plateau (equilibrium not reached within the fidelity's duration) "
          "are shown but not fitted: "
       << unfitted << ".";
  }
  // The twin runs that went on past their sized duration to their plateau (run.max_duration_s).
  std::string extended;
  for (const auto& row : results["runs"]) {
    const nlohmann::json& twin = member(row, "twin");
    const nlohmann::json& added = member(member(twin, "plateau"), "extensions");
    const int windows = added.is_number_integer() ? added.get<int>() : 0;
    if (windows <= 0) continue;
    std::ostringstream one;
    one << row["id"].get<std::string>() << " (+" << windows << " to " << num(twin, "simulated_s", 4)
        << " s)";
    extended += (extended.empty() ? "" : ", ") + one.str();
  }
  if (!extended.empty()) {
    md << " Twin runs that went on past their sized duration, a plateau window at a time, to "
          "reach their plateau or their maximum (docs/twin.md \"Runs to the plateau\"): "
       << extended << ".";
  }
  if (ensemble) {
    md << " h twin ens. is the mean +- standard error of the twin's h_eq over the usable seeds of "
          "its seed ensemble (`--twin-seeds`), the h_eq the analysis uses; the other twin columns "
          "are the first seed's. z twin-lab = (h_twin - h_lab) / sqrt(se_twin^2 + sd_lab^2), "
          "sd_lab the video's spatial sd (docs/campaign.md).";
    std::string flat;
    for (const auto& row : results["runs"]) {
      if (ensemble_without_spread(ensemble_of(row)))
        flat += (flat.empty() ? "" : ", ") + row["id"].get<std::string>();
    }
    if (!flat.empty()) {
      md << " No spread in the seed ensemble of " << flat
         << ": every seed gave the same h_eq (the twin's scene did not depend on supply.seed), "
            "so its standard error is 0 and z holds the lab's spread only.";
    }
  }
  md << "\n\n";
  md << "## Regression of log10(h') on log10(S D')\n\n"
     << "x = log10(A k^2 D) with the measured incident amplitude A and wave number k and the floe "
        "size D; "
     << "y = log10(k h). CIs are 95 % (Student t, n - 2); F against F(1, n - 2) at 99 %; K_c/K_r' "
        "from the fit with "
     << "the slope fixed at 2.\n\n"
     << "| data | n | slope (95 % CI) | intercept (95 % CI) | r2 | F vs F crit 99 % | K_c/K_r' (95 "
        "% CI) |\n"
     << "|---|---|---|---|---|---|---|\n";
  const auto& regressions = member(member(results, "analysis"), "regressions");
  for (auto it = regressions.begin(); it != regressions.end(); ++it) {
    if (it.key() == "field" && it.value().is_object()) {
      const std::string label = it.value().contains("label")
                                    ? " (" + it.value()["label"].get<std::string>() + ")"
                                    : std::string();
      if (it.value().contains("slope")) regression_rows(md, "field (all)" + label, it.value());
      if (it.value().contains("groups")) {
        for (auto g = it.value()["groups"].begin(); g != it.value()["groups"].end(); ++g) {
          regression_rows(md, "field " + g.key() + label, g.value());
        }
      }
      continue;
    }
    regression_rows(md, it.key(), it.value());
  }
  if (regressions.contains("field") && regressions["field"].contains("table")) {
    const auto& field = regressions["field"];
    md << "\nField table: `" << field["table"].get<std::string>() << "` ("
       << (field.value("source", std::string()) == "default"
               ? std::string("the shipped table, picked up by default; `--field FILE` overrides")
               : std::string("`--field`"))
       << ")."
       << (field.contains("cases_at_plateau")
               ? " " + std::to_string(field["cases_at_plateau"].get<int>()) + " of " +
                     std::to_string(field["points"].size()) +
                     " cases reached the twin's plateau (all are fitted)."
               : std::string())
       << (field.value("label", std::string()) == kReducedFieldLabel
               ? " **Reduced field preset**: closed-cover strips and runs sized from the theory "
                 "(docs/twin.md \"Field cases, reduced preset\"), not the paper's 600 m x "
                 "4800-12000 s drift-in runs; read the field rows with that in mind."
               : std::string())
       << "\n";
  }
  paper_rows(md, results["analysis"]);
  const auto& forms = member(member(results, "analysis"), "form_fits_lab");
  if (!forms.empty()) {
    md << "## Which form of the theory fits the lab runs\n\nEach form fitted with one constant "
          "K_c/K_r' "
       << "(least squares in log10 h'):\n\n| form | K_c/K_r' | rms log10 residual "
          "|\n|---|---|---|\n";
    for (auto it = forms.begin(); it != forms.end(); ++it) {
      md << "| " << it.key() << " | " << num(it.value(), "kc_over_kr", 4) << " | "
         << num(it.value(), "rms_log10_residual", 4) << " |\n";
    }
    md << "\nBest: `" << results["analysis"].value("best_form_lab", std::string("-")) << "`.\n\n";
  }
  const auto& tvl = member(member(results, "analysis"), "twin_vs_lab");
  md << "## Twin against lab\n\nRuns with both: " << tvl.value("n", 0)
     << "; mean relative error of h_eq " << num(tvl, "mean_relative_error", 3) << ", rms "
     << num(tvl, "rms_relative_error", 3) << ".";
  if (tvl.contains("n_z")) {
    md << " With the twin's seed-ensemble mean: |z| > 2 in " << tvl.value("n_abs_z_above_2", 0)
       << " of " << tvl.value("n_z", 0)
       << " runs with a z (a disagreement beyond what the twin's standard error and the video's "
          "spread explain).";
  }
  md << "\n\n";
  if (results.contains("broken_runs") && !results["broken_runs"].empty()) {
    md << "## Broken runs\n\n";
    for (const auto& b : results["broken_runs"]) {
      md << "- `" << b["id"].get<std::string>() << "`: " << b["error"].get<std::string>() << "\n";
    }
    md << "\n";
  }
  if (results.contains("warnings") && !results["warnings"].empty()) {
    md << "## Warnings\n\n";
    for (const auto& w : results["warnings"]) md << "- " << w.get<std::string>() << "\n";
    md << "\n";
  }
  md << "## Figures\n\n";
  for (const auto& f : figures)
    md << "![" << f.caption << "](" << f.file << ")\n\n*" << f.caption << "*\n\n";
  return md.str();
}

std::string html_report(const nlohmann::json& results, const std::vector<Figure>& figures,
                        const std::string& out_dir) {
  const std::string md = markdown_report(results, figures);
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>wavetank "
          "campaign report</title>\n"
       << "<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 "
          "1em;color:#222}"
       << "table{border-collapse:collapse;font-size:0.85em;margin:1em 0}td,th{border:1px solid "
          "#bbb;padding:3px 6px;text-align:right}"
       << "td:first-child,th:first-child{text-align:left}th{background:#eef}img{max-width:100%;"
          "border:1px solid #ddd}"
       << "code{background:#f4f4f4;padding:0 "
          "3px}figcaption{font-style:italic;margin-bottom:2em}</style></head><body>\n";
  std::istringstream in(md);
  std::string line;
  bool in_table = false, in_list = false, header_row = false;
  while (std::getline(in, line)) {
    const bool table_line = !line.empty() && line[0] == '|';
    if (in_table && !table_line) {
      html << "</table>\n";
      in_table = false;
    }
    if (in_list && line.rfind("- ", 0) != 0) {
      html << "</ul>\n";
      in_list = false;
    }
    if (table_line) {
      if (line.find("|---") == 0) continue;
      if (!in_table) {
        html << "<table>\n";
        in_table = true;
        header_row = true;
      }
      html << "<tr>";
      std::string cell_text;
      std::istringstream cells(line.substr(1));
      while (std::getline(cells, cell_text, '|')) {
        html << (header_row ? "<th>" : "<td>") << inline_html(cell_text)
             << (header_row ? "</th>" : "</td>");
      }
      html << "</tr>\n";
      header_row = false;
    } else if (line.rfind("## ", 0) == 0) {
      html << "<h2>" << inline_html(line.substr(3)) << "</h2>\n";
    } else if (line.rfind("# ", 0) == 0) {
      html << "<h1>" << inline_html(line.substr(2)) << "</h1>\n";
    } else if (line.rfind("- ", 0) == 0) {
      if (!in_list) html << "<ul>\n";
      in_list = true;
      html << "<li>" << inline_html(line.substr(2)) << "</li>\n";
    } else if (line.rfind("![", 0) == 0) {
      const auto open = line.find("](");
      const std::string caption = line.substr(2, open - 2);
      const std::string file = line.substr(open + 2, line.size() - open - 3);
      std::string data;
      try {
        data = read_file_text(out_dir + "/" + file);
      } catch (const std::exception&) {
      }
      html << "<figure><img alt=\"" << html_escape(caption) << "\" src=\"data:image/png;base64,"
           << base64(data) << "\"><figcaption>" << inline_html(caption)
           << "</figcaption></figure>\n";
    } else if (line.size() > 2 && line.front() == '*' && line.back() == '*') {
      continue;  // the caption line of a figure: already in <figcaption>
    } else if (!line.empty()) {
      html << "<p>" << inline_html(line) << "</p>\n";
    }
  }
  if (in_table) html << "</table>\n";
  if (in_list) html << "</ul>\n";
  html << "</body></html>\n";
  return html.str();
}

std::string results_csv(const nlohmann::json& results) {
  std::ostringstream csv;
  csv.precision(10);
  csv << "run_id,status";
  static const std::vector<std::pair<const char*, std::vector<const char*>>> fields = {
      {"frequency_hz", {"waves", "frequency_hz"}},
      {"wave_number_rad_per_m", {"waves", "wave_number_rad_per_m"}},
      {"wave_number_array_rad_per_m", {"waves", "wave_number_array_rad_per_m"}},
      {"wave_number_dispersion_rad_per_m", {"waves", "wave_number_dispersion_rad_per_m"}},
      {"wave_height_m", {"waves", "wave_height_m"}},
      {"amplitude_m", {"waves", "amplitude_m"}},
      {"reflection_coefficient", {"waves", "reflection_coefficient"}},
      {"steepness_ak", {"waves", "steepness_ak"}},
      {"sd_prime", {"theory", "sd_prime"}},
      {"thickness_video_m", {"thickness", "equilibrium_thickness_m"}},
      {"thickness_video_sd_m", {"thickness", "equilibrium_thickness_sd_m"}},
      {"layers_video", {"thickness", "layers"}},
      {"boundary_speed_video_m_per_s", {"thickness", "boundary_speed_m_per_s"}},
      {"thickness_twin_m", {"twin", "equilibrium_thickness_m"}},
      {"boundary_speed_twin_m_per_s", {"twin", "boundary_speed_m_per_s"}},
      {"drift_speed_twin_m_per_s", {"twin", "drift_speed_m_per_s"}},
      {"thickness_eq16_m", {"theory", "predicted_with_lab_kc", "small_amplitude_thickness_m"}},
      {"thickness_truncated_m", {"theory", "predicted_with_lab_kc", "truncated_thickness_m"}},
      {"thickness_exact_m", {"theory", "predicted_with_lab_kc", "exact_thickness_m"}},
      {"thickness_exact_twin_kc_m", {"theory", "predicted_with_twin_kc", "exact_thickness_m"}},
      {"boundary_speed_eq19_m_per_s", {"theory", "boundary_speed_eq19_m_per_s"}},
  };
  // The seed ensemble's columns only with one (N = 1 keeps the columns of before).
  static const std::vector<std::pair<const char*, const char*>> ensemble_fields = {
      {"twin_seeds", "seeds"},
      {"twin_usable_seeds", "usable_seeds"},
      {"twin_plateau_count", "plateau_count"},
      {"thickness_twin_ensemble_mean_m", "mean_m"},
      {"thickness_twin_ensemble_sd_m", "sd_m"},
      {"thickness_twin_ensemble_standard_error_m", "standard_error_m"},
  };
  const bool ensemble = any_ensemble(results);
  for (const auto& f : fields) csv << "," << f.first;
  if (ensemble) {
    for (const auto& f : ensemble_fields) csv << "," << f.first;
    csv << ",twin_vs_lab_z";
  }
  csv << ",error\n";
  // A number cell (empty when the value is missing or not a number).
  auto number_cell = [&csv](const nlohmann::json* v) {
    csv << ",";
    if (v && v->is_number()) csv << v->get<double>();
  };
  for (const auto& row : results["runs"]) {
    csv << row["id"].get<std::string>() << "," << row.value("status", std::string());
    for (const auto& f : fields) number_cell(lookup(row, f.second));
    if (ensemble) {
      for (const auto& f : ensemble_fields) number_cell(&member(ensemble_of(row), f.second));
      number_cell(&member(analysis_row(results, row), "twin_vs_lab_z"));
    }
    std::string error;
    if (row.contains("errors")) {
      for (const auto& e : row["errors"])
        error += (error.empty() ? "" : "; ") + e.get<std::string>();
    }
    for (char& c : error) {
      if (c == '"') c = '\'';
    }
    csv << ",\"" << error << "\"\n";
  }
  return csv.str();
}

}  // namespace wavetank::report
