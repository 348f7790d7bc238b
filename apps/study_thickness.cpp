// wavetank study thickness: error against run time of the video measurement for stride and
// resolution (column step) choices, on one synthetic video with known truth. CSV + PNG.

#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/gnuplot.hpp"
#include "core/output.hpp"
#include "video_plugin.hpp"

namespace wavetank::app {
namespace {

struct StudyArgs {
  std::string out = "study_thickness";
  std::vector<int> strides{1, 2, 4, 8};
  std::vector<double> column_steps_px{2, 4, 8, 16};
  double duration_s = 30.0;
  int repeats = 3;  // median of this many timings per setting
};

nlohmann::json run(const StudyArgs& a) {
  namespace fs = std::filesystem;
  if (a.repeats < 1) throw InputError("", "--repeats", "expected >= 1");
  ensure_directory(a.out);
  video::SynthVideoSpec spec;
  spec.width_px = 960;
  spec.height_px = 420;
  spec.fps = 12.0;
  spec.jpeg_quality = 90;
  spec.duration_s = a.duration_s;
  spec.view_centre_x_m = spec.barrier_x_m - 0.4 * spec.view_width_m;
  const std::string video_path = (fs::path(a.out) / "side_window.avi").string();
  const std::string camera_path = (fs::path(a.out) / "side_camera.yaml").string();
  const auto truth = video_plugin().render_synthetic_video(spec, video_path, camera_path);
  video::VideoInputs in;
  in.video_path = video_path;
  in.camera_path = camera_path;
  in.floe_thickness_m = spec.floe_thickness_m;
  in.concentration = spec.concentration;
  in.barrier_x_m = spec.barrier_x_m;
  in.frequency_hz = spec.frequency_hz;
  std::ostringstream csv;
  csv << "stride,column_step_px,wall_s,frames,h_m,h_error_m,speed_m_per_s,speed_rel_error\n";
  nlohmann::json rows = nlohmann::json::array();
  std::ostringstream dat;
  for (double step : a.column_steps_px) {
    for (int stride : a.strides) {
      video::ThicknessOptions o;
      o.stride = stride;
      o.column_step_px = step;
      std::vector<double> walls;
      nlohmann::json r;
      for (int k = 0; k < a.repeats; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        r = video_plugin().measure_video(in, o);
        walls.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      std::sort(walls.begin(), walls.end());
      const double wall = walls[walls.size() / 2];
      const double h = r["equilibrium_thickness_m"];
      const double he = std::abs(h - spec.equilibrium_thickness_m);
      const double v =
          r["boundary_speed_m_per_s"].is_number() ? r["boundary_speed_m_per_s"].get<double>() : NAN;
      const double ve = std::abs(v / spec.boundary_speed_m_per_s - 1.0);
      csv << stride << "," << step << "," << wall << "," << r["frames"] << "," << h << "," << he
          << "," << v << "," << ve << "\n";
      dat << wall << " " << he << " " << ve << " " << stride << " " << step << "\n";
      rows.push_back({{"stride", stride},
                      {"column_step_px", step},
                      {"wall_s", wall},
                      {"frames", r["frames"]},
                      {"h_error_m", he},
                      {"speed_rel_error", ve}});
    }
  }
  const std::string csv_path = (fs::path(a.out) / "study_thickness.csv").string();
  write_text_atomic(csv_path, csv.str());
  nlohmann::json warnings = nlohmann::json::array();
  std::string png_path;
  if (gnuplot_available()) {
    png_path = (fs::path(a.out) / "study_thickness.png").string();
    render_png(
        "set logscale xy\nset xlabel 'wall time (s)'\nset ylabel 'error'\nset key top right\n"
        "plot 'study.dat' using 1:2 with points pt 7 title '|h - h_{true}| (m)', "
        "'study.dat' using 1:3 with points pt 5 title '|dx0/dt| relative error'",
        {{"study.dat", dat.str()}}, png_path);
  } else {
    warnings.push_back("gnuplot not found: no PNG");
  }
  nlohmann::json j;
  j["truth"] = truth;
  j["rows"] = rows;
  j["csv"] = csv_path;
  j["png"] = png_path;
  j["warnings"] = warnings;
  return j;
}

}  // namespace

void register_study_thickness(CLI::App& study, AppState& /*state*/) {
  auto* sub = study.add_subcommand(
      "thickness", "video measurement: error against run time for stride and resolution");
  auto args = std::make_shared<StudyArgs>();
  auto common = std::make_shared<CommonOptions>();
  add_common_options(*sub, *common);
  sub->add_option("--out", args->out, "output directory")->capture_default_str();
  sub->add_option("--strides", args->strides, "frame strides to try");
  sub->add_option("--column-steps-px", args->column_steps_px, "column steps (px) to try");
  sub->add_option("--duration-s", args->duration_s, "synthetic video length")
      ->capture_default_str();
  sub->add_option("--repeats", args->repeats, "timings per setting (median)")
      ->capture_default_str();
  sub->callback([args, common] {
    apply_threads(*common);
    emit_result(*common, run(*args));
  });
}

}  // namespace wavetank::app
