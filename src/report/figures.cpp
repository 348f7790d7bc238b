#include "report/figures.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/csv.hpp"
#include "core/gnuplot.hpp"
#include "theory/regression.hpp"

namespace wavetank::report {
namespace {

// A record panel shows at most this many channels and points per channel: enough to see
// the envelope and the window, small enough for a quick figure.
constexpr std::size_t kPlotChannels = 3;
constexpr std::size_t kPlotPointsPerChannel = 4000;
// An empty panel: gnuplot refuses "plot NaN" without ranges ("all points y value undefined"),
// e.g. a run whose video and twin found no boundary in any period.
constexpr const char* kEmptyPlot = "plot [0:1][0:1] NaN notitle\n";

// The points of `source` (lab, twin) that are in its regression (`fitted`) or left out of it
// (`!fitted`, e.g. a twin run without a plateau).
std::string points_block(const nlohmann::json& runs, const char* source, bool fitted = true) {
  std::ostringstream out;
  out.precision(10);
  for (const auto& r : runs) {
    if (!r.contains(source)) continue;
    const auto& p = r[source];
    if (p.value("in_regression", true) != fitted) continue;
    out << p["x"].get<double>() << " " << p["y"].get<double>() << " " << p["sigma_x"].get<double>()
        << " " << p["sigma_y"].get<double>() << " \"" << r["id"].get<std::string>() << "\"\n";
  }
  return out.str();
}

// True when j[object] holds at least one numeric (t, v) pair (null values are periods
// without a measurement: a series of nulls has nothing to plot).
bool has_series(const nlohmann::json& j, const char* object, const char* t, const char* v) {
  if (!(j.is_object() && j.contains(object) && j[object].is_object() && j[object].contains(t) &&
        j[object].contains(v) && j[object][t].is_array() && j[object][v].is_array())) {
    return false;
  }
  const auto& ts = j[object][t];
  const auto& vs = j[object][v];
  for (std::size_t i = 0; i < ts.size() && i < vs.size(); ++i) {
    if (ts[i].is_number() && vs[i].is_number()) return true;
  }
  return false;
}

std::string series_block(const nlohmann::json& j, const char* object, const char* t,
                         const char* v) {
  std::ostringstream out;
  out.precision(10);
  const auto& ts = j[object][t];
  const auto& vs = j[object][v];
  for (std::size_t i = 0; i < ts.size() && i < vs.size(); ++i) {
    if (ts[i].is_number() && vs[i].is_number())
      out << ts[i].get<double>() << " " << vs[i].get<double>() << "\n";
  }
  return out.str();
}

}  // namespace

void draw_regression(const nlohmann::json& analysis, const std::string& png_path) {
  const auto& runs = analysis["runs"];
  std::vector<PlotFile> files = {{"lab.dat", points_block(runs, "lab")},
                                 {"twin.dat", points_block(runs, "twin")},
                                 {"twin_out.dat", points_block(runs, "twin", false)}};
  std::ostringstream gp;
  gp << "set xlabel \"log_{10}(S D') = log_{10}(A k^2 D)\"\nset ylabel \"log_{10}(h') = log_{10}(k "
        "h)\"\n"
     << "set key top left box opaque\nset grid\nset title 'Equilibrium thickness against S "
        "D^{\\047} (Dai et al. 2004, eq 16)'\n";
  std::vector<std::string> plots;
  const auto& lab = analysis["regressions"]["lab"];
  double xmin = 1e9, xmax = -1e9;
  for (const auto& r : runs) {
    for (const char* s : {"lab", "twin"}) {
      if (r.contains(s)) {
        xmin = std::min(xmin, r[s]["x"].get<double>());
        xmax = std::max(xmax, r[s]["x"].get<double>());
      }
    }
  }
  // The field table's points (campaign field_fit_json), one block per group.
  const auto& field = analysis["regressions"].contains("field") ? analysis["regressions"]["field"]
                                                                : nlohmann::json();
  std::vector<std::pair<std::string, std::string>> field_blocks;  // (group, points)
  if (field.is_object() && field.contains("points")) {
    for (const auto& p : field["points"]) {
      const std::string group = p.value("group", std::string());
      auto it = std::find_if(field_blocks.begin(), field_blocks.end(),
                             [&](const auto& b) { return b.first == group; });
      if (it == field_blocks.end()) it = field_blocks.insert(field_blocks.end(), {group, ""});
      std::ostringstream line;
      line.precision(10);
      line << p["x"].get<double>() << " " << p["y"].get<double>() << "\n";
      it->second += line.str();
      xmin = std::min(xmin, p["x"].get<double>());
      xmax = std::max(xmax, p["x"].get<double>());
    }
  }
  if (xmin > xmax) {
    xmin = -3;
    xmax = 0;
  }
  const double pad = 0.1 * std::max(0.2, xmax - xmin);
  gp << "set xrange [" << xmin - pad << ":" << xmax + pad << "]\n";
  if (lab.contains("slope")) {
    // 95 % confidence band of the mean response: y_hat +- t s sqrt(1/n + (x - mean x)^2 / Sxx),
    // rebuilt from the lab points.
    std::vector<double> x, y;
    for (const auto& r : runs) {
      if (r.contains("lab")) {
        x.push_back(r["lab"]["x"]);
        y.push_back(r["lab"]["y"]);
      }
    }
    const double n = x.size();
    double mx = 0.0;
    for (double v : x) mx += v / n;
    double sxx = 0.0;
    for (double v : x) sxx += (v - mx) * (v - mx);
    const double half_t = (lab["slope_ci95"][1].get<double>() - lab["slope"].get<double>()) *
                          std::sqrt(sxx);  // = t * s
    std::ostringstream band;
    for (int i = 0; i <= 100; ++i) {
      const double xv = xmin - pad + (xmax - xmin + 2 * pad) * i / 100.0;
      const double yv = lab["intercept"].get<double>() + lab["slope"].get<double>() * xv;
      const double w = half_t * std::sqrt(1.0 / n + (xv - mx) * (xv - mx) / sxx);
      band << xv << " " << yv - w << " " << yv + w << " " << yv << "\n";
    }
    files.push_back({"band.dat", band.str()});
    plots.push_back(
        "'band.dat' using 1:2:3 with filledcurves lc rgb '#cfe2f3' title 'lab fit, 95% CI'");
    std::ostringstream fit_title;
    fit_title.precision(3);
    fit_title << "lab fit: slope " << lab["slope"].get<double>() << ", intercept "
              << lab["intercept"].get<double>();
    plots.push_back("'band.dat' using 1:4 with lines lw 2 lc rgb '#1f77b4' title '" +
                    fit_title.str() + "'");
    std::ostringstream two;
    two.precision(3);
    two << "slope 2: K_c/K_r' = " << lab["kc_over_kr"].get<double>();
    gp << "fixed(x) = " << lab["fixed_slope_intercept"].get<double>() << " + 2*x\n";
    plots.push_back("fixed(x) with lines dt 2 lw 2 lc rgb '#555555' title \"" + two.str() + "\"");
  }
  if (!files[0].content.empty()) {
    plots.push_back(
        "'lab.dat' using 1:2:3:4 with xyerrorbars pt 7 ps 1.3 lc rgb '#d62728' title 'lab "
        "(video)'");
    plots.push_back("'lab.dat' using 1:2:5 with labels offset 1.2,0.8 font ',8' notitle");
  }
  if (!files[1].content.empty()) {
    plots.push_back(
        "'twin.dat' using 1:2:3:4 with xyerrorbars pt 5 ps 1.2 lc rgb '#2ca02c' title 'twin "
        "(DEM)'");
  }
  if (!files[2].content.empty()) {
    plots.push_back(
        "'twin_out.dat' using 1:2 with points pt 4 ps 1.2 lc rgb '#2ca02c' title 'twin, no "
        "plateau (not fitted)'");
  }
  const std::string field_label =
      field.is_object() ? field.value("label", std::string("field")) : std::string();
  static const char* kFieldStyles[] = {"pt 9 ps 1.2 lc rgb '#9467bd'",
                                       "pt 11 ps 1.2 lc rgb '#ff7f0e'",
                                       "pt 13 ps 1.2 lc rgb '#8c564b'"};
  for (std::size_t i = 0; i < field_blocks.size(); ++i) {
    const std::string file = "field_" + std::to_string(i) + ".dat";
    files.push_back({file, field_blocks[i].second});
    const std::string group = field_blocks[i].first.empty() ? "" : ", " + field_blocks[i].first;
    plots.push_back("'" + file + "' using 1:2 with points " + kFieldStyles[i % 3] + " title '" +
                    gnuplot_quote(field_label + group) + "'");
  }
  if (plots.empty()) plots.push_back("NaN notitle");
  gp << "plot ";
  for (std::size_t i = 0; i < plots.size(); ++i) gp << (i ? ", \\\n     " : "") << plots[i];
  gp << "\n";
  render_png(gp.str(), files, png_path);
}

void draw_run(const RunRecord& run, const std::string& png_path, std::size_t csv_threads) {
  std::vector<PlotFile> files;
  std::ostringstream gp;
  gp << "set multiplot layout 3,1 title 'run " << gnuplot_quote(run.id) << "'\nset grid\n";
  // (a) transducer records, straight from the CSV, decimated.
  std::string records;
  std::vector<std::string> names;
  if (!run.transducer_file.empty()) {
    try {
      {
        CsvOptions csv;
        csv.threads = csv_threads;
        CsvTable t = read_csv(run.transducer_file, csv);
        const std::size_t stride = std::max<std::size_t>(1, t.rows() / kPlotPointsPerChannel);
        const auto& time = t.numeric[0];
        std::ostringstream out;
        for (std::size_t c = 1; c < t.header.size() && c <= kPlotChannels; ++c) {
          double mean = 0.0;
          for (double v : t.numeric[c]) mean += v / t.rows();
          for (std::size_t i = 0; i < t.rows(); i += stride)
            out << time[i] << " " << t.numeric[c][i] - mean << "\n";
          out << "\n\n";
          names.push_back(t.header[c]);
        }
        records = out.str();
      }
    } catch (const std::exception&) {
      records.clear();
    }
  }
  gp << "set xlabel 'time (s)'\nset ylabel 'record minus mean'\nset key outside right\n";
  if (run.waves.is_object() && run.waves.contains("window_s") && run.waves["window_s"].is_array()) {
    gp << "set arrow 1 from " << run.waves["window_s"][0].get<double>() << ", graph 0 to "
       << run.waves["window_s"][0].get<double>() << ", graph 1 nohead lc rgb 'black' dt 2\n";
    gp << "set arrow 2 from " << run.waves["window_s"][1].get<double>() << ", graph 0 to "
       << run.waves["window_s"][1].get<double>() << ", graph 1 nohead lc rgb 'black' dt 2\n";
  }
  if (!records.empty()) {
    files.push_back({"records.dat", records});
    gp << "plot ";
    for (std::size_t i = 0; i < names.size(); ++i) {
      gp << (i ? ", " : "") << "'records.dat' index " << i << " using 1:2 with lines title '"
         << gnuplot_quote(names[i]) << "'";
    }
    gp << "\n";
  } else {
    gp << "set label 1 'no transducer record' at graph 0.4, 0.5\n"
       << kEmptyPlot << "unset label 1\n";
  }
  gp << "unset arrow 1\nunset arrow 2\n";
  // (b) thickness history, (c) boundary position.
  auto panel = [&](const char* object, const char* t, const char* v, const char* ylabel,
                   double scale) {
    std::vector<std::string> plots;
    for (auto [label, j, colour] : {std::tuple{"video", &run.thickness, "#d62728"},
                                    std::tuple{"twin", &run.twin, "#2ca02c"}}) {
      if (!has_series(*j, object, t, v)) continue;
      const std::string name = std::string(label) + "_" + object + ".dat";
      files.push_back({name, series_block(*j, object, t, v)});
      plots.push_back("'" + name + "' using 1:($2*" + std::to_string(scale) +
                      ") with linespoints pt 7 ps 0.5 lc rgb '" + colour + "' title '" + label +
                      "'");
    }
    gp << "set ylabel '" << ylabel << "'\n";
    if (plots.empty()) {
      gp << "set label 1 'no data' at graph 0.45, 0.5\n" << kEmptyPlot << "unset label 1\n";
      return;
    }
    gp << "plot ";
    for (std::size_t i = 0; i < plots.size(); ++i) gp << (i ? ", " : "") << plots[i];
    gp << "\n";
  };
  panel("thickness_history", "t_s", "h_m", "plateau thickness (mm)", 1000.0);
  panel("boundary", "t_s", "x0_m", "boundary x_0 (m)", 1.0);
  gp << "unset multiplot\n";
  render_png(gp.str(), files, png_path, {1000, 900});
}

void draw_twin_vs_lab(const nlohmann::json& analysis, const std::string& png_path) {
  std::ostringstream data;
  double hi = 0.0;
  for (const auto& r : analysis["runs"]) {
    if (!r.contains("lab") || !r.contains("twin")) continue;
    const double lab = r["lab"]["thickness_m"].get<double>() * 1000.0;
    const double twin = r["twin"]["thickness_m"].get<double>() * 1000.0;
    hi = std::max({hi, lab, twin});
    data << lab << " " << twin << " \"" << r["id"].get<std::string>() << "\"\n";
  }
  std::ostringstream gp;
  gp << "set xlabel 'lab (video) h_{eq} (mm)'\nset ylabel 'twin h_{eq} (mm)'\nset grid\nset key "
        "top left box opaque\n"
     << "set title 'Digital twin against the tank'\n";
  if (data.str().empty()) {
    gp << "set label 1 'no run has both a lab and a twin thickness' at graph 0.2, 0.5\nplot "
          "[0:1][0:1] NaN notitle\n";
    render_png(gp.str(), {}, png_path, {700, 600});
    return;
  }
  const double top = 1.15 * hi;
  gp << "set xrange [0:" << top << "]\nset yrange [0:" << top << "]\n"
     << "plot x with lines dt 2 lc rgb '#555555' title '1:1', "
     << "'h.dat' using 1:2 with points pt 7 ps 1.5 lc rgb '#2ca02c' title 'runs', "
     << "'h.dat' using 1:2:3 with labels offset 1.5,0.6 font ',8' notitle\n";
  render_png(gp.str(), {{"h.dat", data.str()}}, png_path, {700, 600});
}

}  // namespace wavetank::report
