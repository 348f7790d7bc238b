#pragma once
// Whole wave periods of a sampled record, and the frames the video's reported profile averages
// (`wavetank thickness` profile, docs/video.md "Over time"). Shared by the video analysis and by
// `synth run`'s truth, so that the truth's profile is averaged over the very frames the
// video's is (the executable links core, not the video plugin).

#include <cstddef>
#include <utility>
#include <vector>

namespace wavetank {

/// Periods in the reported profile: the last few, recent enough to show where the boundary
/// is, long enough to average out floe-scale flicker.
inline constexpr std::size_t kProfilePeriods = 3;

/// The first of `periods` whole periods in the reported profile: the last kProfilePeriods
/// (all of them when fewer). The one rule both the video analysis and profile_samples follow.
inline std::size_t first_profile_period(std::size_t periods) {
  return periods > kProfilePeriods ? periods - kProfilePeriods : 0;
}

/// Sample index ranges [first, last) of the whole periods [start + n T, start + (n + 1) T),
/// start = t_s.front() - dt / 2 (dt: the mean sample interval), T = 1 / frequency_hz, that end
/// within the record's last sample interval; periods holding no sample are skipped. Empty
/// when frequency_hz <= 0, t_s is empty or the record is shorter than one period. t_s must
/// increase.
std::vector<std::pair<std::size_t, std::size_t>> whole_periods(const std::vector<double>& t_s,
                                                               double frequency_hz);

/// Sample range [first, last) of the reported profile: the last kProfilePeriods whole periods
/// (all of them when fewer), or the whole record when it holds no whole period.
std::pair<std::size_t, std::size_t> profile_samples(const std::vector<double>& t_s,
                                                    double frequency_hz);

}  // namespace wavetank
