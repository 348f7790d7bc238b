#pragma once
// Frames from OpenCV VideoCapture (MJPG AVI, MP4/H.264 through FFmpeg, image sequences such
// as "frame_%04d.png"). Frames that are skipped are grabbed, not decoded.

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <string>

namespace wavetank::video {

class FrameSource {
 public:
  /// Opens `path`; throws InputError if it is missing, unreadable, or has no frame.
  /// `fps_override` > 0 replaces the container's frame rate (needed for image sequences).
  explicit FrameSource(const std::string& path, double fps_override = 0.0);

  double fps() const { return fps_; }
  /// Frame count from the container; -1 when the container does not say.
  long frame_count() const { return frame_count_; }
  cv::Size size() const { return size_; }
  /// Index of the next frame read() or skip() will deliver.
  long position() const { return position_; }
  const std::string& path() const { return path_; }

  /// Decodes the next frame into `frame`; false at the end of the stream.
  bool read(cv::Mat& frame);
  /// Advances past the next frame without decoding it; false at the end.
  bool skip();
  /// Advances (grab, no decode) until the next frame is `index`; false if the stream ends
  /// first. Grabbing keeps frame indices exact, which container seeks do not promise.
  bool seek(long index);

 private:
  std::string path_;
  cv::VideoCapture capture_;
  double fps_ = 0.0;
  long frame_count_ = -1;
  cv::Size size_;
  long position_ = 0;
  cv::Mat first_;  // the first frame, decoded while opening to prove the file is readable
  bool first_pending_ = false;
};

}  // namespace wavetank::video
