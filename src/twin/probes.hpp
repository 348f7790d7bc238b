#pragma once
// Probes as in the paper: pile thickness (top of the topmost minus bottom of the bottommost
// floe) at points along the centre line, running-average smoothed; the rafted zone's
// thickness and its upwave boundary x0 (midpoint of the transition, where h crosses
// (h_zone + C0 d) / 2); the plateau test for equilibrium; free-floe drift speed.

#include <string>
#include <vector>

#include "twin/simulation.hpp"

namespace wavetank::twin {

struct Profile {
  std::vector<double> x_m, thickness_m;
  std::vector<double> raw_thickness_m;  // before the running average (volumes: pile_porosity)
};

struct RaftedZone {
  bool present = false;  // a zone thicker than 1.5 x the incoming cover is at the barrier
  double thickness_m = 0.0;
  double x0_m = 0.0;  // tank coordinate of the boundary (barrier when no zone)
};

struct Plateau {
  bool reached = false;
  double mean_m = 0.0, sd_m = 0.0;
  double relative_change = 0.0;  // trend across the window / mean
  double window_s = 0.0;
};

/// Smoothed thickness profile of the current state. Across the width `lines` parallel lines
/// are sampled and averaged (a periodic strip a few floes wide is noisy on one line).
Profile thickness_profile(const Simulation& sim, int points, double x_from_m, double x_to_m,
                          double smoothing_m, int lines);

/// Rafted zone against the barrier for a profile; `cover_m` = C0 d of the incoming floes.
/// `barrier_gap_m`: the strip next to the barrier that the wave's orbital excursion keeps
/// emptying (floes follow the water away from the wall every period); it is left out of the
/// seed and of the zone mean, so the zone is the pile's thickness, not the pile's phase.
RaftedZone rafted_zone(const Profile& profile, double cover_m, double floe_size_m,
                       double barrier_gap_m = 0.0);

/// Porosity of the pile between x_from_m and x_to_m: 1 - (floe volume) / (width x the integral
/// of the profile's unsmoothed thickness: the running average would move volume across the
/// range's ends). A floe counts with the fraction of its x extent
/// [x - size/2, x + size/2] inside the range (a flat, unrotated block's; the edges' error is
/// about a floe's tilt or yaw over the range). NaN when the profile encloses no volume.
double pile_porosity(const Simulation& sim, const Profile& profile, double x_from_m, double x_to_m);

/// Adds to sum_n[k - 1] the x force that the floes upwave of the section x = barrier_x_m -
/// k spacing_m (k = 1..sum_n.size()) exert through their contacts on the floes downwave of it
/// (by centre; positive = compression) in the last force pass. For the floes downwave of a
/// section, this plus their own load is what the barrier carries.
void add_compression(const Simulation& sim, double barrier_x_m, double spacing_m,
                     std::vector<double>& sum_n);

/// Mean and sample sd of the finite v[i] whose t[i] lies within the last `window_s` of t (the
/// plateau window); mean NaN and sd 0 when there is none.
struct WindowStats {
  double mean = 0.0, sd = 0.0;
  long count = 0;
};
WindowStats window_stats(const std::vector<double>& t_s, const std::vector<double>& v,
                         double window_s);

/// Plateau test on a history: over the last `window_s`, the least-squares trend times the
/// window must stay below `tolerance` of the mean.
Plateau plateau(const std::vector<double>& t_s, const std::vector<double>& h_m, double window_s,
                double tolerance);

/// Where a run may end (run.max_duration_s, docs/twin.md "Runs to the plateau"): at duration_s +
/// n window_s for n = 0 .. extensions(), the ends not beyond max_duration_s (a part-window
/// end would average the compression profile over less than the plateau window). The run stops
/// at the first end whose last window is a plateau.
struct ExtensionPlan {
  double duration_s = 0.0, window_s = 0.0, max_duration_s = 0.0;
  /// Whole windows that fit between duration_s and max_duration_s (at most kMaxExtensions).
  int extensions() const;
  double end_s(int n) const { return duration_s + n * window_s; }
  static constexpr int kMaxExtensions = 100000;
};

/// Least-squares slope of y(t) (NaN when fewer than 3 points).
double trend(const std::vector<double>& t, const std::vector<double>& y);

}  // namespace wavetank::twin
