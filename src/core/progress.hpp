#pragma once
// Progress reporting for long commands: a bar on a terminal, a line every few seconds
// otherwise, nothing when quiet. Writes to stderr so stdout stays the summary.

#include <chrono>
#include <cstdio>
#include <string>

namespace wavetank {

enum class Verbosity { kQuiet, kNormal, kVerbose };

class Progress {
 public:
  /// `total` units of work (e.g. simulated seconds or frames); `label` names the task.
  Progress(std::string label, double total, Verbosity verbosity, std::FILE* out = stderr);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Reports that `done` units are complete; `detail` is appended (e.g. "1234 floes").
  void update(double done, const std::string& detail = "");
  /// The work grew (a twin run going on to its plateau): later updates count against `total`.
  void set_total(double total) { total_ = total; }
  /// Final line; called by the destructor if not called explicitly.
  void finish(const std::string& detail = "");

 private:
  using Clock = std::chrono::steady_clock;
  static constexpr double kLinePeriodS = 5.0;  // non-terminal: one line per 5 s is readable in logs
  static constexpr double kBarPeriodS = 0.1;   // terminal: 10 redraws per second

  std::string label_;
  double total_;
  Verbosity verbosity_;
  std::FILE* out_;
  bool terminal_;
  bool finished_ = false;
  double last_done_ = 0.0;
  Clock::time_point start_;
  Clock::time_point last_print_;
};

}  // namespace wavetank
