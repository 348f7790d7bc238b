// libFuzzer target: the video frame path (video/frames.hpp FrameSource) on malformed
// containers. The input is written as side_window.avi (FFmpeg probes the content, not the
// extension) and read to the end, at most 64 frames, alternating decode and grab-only skips.
// Expected outcomes: frames of one size, or InputError naming the file. FFmpeg and OpenCV
// are not instrumented (coverage guides only on our code) but a crash or hang in them on a
// malformed file is still found here.

#include <cmath>
#include <cstdlib>

#include "core/error.hpp"
#include "fuzz_support.hpp"
#include "video/frames.hpp"

namespace {

void check(bool ok) {
  if (!ok) std::abort();
}

const wavetank::fuzz::ScratchDir& scratch() {
  static const wavetank::fuzz::ScratchDir dir;
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch().write("side_window.avi", wavetank::fuzz::as_text(data, size));
  try {
    wavetank::video::FrameSource source(path);
    check(std::isfinite(source.fps()) && source.fps() > 0.0);
    check(source.size().width > 0 && source.size().height > 0);
    cv::Mat frame;
    for (int i = 0; i < 64; ++i) {
      const bool more = (i % 3 == 1) ? source.skip() : source.read(frame);
      if (!more) break;
      if (i % 3 != 1) check(frame.size() == source.size());
      check(source.position() == i + 1);
    }
  } catch (const wavetank::InputError& e) {
    check(e.file() == path);
  }
  return 0;
}
