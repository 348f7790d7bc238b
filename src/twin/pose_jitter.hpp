#pragma once
// The seeded pose perturbation of placed floes (docs/scenes.md supply.heave_jitter_m and
// supply.tilt_jitter_deg; why: docs/twin.md "Seed ensembles of the tank presets"). A closed
// cover (C = 1) has no room for the in-plane position jitter, so without it every seed gives
// the same run; a small heave offset and tilt of each placed floe stand for the lab's
// unresolved initial conditions and seed the pile's chaos without changing the pile.

#include <Eigen/Geometry>

#include <random>

#include "twin/scene.hpp"

namespace wavetank::twin {

struct PoseJitter {
  double heave_m = 0.0;  // added to the floe's height
  // A turn about a horizontal world axis, applied after the floe's own orientation.
  Eigen::Quaterniond tilt = Eigen::Quaterniond::Identity();
};

/// One floe's perturbation: heave uniform in [-heave_jitter_m, heave_jitter_m]; the tilt vector
/// (angle x horizontal axis) uniform over the disc of radius tilt_jitter_rad, so the tilt never
/// exceeds it. An amplitude of 0 draws nothing from `rng`: a scene without the keys keeps the
/// random sequence (and so the bytes) it had before they existed.
PoseJitter draw_pose_jitter(const SupplySpec& supply, std::mt19937_64& rng);

}  // namespace wavetank::twin
