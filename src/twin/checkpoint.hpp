#pragma once
// The twin's checkpoint file (`wavetank twin --checkpoint FILE --every S`, `--resume FILE`),
// format WAVETANK-TWIN-CHECKPOINT-4: the simulation block (Simulation::serialize) and the probe
// block (the run's Accumulators, then a tagged far_flux record), sized and checksummed; the
// layout is at write_checkpoint (checkpoint.cpp). Internal to the twin (twin.cpp simulate);
// docs/twin.md, docs/reliability.md.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "twin/feeder.hpp"
#include "twin/scene.hpp"

namespace wavetank::twin {

class Simulation;

/// What simulate() measures along the run, all of which a checkpoint carries (a resumed run
/// continues the same sums).
struct Accumulators {
  std::vector<double> t, h, x0_t, x0;
  double drift_sum = 0.0, drift_weight = 0.0;
  double kinetic_max = 0.0;
  long contact_samples = 0;
  double contacts_per_floe_sum = 0.0;
  // The deepest pair and wall contacts over every step (StepStats).
  double max_overlap = 0.0, max_wall_overlap = 0.0;
  // Pair contacts whose cores crossed, summed over the steps (StepStats::crossed_contacts).
  std::int64_t crossed_contact_steps = 0;
  // Floe-steps by kind: free = touching nothing (the single-layer drift), touching = in a
  // contact (the pile), dry = out of the water.
  std::int64_t floe_steps[3] = {0, 0, 0};
  // Force balance (docs/twin.md): at each thickness sample (aligned with t) the mean x force
  // per unit width the floes exerted on the barrier since the last sample, and the porosity of
  // the pile region; the running sum of barrier force over the steps since the last sample.
  std::vector<double> barrier_n_per_m, porosity;
  double barrier_sum_n = 0.0;
  std::int64_t barrier_steps = 0;
  // Over the plateau window, every step: the contact force across sections every half floe
  // size upwave of the barrier (add_compression), summed, and the steps summed.
  std::vector<double> compression_sum_n;
  std::int64_t compression_steps = 0;
};

/// The near feeder's far_flux pre-run result (feeder.hpp FarFlux) and the clock start t0 it
/// gave: a resume takes V from it instead of re-running the pre-run (docs/twin.md).
struct StoredFarFlux {
  FarFlux far_flux;
  double start_s = 0.0;
};

/// A checkpoint read and checked (magic, scene name, sizes, checksum, probe block).
struct Checkpoint {
  std::string path;
  std::string body;  // the Simulation's state (restore_simulation)
  Accumulators acc;
  std::optional<StoredFarFlux> far_flux;  // absent: not a far_flux run, or an older file
};

/// Writes the checkpoint atomically (a kill leaves the old one whole). The far_flux record is
/// written when the clock's pre-run ran (clock.far_flux.simulated_s > 0).
void write_checkpoint(const std::string& path, const Scene& scene, const Simulation& sim,
                      const Accumulators& acc, const NearFeederClock& clock);

/// Reads and checks the file and its probe block; throws InputError naming the file on a
/// missing, foreign, other-format, other-scene, truncated or corrupt one. The simulation block
/// is restored by the caller (restore_simulation, after the near feeder's clock, which may come
/// from the far_flux record).
Checkpoint read_checkpoint(const std::string& path, const Scene& scene);

/// Restores the simulation block into `sim` (forces restored, not recomputed); its errors name
/// the checkpoint file.
void restore_simulation(const Checkpoint& c, Simulation& sim);

/// Throws InputError naming the checkpoint file and run.dt_s when the restored clock (time_s
/// after `steps` steps from clock_start_s) was not stepped at this scene's dt_s: the run's end,
/// probes and feeder checks count steps, so a checkpoint resumed at another step (a changed
/// run.dt_s or dt_safety, another contact.face, or a wavetank whose step rule changed) would run
/// to the wrong time. A longer or shorter run.duration_s is fine.
void check_resumed_step(const std::string& path, double time_s, long steps, double clock_start_s,
                        double dt_s);

}  // namespace wavetank::twin
