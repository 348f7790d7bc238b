// Whole wave periods of a record and the frames of the video's reported profile
// (core/periods.hpp), against the windows counted by hand.
#include "core/periods.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

std::vector<double> frame_times(double t0_s, double fps, int frames) {
  std::vector<double> t(frames);
  for (int k = 0; k < frames; ++k) t[k] = t0_s + k / fps;
  return t;
}

}  // namespace

// synth run's default video of the tank runs: 100 frames at 10 fps from 20.1 s, f = 0.86 Hz.
// Periods start at 20.05 s (half a frame before the first) and last T = 1/0.86 s; the 8th
// ends at 29.352 s, the 9th would end at 30.515 s, after the last frame's interval (30.05 s).
TEST(WholePeriods, CountsPeriodsFromTheFirstFrame) {
  const auto t = frame_times(20.1, 10.0, 100);
  const auto w = wavetank::whole_periods(t, 0.86);
  ASSERT_EQ(w.size(), 8u);
  const double start = 20.05, period = 1.0 / 0.86;
  std::size_t next = 0;
  for (std::size_t n = 0; n < w.size(); ++n) {
    EXPECT_EQ(w[n].first, next) << n;  // contiguous
    EXPECT_GT(w[n].second, w[n].first) << n;
    EXPECT_GE(t[w[n].first], start + n * period) << n;
    EXPECT_LT(t[w[n].second - 1], start + (n + 1) * period) << n;
    next = w[n].second;
  }
  EXPECT_EQ(w.back().second, 93u);  // 29.3 s is the last frame before 29.352 s
}

TEST(ProfileSamples, AreTheLastThreeWholePeriods) {
  const auto t = frame_times(20.1, 10.0, 100);
  const auto [first, end] = wavetank::profile_samples(t, 0.86);
  // From 20.05 + 5 T = 25.864 s (frame 58, 25.9 s) to before 20.05 + 8 T (frame 92, 29.3 s).
  EXPECT_EQ(first, 58u);
  EXPECT_EQ(end, 93u);
  EXPECT_EQ(wavetank::kProfilePeriods, 3u);
}

TEST(ProfileSamples, ShortOrUnknownRecordsAverageEverything) {
  const auto t = frame_times(0.0, 10.0, 30);  // 3 s
  // Unknown frequency, or a period longer than the record: the whole record.
  EXPECT_TRUE(wavetank::whole_periods(t, 0.0).empty());
  EXPECT_EQ(wavetank::profile_samples(t, 0.0), (std::pair<std::size_t, std::size_t>{0, 30}));
  EXPECT_EQ(wavetank::profile_samples(t, 0.2), (std::pair<std::size_t, std::size_t>{0, 30}));
  // Two whole 1.4 s periods (the third would end at 4.15 s): both, 28 frames.
  EXPECT_EQ(wavetank::whole_periods(t, 1.0 / 1.4).size(), 2u);
  EXPECT_EQ(wavetank::profile_samples(t, 1.0 / 1.4), (std::pair<std::size_t, std::size_t>{0, 28}));
  EXPECT_TRUE(wavetank::whole_periods({}, 1.0).empty());
}
