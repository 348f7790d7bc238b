// End to end: `wavetank synth video` renders an MJPG AVI with known truth, `wavetank thickness`
// measures it. Issue 4: h_eq within max(1 mm, 5 %), boundary speed within 10 %, over several
// floe colours, camera tilts, noise levels and heave amplitudes; bad input exits 2 (no ice: 3)
// with a clear message and no output written.
#include <gtest/gtest.h>

#include <opencv2/videoio.hpp>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

using wavetank::testing::read_text;
using wavetank::testing::run_cli;
using wavetank::testing::ScratchDir;
using wavetank::testing::write_text;

namespace {

// Small videos keep the suite fast (also under ASan): 640 x 280 px at 1.56 mm/px, 10 fps.
const std::string kSmall = " --width-px 640 --height-px 280 --fps 10 --duration-s 22 -q";

struct Case {
  const char* name;
  const char* synth_args;
};

nlohmann::json load(const std::string& path) { return nlohmann::json::parse(read_text(path)); }

double truth_h(const nlohmann::json& t, double x, double time) {
  const double d = t["floe_thickness_m"], c0 = t["concentration"], h = t["equilibrium_thickness_m"];
  const double x0 =
      t["x0_start_m"].get<double>() + t["boundary_speed_m_per_s"].get<double>() * time;
  const double lo = x0 - 0.5 * t["transition_length_m"].get<double>();
  return std::min(h, c0 * d + (h - c0 * d) * (x - lo) / t["transition_length_m"].get<double>());
}

}  // namespace

class ThicknessEndToEnd : public ::testing::TestWithParam<Case> {};

TEST_P(ThicknessEndToEnd, MatchesTruth) {
  ScratchDir dir;
  const auto& c = GetParam();
  auto r = run_cli("synth video --out " + dir.file("s") + kSmall + " " + c.synth_args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto truth = load(dir.file("s/truth.json"))["thickness"];
  const std::string out = dir.file("r.json");
  r = run_cli("thickness " + dir.file("s/side_window.avi") + " --camera " +
              dir.file("s/side_camera.yaml") + " --barrier-x-m " +
              std::to_string(truth["barrier_x_m"].get<double>()) + " --concentration " +
              std::to_string(truth["concentration"].get<double>()) + " --json " + out + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = load(out);
  const double h_true = truth["equilibrium_thickness_m"], v_true = truth["boundary_speed_m_per_s"];
  const double h = j["equilibrium_thickness_m"];
  EXPECT_NEAR(h, h_true, std::max(1e-3, 0.05 * h_true)) << c.name;  // issue 4 criterion
  ASSERT_TRUE(j["boundary_speed_m_per_s"].is_number()) << c.name;
  const double v = j["boundary_speed_m_per_s"];
  EXPECT_NEAR(v, v_true, 0.10 * std::abs(v_true)) << c.name;  // issue 4 criterion
  EXPECT_NEAR(j["layers"].get<double>(), h / 0.006, 1e-9);
  EXPECT_EQ(j["frames"].get<int>(), truth["frames"].get<int>());
  EXPECT_EQ(j["profile"]["x_m"].size(), j["profile"]["thickness_m"].size());
  EXPECT_EQ(j["boundary"]["t_s"].size(), j["boundary"]["x0_m"].size());
  EXPECT_GE(j["thickness_history"]["t_s"].size(), 15u);
  // Profile RMS error against the truth envelope at the reported profile's time (the centre
  // of the last three periods), over the continuous pile (truth >= 1.5 floes).
  const double period = 1.0 / j["frequency_hz"].get<double>();
  const double t_profile = j["t_last_s"].get<double>() - 1.5 * period;
  double ss = 0;
  int n = 0;
  for (std::size_t i = 0; i < j["profile"]["x_m"].size(); ++i) {
    const auto& hm = j["profile"]["thickness_m"][i];
    const double x = j["profile"]["x_m"][i], ht = truth_h(truth, x, t_profile);
    if (hm.is_null() || ht < 1.5 * 0.006) continue;
    ss += std::pow(hm.get<double>() - ht, 2);
    ++n;
  }
  ASSERT_GT(n, 50);
  const double rms = std::sqrt(ss / n);
  std::printf("[ %s ] h %.5f (truth %.5f) v %.6f (truth %.6f) profile RMS %.2f mm\n", c.name, h,
              h_true, v, v_true, 1e3 * rms);
  // One pixel is 1.56 mm; the averaged profile is far better than that except at the toe.
  EXPECT_LT(rms, 1.5e-3) << c.name;
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, ThicknessEndToEnd,
    ::testing::Values(
        Case{"white_level", ""},
        Case{"orange_tilted_noisy", "--floe-bgr 30,120,235 --roll-deg 4 --noise 6"},
        Case{"dark_perspective_big_heave",
             "--floe-bgr 60,60,60 --keystone-per-px 1e-4 --heave-m 0.02 --h-eq-m 0.04 "
             "--boundary-speed-m-per-s -0.003"},
        Case{"yellow_lens_still", "--floe-bgr 40,220,235 --k1 -0.05 --noise 1 --heave-m 0"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(ThicknessCli, RunDirectoryModeAugmentsRunAndTruth) {
  ScratchDir dir;
  std::filesystem::create_directories(dir.file("run"));
  write_text(dir.file("run/run.yaml"),
             "id: run5\nwater_depth_m: 0.515\nwave: {frequency_hz: 0.86, paddle_stroke: maximum}\n"
             "floes: {shape: square, size_m: 0.05, thickness_m: 0.006, density_kg_m3: 900, "
             "concentration: 0.8}\nbarrier_x_m: 15.0\n");
  write_text(dir.file("run/truth.json"), R"({"waves": {"amplitude_m": 0.012}, "keep": 42})");
  auto r = run_cli("synth video --run " + dir.file("run") + kSmall);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto truth = load(dir.file("run/truth.json"));
  EXPECT_EQ(truth["keep"], 42);
  EXPECT_DOUBLE_EQ(truth["waves"]["amplitude_m"].get<double>(), 0.012);
  ASSERT_TRUE(truth.contains("thickness"));
  const auto t = truth["thickness"];
  EXPECT_DOUBLE_EQ(t["heave_amplitude_m"].get<double>(), 0.012);
  EXPECT_DOUBLE_EQ(t["frequency_hz"].get<double>(), 0.86);
  const std::string out = dir.file("r.json");
  r = run_cli("thickness " + dir.file("run") + " --json " + out + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = load(out);
  EXPECT_EQ(j["frequency_source"], "given");  // from run.yaml wave.frequency_hz
  EXPECT_EQ(j["run_id"], "run5");
  const double h_true = t["equilibrium_thickness_m"];
  EXPECT_NEAR(j["equilibrium_thickness_m"].get<double>(), h_true, std::max(1e-3, 0.05 * h_true));
  // Eq 19 boundary speed with the Stokes drift of a 12 mm wave: tiny (~ -0.2 mm/s), so only
  // its sign and order are asserted here; speed accuracy is asserted in MatchesTruth.
  EXPECT_LT(t["boundary_speed_m_per_s"].get<double>(), 0.0);
}

class ThicknessBadInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir;
    auto r = run_cli("synth video --out " + dir_->file("s") +
                     " --width-px 320 --height-px 140 --fps 10 --duration-s 3 -q");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  // Runs thickness with a pre-filled --json target; checks exit code, message and that the
  // target is untouched.
  void expect_failure(const std::string& args, int code, const std::string& fragment) {
    const std::string out = dir_->file("out.json");
    write_text(out, "previous");
    auto r = run_cli("thickness " + args + " --json " + out + " -q");
    EXPECT_EQ(r.exit_code, code) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(read_text(out), "previous") << args;
  }
  static std::string file(const std::string& name) { return dir_->file(name); }
  static ScratchDir* dir_;
};
ScratchDir* ThicknessBadInput::dir_ = nullptr;

TEST_F(ThicknessBadInput, MissingCorruptAndEmptyVideos) {
  const std::string cam = " --camera " + file("s/side_camera.yaml");
  expect_failure(file("nothing.avi") + cam, 2, "does not exist");
  write_text(file("corrupt.avi"), std::string(5000, '\x5a'));
  expect_failure(file("corrupt.avi") + cam, 2, "corrupt.avi");
  {
    cv::VideoWriter w(file("empty.avi"), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                      {320, 140});
    ASSERT_TRUE(w.isOpened());
  }
  expect_failure(file("empty.avi") + cam, 2, "empty.avi");
  expect_failure(file("s/side_window.avi"), 2, "--camera");
}

TEST_F(ThicknessBadInput, BadCameraFiles) {
  const std::string good = read_text(file("s/side_camera.yaml"));
  const auto a = good.find("window_homography");
  write_text(file("no_h.yaml"), good.substr(0, a));
  expect_failure(file("s/side_window.avi") + " --camera " + file("no_h.yaml"), 2,
                 "window_homography");
  std::string singular = good.substr(0, a) +
                         "window_homography: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                         "   data: [ 1., 2., 3., 2., 4., 6., 0., 0., 1. ]\n";
  write_text(file("singular.yaml"), singular);
  expect_failure(file("s/side_window.avi") + " --camera " + file("singular.yaml"), 2, "singular");
  std::string resized = good;
  resized.replace(resized.find("image_width: 320"), 16, "image_width: 640");
  write_text(file("resized.yaml"), resized);
  expect_failure(file("s/side_window.avi") + " --camera " + file("resized.yaml"), 2,
                 "does not match");
}

TEST_F(ThicknessBadInput, NoIceIsExitThree) {
  // Background only: air above the calm waterline, water below, no floe anywhere.
  const std::string path = file("no_ice.avi");
  {
    cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, {320, 140});
    ASSERT_TRUE(w.isOpened());
    cv::Mat f(140, 320, CV_8UC3, cv::Scalar(170, 160, 150));
    // Synth camera: the image centre row is z = -0.06 m, 320 px per metre: z = 0 at row 50.
    f.rowRange(50, 140).setTo(cv::Scalar(120, 112, 62));
    for (int i = 0; i < 20; ++i) w.write(f);
  }
  expect_failure(path + " --camera " + file("s/side_camera.yaml"), 3, "no ice");
}

TEST_F(ThicknessBadInput, RunWithoutVideoAndBadOptions) {
  std::filesystem::create_directories(file("novideo"));
  write_text(file("novideo/run.yaml"), "water_depth_m: 0.5\n");
  expect_failure(file("novideo"), 2, "video");
  const std::string base = file("s/side_window.avi") + " --camera " + file("s/side_camera.yaml");
  expect_failure(base + " --stride 0", 2, "--stride");
  expect_failure(base + " --start 5 --end 2", 2, "--start");
  expect_failure(base + " --overlay " + file("x.gif"), 2, "--overlay");
}

TEST(ThicknessCli, OverlayPngAndStrideWork) {
  ScratchDir dir;
  auto r = run_cli("synth video --out " + dir.file("s") +
                   " --width-px 480 --height-px 210 --fps 10 --duration-s 8 -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string out = dir.file("r.json");
  r = run_cli("thickness " + dir.file("s/side_window.avi") + " --camera " +
              dir.file("s/side_camera.yaml") +
              " --barrier-x-m 15 --stride 2 --start 1 --end 7 --overlay " + dir.file("o.png") +
              " --json " + out + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = load(out);
  // Frames 10..70 at stride 2: 31 frames, none decoded outside the window.
  EXPECT_EQ(j["frames"].get<int>(), 31);
  EXPECT_NEAR(j["t_first_s"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["t_last_s"].get<double>(), 7.0, 1e-9);
  EXPECT_GT(std::filesystem::file_size(dir.file("o.png")), 1000u);
}
