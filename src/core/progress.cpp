#include "core/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace wavetank {

Progress::Progress(std::string label, double total, Verbosity verbosity, std::FILE* out)
    : label_(std::move(label)),
      total_(total > 0 ? total : 1.0),
      verbosity_(verbosity),
      out_(out),
      terminal_(::isatty(::fileno(out)) != 0),
      start_(Clock::now()),
      last_print_(start_) {}

Progress::~Progress() {
  if (!finished_) finish();
}

void Progress::update(double done, const std::string& detail) {
  last_done_ = done;
  if (verbosity_ == Verbosity::kQuiet) return;
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (since < (terminal_ ? kBarPeriodS : kLinePeriodS)) return;
  last_print_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fraction = std::clamp(done / total_, 0.0, 1.0);
  const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : NAN;
  if (terminal_) {
    constexpr int kWidth = 30;
    int filled = static_cast<int>(fraction * kWidth);
    std::string bar(filled, '#');
    bar.resize(kWidth, '.');
    std::fprintf(out_, "\r%s [%s] %5.1f%%  %s  eta %.0fs   ", label_.c_str(), bar.c_str(),
                 100 * fraction, detail.c_str(), std::isfinite(eta) ? eta : 0.0);
  } else {
    std::fprintf(out_, "%s: %5.1f%% after %.0fs, eta %.0fs %s\n", label_.c_str(), 100 * fraction,
                 elapsed, std::isfinite(eta) ? eta : 0.0, detail.c_str());
  }
  std::fflush(out_);
}

void Progress::finish(const std::string& detail) {
  if (finished_) return;
  finished_ = true;
  if (verbosity_ == Verbosity::kQuiet) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  if (elapsed < 1.0 && verbosity_ != Verbosity::kVerbose) {
    if (terminal_) std::fprintf(out_, "\r%*s\r", 70, "");
    return;
  }
  std::fprintf(out_, "%s%s: done in %.1fs %s\n", terminal_ ? "\r" : "", label_.c_str(), elapsed,
               detail.c_str());
  std::fflush(out_);
}

}  // namespace wavetank
