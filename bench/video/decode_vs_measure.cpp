// Times OpenCV decode alone (VideoCapture::read of every frame) against the whole thickness
// measurement (measure_video) on the same MJPG AVI, median of N runs each, and prints both
// frame rates and their ratio. Usage: bench_video_decode_vs_measure [VIDEO CAMERA] [--runs N]
// Without a video, a 960x420 synthetic one (30 s at 12 fps) is rendered into a temp dir.

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "video/pipeline.hpp"
#include "video/synth.hpp"

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace wavetank::video;
  int runs = 5;
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--runs") == 0 && i + 1 < argc)
      runs = std::max(1, std::atoi(argv[++i]));
    else
      positional.emplace_back(argv[i]);
  }
  std::string video, camera;
  SynthVideoSpec spec;
  spec.width_px = 960;
  spec.height_px = 420;
  spec.fps = 12.0;
  spec.jpeg_quality = 90;
  spec.duration_s = 30.0;
  spec.view_centre_x_m = spec.barrier_x_m - 0.4 * spec.view_width_m;
  const auto dir = std::filesystem::temp_directory_path() / "wavetank-bench-video";
  if (positional.size() >= 2) {
    video = positional[0];
    camera = positional[1];
  } else {
    std::filesystem::create_directories(dir);
    video = (dir / "side_window.avi").string();
    camera = (dir / "side_camera.yaml").string();
    render_synthetic_video(spec, video, camera);
  }
  try {
    std::vector<double> decode, measure;
    long frames = 0;
    for (int r = 0; r < runs; ++r) {
      cv::VideoCapture cap(video);
      cv::Mat f;
      long n = 0;
      const auto t0 = std::chrono::steady_clock::now();
      while (cap.read(f)) ++n;
      decode.push_back(seconds_since(t0));
      frames = n;
    }
    VideoInputs in;
    in.video_path = video;
    in.camera_path = camera;
    in.floe_thickness_m = spec.floe_thickness_m;
    in.concentration = spec.concentration;
    in.barrier_x_m = spec.barrier_x_m;
    in.frequency_hz = spec.frequency_hz;
    ThicknessOptions o;
    double h = 0;
    for (int r = 0; r < runs; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto j = measure_video(in, o);
      measure.push_back(seconds_since(t0));
      h = j["equilibrium_thickness_m"];
    }
    const double fd = frames / median(decode), fm = frames / median(measure);
    std::printf("video %s: %ld frames, OpenCV %s threads %d\n", video.c_str(), frames, CV_VERSION,
                cv::getNumThreads());
    std::printf("decode only      %8.1f frames/s (median of %d)\n", fd, runs);
    std::printf("full measurement %8.1f frames/s (median of %d), h_eq %.5f m\n", fm, runs, h);
    std::printf("ratio measurement/decode = %.2f (target >= 0.5)\n", fm / fd);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
