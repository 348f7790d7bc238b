#include "video/pipeline.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/error.hpp"
#include "core/output.hpp"
#include "video/analysis.hpp"
#include "video/camera.hpp"
#include "video/frames.hpp"
#include "video/grid.hpp"
#include "video/meniscus.hpp"
#include "video/segmentation.hpp"

namespace wavetank::video {
namespace {

namespace fs = std::filesystem;

// Columns this close to the barrier are masked: the comb's teeth and the floes jammed into
// them are not the pile.
constexpr double kBarrierMarginM = 0.01;
// The background fields are refitted every 5 s of video: tank lighting drifts slowly, and a
// refit costs about as much as a few frames.
constexpr double kBackgroundRefreshS = 5.0;
// Shortest accepted ice run as a fraction of one floe thickness (see min_run).
constexpr double kMinRunFloeFraction = 0.75;
// Background inside a pile (seams, joints) is shorter than this fraction of a floe thickness;
// a longer stretch of water ends the pile.
constexpr double kMaxGapFloeFraction = 1.0;
// Width of the running median across columns: wider than two bubbles (3 mm each) side by
// side, narrower than a floe (5 cm), so spikes go and the pile's shape stays.
constexpr double kSpikeMedianWidthM = 0.012;
// Rows kept after the probe: the pile's z extent seen in the probe plus 6 cm each side (tank
// waves heave a few cm; the margin keeps air above and water below for the background seeds).
constexpr double kBandMarginM = 0.06;
constexpr double kBandProbeS = 2.0;
// The band spans the 0.5 %..99.5 % extent of the probe's tops and bottoms.
constexpr double kBandQuantile = 0.005;
// Share of a frame's ice columns at the band's ends that means the pile left the band.
constexpr double kBandEdgeShare = 0.05;
// The largest useful stride: beyond it a wave period holds too few frames to average.
constexpr int kMaxStride = 1000;
// A pile's top counts as hidden in the meniscus when top - bottom exceeds the floating
// thickness draft / ratio by more than this fraction of a sample (meniscus.hpp): the
// waterline's scatter across the pile is below it.
constexpr double kMeniscusMarginSamples = 0.25;
// A top more than 3/4 of a sample above the line's height (the median of the candidates) is
// ice: the hidden tops scatter by ~1/3 sample (sd) about the line's top.
constexpr double kMeniscusLineSamples = 0.75;

std::string extension_of(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

void validate(const ThicknessOptions& o) {
  if (o.stride < 1 || o.stride > kMaxStride) {
    throw InputError("", "--stride",
                     "expected an integer in [1, " + std::to_string(kMaxStride) + "]");
  }
  if (o.start_s && o.end_s && !(*o.end_s > *o.start_s)) {
    throw InputError("", "--start/--end", "expected end > start");
  }
  if (!(o.column_step_px > 0 && std::isfinite(o.column_step_px))) {
    throw InputError("", "--column-step-px", "expected a positive number of pixels");
  }
  if (!(o.dz_m >= 0 && std::isfinite(o.dz_m))) throw InputError("", "--dz-m", "expected >= 0");
  if (o.frequency_hz && !(*o.frequency_hz > 0)) {
    throw InputError("", "--frequency-hz", "expected a positive frequency");
  }
  if (!o.overlay_path.empty()) {
    const auto e = extension_of(o.overlay_path);
    if (e != ".png" && e != ".avi") {
      throw InputError(o.overlay_path, "--overlay", "expected a .png or .avi file name");
    }
    const fs::path dir = fs::path(o.overlay_path).parent_path();
    if (!dir.empty() && !fs::is_directory(dir)) {
      throw InputError(o.overlay_path, "--overlay",
                       "directory '" + dir.string() + "' does not exist");
    }
  }
}

struct Measurement {
  CameraModel camera;
  WorldGrid grid;
  std::vector<long> frame_index;
  std::vector<FrameColumns> frames;
  BackgroundModel last_model;
  long frames_in_video = -1;
  double fps = 0;
};

// Edges in metres; the top of a pile hidden in the meniscus is replaced by bottom + draft /
// ratio (meniscus.hpp). Returns the number of columns so corrected.
int to_z(const WorldGrid& g, const ColumnEdges& e, const MeniscusOptions& mo, FrameColumns& out,
         std::vector<float>& waterline_z) {
  out.top_z_m.resize(e.top_row.size());
  out.bottom_z_m.resize(e.bottom_row.size());
  waterline_z.resize(e.top_row.size());
  for (std::size_t j = 0; j < e.top_row.size(); ++j) {
    out.top_z_m[j] = static_cast<float>(g.z_m(e.top_row[j]));
    out.bottom_z_m[j] = static_cast<float>(g.z_m(e.bottom_row[j]));
    waterline_z[j] = static_cast<float>(g.z_m(e.waterline_row[j]));
  }
  return correct_meniscus(out.top_z_m, out.bottom_z_m, waterline_z, mo);
}

void draw_overlay(cv::Mat& frame, const Measurement& m, const FrameColumns& fc,
                  const std::vector<float>& waterline, std::optional<double> x0_m) {
  const auto& g = m.grid;
  auto polyline = [&](const std::vector<float>& z, bool below, const cv::Scalar& colour) {
    std::vector<cv::Point> run;
    auto flush = [&] {
      if (run.size() > 1) cv::polylines(frame, run, false, colour, 1, cv::LINE_AA);
      run.clear();
    };
    for (int j = 0; j < g.columns; ++j) {
      if (!std::isfinite(z[j])) {
        flush();
        continue;
      }
      const auto p = world_to_pixel(m.camera, {g.x_m(j), z[j]}, below);
      run.emplace_back(cvRound(p.x), cvRound(p.y));
    }
    flush();
  };
  std::vector<float> wl(g.columns);
  for (int j = 0; j < g.columns; ++j) {
    wl[j] = std::isfinite(waterline[j]) ? static_cast<float>(g.z_m(waterline[j]))
                                        : std::numeric_limits<float>::quiet_NaN();
  }
  polyline(wl, false, {255, 255, 0});
  polyline(fc.top_z_m, false, {0, 0, 255});
  polyline(fc.bottom_z_m, g.has_water_map(), {0, 255, 255});
  if (x0_m) {
    const auto a = world_to_pixel(m.camera, {*x0_m, g.z_top_m});
    const auto b = world_to_pixel(m.camera, {*x0_m, g.z_m(g.rows - 1)});
    cv::line(frame, {cvRound(a.x), cvRound(a.y)}, {cvRound(b.x), cvRound(b.y)}, {255, 0, 255}, 1,
             cv::LINE_AA);
  }
  cv::putText(frame, "top", {8, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 255}, 1, cv::LINE_AA);
  cv::putText(frame, "bottom", {44, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 255, 255}, 1,
              cv::LINE_AA);
  cv::putText(frame, "waterline", {106, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {255, 255, 0}, 1,
              cv::LINE_AA);
  cv::putText(frame, "x0", {190, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {255, 0, 255}, 1,
              cv::LINE_AA);
}

std::optional<double> x0_at(const Analysis& a, double t_s) {
  std::optional<double> best;
  double dist = std::numeric_limits<double>::max();
  for (const auto& p : a.periods) {
    if (p.x0_m && std::abs(p.t_s - t_s) < dist) {
      dist = std::abs(p.t_s - t_s);
      best = p.x0_m;
    }
  }
  return best;
}

void write_overlay(const VideoInputs& in, const ThicknessOptions& o, const Measurement& m,
                   const Analysis& a, const SegmentationOptions& seg) {
  const bool png = extension_of(o.overlay_path) == ".png";
  FrameSource src(in.video_path, o.fps);
  std::vector<std::size_t> which;
  if (png) {
    which.push_back(m.frames.size() - 1);
  } else {
    for (std::size_t k = 0; k < m.frames.size(); ++k) which.push_back(k);
  }
  const fs::path target(o.overlay_path);
  const fs::path temp = target.parent_path() /
                        (target.stem().string() + ".tmp" + std::to_string(::getpid()) + ".avi");
  cv::VideoWriter writer;
  if (!png) {
    const double rate = std::max(1.0, m.fps / o.stride);
    writer.open(temp.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), rate, src.size());
    if (!writer.isOpened())
      throw InputError(o.overlay_path, "--overlay", "cannot write the overlay video");
  }
  cv::Mat frame, rect, scratch;
  for (std::size_t k : which) {
    if (!src.seek(m.frame_index[k]) || !src.read(frame)) {
      throw InputError(in.video_path, "frame " + std::to_string(m.frame_index[k]),
                       "could not be read again for the overlay");
    }
    rectify(frame, m.grid, rect, scratch);
    const BackgroundModel model = fit_background(rect, seg);
    ColumnEdges edges;
    edges.top_row.resize(m.grid.columns);
    for (int j = 0; j < m.grid.columns; ++j) {
      edges.top_row[j] =
          std::isfinite(m.frames[k].top_z_m[j]) ? 0.0f : std::numeric_limits<float>::quiet_NaN();
    }
    const auto waterline = find_waterline(rect, model, edges);
    draw_overlay(frame, m, m.frames[k], waterline, x0_at(a, m.frames[k].t_s));
    if (png) {
      std::vector<uchar> buf;
      cv::imencode(".png", frame, buf);
      write_text_atomic(o.overlay_path, std::string(buf.begin(), buf.end()));
    } else {
      writer.write(frame);
    }
  }
  if (!png) {
    writer.release();
    std::error_code ec;
    fs::rename(temp, target, ec);
    if (ec) {
      fs::remove(temp, ec);
      throw InputError(o.overlay_path, "--overlay", "cannot move the overlay video into place");
    }
  }
}

nlohmann::json to_json(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
  return a;
}

}  // namespace

nlohmann::json measure_video(const VideoInputs& in, const ThicknessOptions& o) {
  validate(o);
  if (!(in.floe_thickness_m > 0)) throw InputError("", "floe thickness", "expected d > 0");
  if (!(in.concentration > 0 && in.concentration <= 1)) {
    throw InputError("", "concentration", "expected C0 in (0, 1]");
  }
  Measurement m;
  m.camera = read_camera(in.camera_path);
  FrameSource src(in.video_path, o.fps);
  if (src.size() != cv::Size(m.camera.image_width, m.camera.image_height)) {
    throw InputError(in.video_path, "frame size",
                     std::to_string(src.size().width) + "x" + std::to_string(src.size().height) +
                         " does not match the camera file's " +
                         std::to_string(m.camera.image_width) + "x" +
                         std::to_string(m.camera.image_height) + " (" + in.camera_path + ")");
  }
  m.fps = src.fps();
  m.frames_in_video = src.frame_count();
  GridOptions go;
  go.column_step_px = o.column_step_px;
  go.dz_m = o.dz_m;
  if (in.barrier_x_m) go.x_max_m = *in.barrier_x_m - kBarrierMarginM;
  try {
    m.grid = make_grid(m.camera, go);
  } catch (const InputError& e) {
    throw InputError(in.camera_path, e.field(), e.problem());
  }
  const auto& g = m.grid;
  const long first =
      o.start_s ? std::max(0L, static_cast<long>(std::ceil((*o.start_s - in.t0_s) * m.fps - 1e-9)))
                : 0L;
  const long last = o.end_s ? static_cast<long>(std::floor((*o.end_s - in.t0_s) * m.fps + 1e-9))
                            : std::numeric_limits<long>::max();
  if (last < first)
    throw InputError(in.video_path, "--start/--end", "the time window holds no frame");
  SegmentationOptions seg;
  // A floe edge must be at least 75 % of a floe thick in samples: bubbles and the meniscus
  // are thinner, a single floe (the thinnest ice) is not.
  seg.min_run =
      std::max(seg.min_run,
               static_cast<int>(std::floor(kMinRunFloeFraction * in.floe_thickness_m / g.dz_m)));
  seg.max_gap = std::max(
      2, static_cast<int>(std::lround(kMaxGapFloeFraction * in.floe_thickness_m / g.dz_m)));
  seg.median_columns = 2 * static_cast<int>(std::lround(0.5 * kSpikeMedianWidthM / g.dx_m)) + 1;
  seg.median_columns = std::max(3, seg.median_columns);
  MeniscusOptions meniscus;
  meniscus.density_ratio = in.density_ratio;
  meniscus.margin_m = kMeniscusMarginSamples * g.dz_m;
  meniscus.line_tolerance_m = kMeniscusLineSamples * g.dz_m;
  if (!in.meniscus_correction) meniscus.band_m = 0.0;  // no top lies within a band of 0
  validate(meniscus);
  long meniscus_columns = 0, ice_columns = 0;
  std::vector<float> waterline_z;
  const double expected =
      m.frames_in_video > 0 ? std::min<double>(m.frames_in_video, last + 1.0) - first : 0.0;
  Progress progress("thickness", std::max(1.0, expected), o.verbosity);
  cv::Mat frame, rect, rect_water, scratch;
  BackgroundModel model, water_model;
  double model_time = -std::numeric_limits<double>::max();
  // Probe for one wave period (or kBandProbeS when the frequency is unknown) on the full grid.
  const std::optional<double> f_known = o.frequency_hz ? o.frequency_hz : in.frequency_hz;
  const double probe_s = f_known ? 1.0 / *f_known : kBandProbeS;
  bool banded = false;
  long band_edge_frames = 0;
  if (src.seek(first)) {
    for (long idx = first; idx <= last; ++idx) {
      if ((idx - first) % o.stride != 0) {
        if (!src.skip()) break;
        continue;
      }
      if (!src.read(frame)) break;
      const double t = in.t0_s + idx / m.fps;
      rectify(frame, g, rect, scratch);
      if (g.has_water_map()) rectify(frame, g, rect_water, scratch, true);
      if (t - model_time >= kBackgroundRefreshS) {
        fit_background(rect, seg, model);
        if (g.has_water_map()) fit_background(rect_water, seg, water_model);
        model_time = t;
      }
      ColumnEdges edges;
      if (g.has_water_map()) {
        find_edges(rect, model, seg, edges, rect_water, &water_model);
      } else {
        find_edges(rect, model, seg, edges);
      }
      FrameColumns fc;
      fc.t_s = t;
      meniscus_columns += to_z(g, edges, meniscus, fc, waterline_z);
      for (float z : fc.top_z_m) ice_columns += std::isfinite(z) ? 1 : 0;
      if (banded) {
        // A frame counts when a real share of its ice columns touches the band's ends (a
        // lone bubble at the band's foot does not).
        int ice = 0, touching = 0;
        for (int j = 0; j < g.columns; ++j) {
          if (std::isnan(edges.top_row[j])) continue;
          ++ice;
          if (edges.top_row[j] < 1.0f || edges.bottom_row[j] > g.rows - 2.0f) ++touching;
        }
        if (touching > kBandEdgeShare * ice) ++band_edge_frames;
      }
      m.frames.push_back(std::move(fc));
      m.frame_index.push_back(idx);
      // After a probe period on the full grid, keep only the rows the pile can reach.
      if (!banded && t - m.frames.front().t_s >= probe_s) {
        banded = true;
        // Robust extent: a stray bubble far below must not widen the band.
        std::vector<float> tops, bottoms;
        for (const auto& f : m.frames) {
          for (int j = 0; j < g.columns; ++j) {
            if (std::isfinite(f.top_z_m[j])) tops.push_back(f.top_z_m[j]);
            if (std::isfinite(f.bottom_z_m[j])) bottoms.push_back(f.bottom_z_m[j]);
          }
        }
        float zt = 0.0f, zb = 0.0f;
        if (!tops.empty()) {
          const auto kt = static_cast<std::ptrdiff_t>((1.0 - kBandQuantile) * (tops.size() - 1));
          const auto kb = static_cast<std::ptrdiff_t>(kBandQuantile * (bottoms.size() - 1));
          std::nth_element(tops.begin(), tops.begin() + kt, tops.end());
          std::nth_element(bottoms.begin(), bottoms.begin() + kb, bottoms.end());
          zt = tops[kt];
          zb = bottoms[kb];
        }
        if (zt > zb) {
          GridOptions band = go;
          band.z_max_m = zt + kBandMarginM;
          band.z_min_m = zb - kBandMarginM;
          WorldGrid narrow = make_grid(m.camera, band);
          if (narrow.rows < g.rows && narrow.columns == g.columns) {
            m.grid = std::move(narrow);
            model_time = -std::numeric_limits<double>::max();  // refit on the new grid
          }
        }
      }
      progress.update(static_cast<double>(idx - first + 1));
    }
  }
  progress.finish(std::to_string(m.frames.size()) + " frames");
  if (m.frames.empty()) {
    throw InputError(in.video_path, "--start/--end",
                     "no frame of the video lies in the requested time window");
  }
  m.last_model = model;
  AnalysisInputs ai;
  ai.x_m.resize(g.columns);
  for (int j = 0; j < g.columns; ++j) ai.x_m[j] = g.x_m(j);
  ai.floe_thickness_m = in.floe_thickness_m;
  ai.concentration = in.concentration;
  ai.frequency_hz = o.frequency_hz ? o.frequency_hz : in.frequency_hz;
  Analysis a = analyse(m.frames, ai);
  if (band_edge_frames > 0) {
    a.warnings.push_back("the pile reached the edge of the measured z band in " +
                         std::to_string(band_edge_frames) + " frames: heave grew after the probe");
  }
  if (!o.overlay_path.empty()) write_overlay(in, o, m, a, seg);

  nlohmann::json j;
  j["equilibrium_thickness_m"] = a.equilibrium_thickness_m;
  j["equilibrium_thickness_sd_m"] = a.equilibrium_thickness_sd_m;
  j["equilibrium_thickness_se_m"] = std::isfinite(a.equilibrium_thickness_se_m)
                                        ? nlohmann::json(a.equilibrium_thickness_se_m)
                                        : nlohmann::json(nullptr);
  j["layers"] = a.equilibrium_thickness_m / in.floe_thickness_m;
  j["profile"] = {{"x_m", to_json(ai.x_m)},
                  {"thickness_m", to_json(a.profile_m)},
                  {"t_from_s", a.profile_t_from_s},
                  {"t_to_s", a.profile_t_to_s}};
  std::vector<double> bt, bx, ht, hh;
  for (const auto& p : a.periods) {
    if (p.x0_m) {
      bt.push_back(p.t_s);
      bx.push_back(*p.x0_m);
    }
    ht.push_back(p.t_s);
    hh.push_back(p.plateau_thickness_m);
  }
  j["boundary"] = {{"t_s", to_json(bt)}, {"x0_m", to_json(bx)}};
  if (a.boundary_speed_m_per_s) {
    j["boundary_speed_m_per_s"] = *a.boundary_speed_m_per_s;
    j["boundary_speed_ci95_m_per_s"] = {(*a.boundary_speed_ci95_m_per_s)[0],
                                        (*a.boundary_speed_ci95_m_per_s)[1]};
  } else {
    j["boundary_speed_m_per_s"] = nullptr;
    j["boundary_speed_ci95_m_per_s"] = nullptr;
  }
  j["boundary_periods_used"] = a.boundary_periods_used;
  j["thickness_history"] = {{"t_s", to_json(ht)}, {"h_m", to_json(hh)}};
  j["frames"] = m.frames.size();
  j["frames_in_video"] =
      m.frames_in_video > 0 ? nlohmann::json(m.frames_in_video) : nlohmann::json(nullptr);
  j["fps"] = m.fps;
  j["stride"] = o.stride;
  j["t_first_s"] = m.frames.front().t_s;
  j["t_last_s"] = m.frames.back().t_s;
  j["frequency_hz"] = a.frequency_hz > 0 ? nlohmann::json(a.frequency_hz) : nlohmann::json(nullptr);
  j["frequency_source"] = a.frequency_source;
  j["periods"] = a.periods.size();
  j["heave_amplitude_m"] = a.heave_amplitude_m;
  j["plateau"] = {{"x_min_m", a.plateau_x_min_m}, {"x_max_m", a.plateau_x_max_m}};
  j["floe_thickness_m"] = in.floe_thickness_m;
  j["concentration"] = in.concentration;
  j["barrier_x_m"] = in.barrier_x_m ? nlohmann::json(*in.barrier_x_m) : nlohmann::json(nullptr);
  j["ice_column_fraction"] = a.ice_column_fraction;
  j["grid"] = {{"x_min_m", g.x_m(0)},
               {"x_max_m", g.x_m(g.columns - 1)},
               {"z_top_m", g.z_top_m},
               {"z_bottom_m", g.z_m(g.rows - 1)},
               {"dx_m", g.dx_m},
               {"dz_m", g.dz_m},
               {"columns", g.columns},
               {"rows", g.rows},
               {"lens_distortion", m.camera.has_distortion()},
               {"water_homography", g.has_water_map()},
               {"banded", banded && g.rows > 0}};
  j["segmentation"] = {{"threshold", model.threshold}, {"noise_l2", model.noise_l2}};
  j["meniscus"] = {{"density_ratio", in.density_ratio},
                   {"corrected_column_fraction",
                    ice_columns > 0 ? static_cast<double>(meniscus_columns) / ice_columns : 0.0}};
  j["video"] = in.video_path;
  j["camera"] = in.camera_path;
  nlohmann::json w = nlohmann::json::array();
  for (const auto& s : a.warnings) w.push_back(s);
  j["warnings"] = w;
  return j;
}

nlohmann::json measure_run(const RunSpec& run, const ThicknessOptions& options) {
  if (!run.video) throw InputError(run.path, "video", "the run has no video section");
  VideoInputs in;
  in.video_path = run.video->file;
  in.camera_path = run.video->camera;
  in.t0_s = run.video->t0_s;
  in.floe_thickness_m = run.floes.thickness_m;
  in.concentration = run.floes.concentration;
  // barrier_x_m defaults to 0 in run.yaml, which is the wave maker: treat it as "not given".
  if (run.barrier_x_m > 0) in.barrier_x_m = run.barrier_x_m;
  if (run.nominal_frequency_hz > 0) in.frequency_hz = run.nominal_frequency_hz;
  if (run.water_density_kg_m3 > 0)
    in.density_ratio = run.floes.density_kg_m3 / run.water_density_kg_m3;
  nlohmann::json j = measure_video(in, options);
  j["run_id"] = run.id;
  return j;
}

}  // namespace wavetank::video
