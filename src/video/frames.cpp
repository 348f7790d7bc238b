#include "video/frames.hpp"

#include <cmath>
#include <filesystem>

#include "core/error.hpp"

namespace wavetank::video {
namespace {

// Frame rates outside this range are a broken container header, not a camera.
constexpr double kMinFps = 0.01;
constexpr double kMaxFps = 1.0e5;

bool is_sequence_pattern(const std::string& path) { return path.find('%') != std::string::npos; }

}  // namespace

FrameSource::FrameSource(const std::string& path, double fps_override) : path_(path) {
  if (!is_sequence_pattern(path) && !std::filesystem::exists(path)) {
    throw InputError(path, "", "video file does not exist");
  }
  try {
    // Files through FFmpeg (MJPG AVI, MP4/H.264, ...), "%d" patterns as image sequences. Not
    // CAP_ANY: it tries GStreamer first, which leaks and prints errors on every corrupt file.
    capture_.open(path, is_sequence_pattern(path) ? cv::CAP_IMAGES : cv::CAP_FFMPEG);
  } catch (const cv::Exception& e) {
    throw InputError(path, "", "cannot open video: " + std::string(e.what()));
  }
  if (!capture_.isOpened()) {
    throw InputError(path, "", "cannot open video (corrupt file or unsupported container/codec)");
  }
  if (!capture_.read(first_) || first_.empty()) {
    throw InputError(path, "", "video has no readable frame (zero frames or corrupt data)");
  }
  first_pending_ = true;
  size_ = first_.size();
  fps_ = fps_override > 0.0 ? fps_override : capture_.get(cv::CAP_PROP_FPS);
  if (!(std::isfinite(fps_) && fps_ >= kMinFps && fps_ <= kMaxFps)) {
    throw InputError(path, "fps", "video does not state a usable frame rate; give one with --fps");
  }
  const double count = capture_.get(cv::CAP_PROP_FRAME_COUNT);
  frame_count_ = count >= 1.0 ? static_cast<long>(std::llround(count)) : -1;
}

bool FrameSource::read(cv::Mat& frame) {
  if (first_pending_) {
    first_pending_ = false;
    first_.copyTo(frame);
    ++position_;
    return true;
  }
  if (!capture_.read(frame) || frame.empty()) return false;
  if (frame.size() != size_) {
    throw InputError(path_, "frame " + std::to_string(position_),
                     "frame size changed inside the video");
  }
  ++position_;
  return true;
}

bool FrameSource::skip() {
  if (first_pending_) {
    first_pending_ = false;
    ++position_;
    return true;
  }
  if (!capture_.grab()) return false;
  ++position_;
  return true;
}

bool FrameSource::seek(long index) {
  if (index <= position_) return index == position_;
  if (first_pending_) skip();
  while (position_ < index) {
    if (!skip()) return false;
  }
  return true;
}

}  // namespace wavetank::video
