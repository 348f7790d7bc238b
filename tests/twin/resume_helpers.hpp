#pragma once
// Stop-and-resume runs for the twin's tests: a scene run whole, stopped early at a checkpoint,
// and resumed from that checkpoint, to check that the continuation is the whole run bit for bit.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <initializer_list>
#include <source_location>
#include <string>

#include "support/cli.hpp"
#include "twin/scene.hpp"
#include "twin/twin.hpp"

namespace wavetank::twin::testing {

/// When the interrupted run writes its checkpoints and when it stops (simulated seconds).
struct StopAt {
  double checkpoint_every_s = 0.0;
  double stop_after_s = 0.0;
};

/// The JSON of the three runs of stop_and_resume().
struct ResumedRun {
  nlohmann::json whole;    // uninterrupted
  nlohmann::json stopped;  // stopped at `StopAt::stop_after_s`, checkpointing on the way
  nlohmann::json resumed;  // continued from the stopped run's last checkpoint to the end
};

/// Runs `s` whole, then stopped at `at` (checkpointing every `at.checkpoint_every_s`), then
/// resumed from that checkpoint, each with `options` (whose checkpoint, resume and stop settings
/// are replaced). The checkpoint lives in a scratch directory removed on return.
inline ResumedRun stop_and_resume(const Scene& s, const StopAt& at,
                                  const SimulationOptions& options = {}) {
  EXPECT_LT(at.stop_after_s, s.run.max_duration_s.value_or(s.run.duration_s))
      << "the interrupted run would not stop early";
  const wavetank::testing::ScratchDir dir;
  ResumedRun r;
  SimulationOptions whole = options;
  whole.checkpoint_path.clear();
  whole.resume_path.clear();
  whole.stop_after_s = 0.0;
  r.whole = simulate(s, whole);
  SimulationOptions first = whole;
  first.checkpoint_path = dir.file("stopped.ckpt");
  first.checkpoint_every_s = at.checkpoint_every_s;
  first.stop_after_s = at.stop_after_s;
  r.stopped = simulate(s, first);
  SimulationOptions second = whole;
  second.resume_path = first.checkpoint_path;
  r.resumed = simulate(s, second);
  return r;
}

/// EXPECT_EQ of each field (a JSON pointer: "/feeder/rows") of the whole and the resumed run;
/// a field missing from either fails. Failures carry the caller's line.
inline void expect_resumed_equal(
    const ResumedRun& r, std::initializer_list<const char*> fields,
    const std::source_location& where = std::source_location::current()) {
  const ::testing::ScopedTrace trace(where.file_name(), static_cast<int>(where.line()),
                                     "expect_resumed_equal");
  for (const char* field : fields) {
    const nlohmann::json::json_pointer p(field);
    if (!r.whole.contains(p) || !r.resumed.contains(p)) {
      ADD_FAILURE() << field << " is missing from the whole or the resumed run";
      continue;
    }
    EXPECT_EQ(r.whole.at(p), r.resumed.at(p)) << field;
  }
}

}  // namespace wavetank::twin::testing
