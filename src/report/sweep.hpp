#pragma once
// `wavetank sweep CASES.yaml --out DIR`: many twin cases, resumable, spread over ranks.
//
// CASES.yaml:  cases: [{scene: path/to/a.scene.yaml, name: a, group: frictionless}, ...]
// (paths relative to CASES.yaml; name defaults to the scene file's stem; group is optional).
// Each finished case is DIR/cases/<name>.json, written atomically with the hash of its scene
// file: a killed sweep restarted skips every case whose file exists with a matching hash. With
// `--checkpoint-every S` a case writes DIR/cases/<name>.<scene hash>.ckpt every S simulated
// seconds, and a restarted sweep continues an unfinished case from it (the case file then says
// "resumed": true, and its case_cpu_s and case_wall_s are those of the last part).
// Ranks: under mpirun (OMPI_COMM_WORLD_RANK/SIZE), an MPICH/Hydra launcher (PMI_RANK/SIZE) or
// Slurm (SLURM_PROCID/NTASKS), with no MPI library needed. When the launcher also names the
// launch (OpenMPI's PMIX_NAMESPACE, Slurm's job and step; WAVETANK_SWEEP_LAUNCH for any
// launcher), the ranks claim cases in file order, each taking the next unclaimed one when it
// is free (an exclusively created DIR/claims/<name>.<launch> file), so a rank that drew short
// cases goes on to others: list the longest cases first. Claims of another launch are ignored,
// so a killed sweep's cases run again on the next launch. Without a launch name case i runs on
// rank i mod size. Whichever rank finds every case done writes DIR/results.csv and
// DIR/results.json (and removes DIR/claims).
// results.csv columns: name, group, wave_height_m, wavelength_m, floe_diameter_m, thickness_m
// (h_eq), case_wall_s, steps, floes, equilibrium_reached (1 / 0: the twin's plateau test);
// results.json's rows add case_cpu_s (the rank's process CPU over the case, all threads; also
// in the case file) and floe_steps (the twin's free + touching floe-steps), and its
// total_case_cpu_s sums the first;
// `wavetank fit` and `wavetank campaign --field` read it as it is.

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace wavetank::report {

struct SweepCase {
  std::string name;
  std::string scene_path;
  std::string group;
  // Set by run_sweep for the runner: where the case's checkpoints go
  // (DIR/cases/<name>.<scene hash>.ckpt; removed when the case finishes).
  std::string checkpoint_path;
  // Set by the runner: the case continued from that checkpoint (recorded in the case file).
  bool resumed = false;
};

/// Reads and validates CASES.yaml (InputError naming the key on bad input).
std::vector<SweepCase> read_cases(const std::string& path);

struct RankInfo {
  int rank = 0;
  int size = 1;
  std::string source = "local";  // which environment variables gave the rank
  std::string launch;            // the same in every rank of one launch ("": unknown, round robin)
};
/// The rank of this process from the launcher's environment; local (0 of 1) otherwise. The
/// launch name from WAVETANK_SWEEP_LAUNCH if set, else from the launcher (OpenMPI:
/// PMIX_NAMESPACE or OMPI_MCA_ess_base_jobid, with OMPI_MCA_orte_hnp_uri; Slurm: SLURM_JOB_ID
/// and SLURM_STEP_ID).
RankInfo detect_rank();

/// Runs one case; returns the twin's JSON (and sets `resumed` if it continued a checkpoint).
using CaseRunner = std::function<nlohmann::json(SweepCase&)>;
/// Extracts the fit-table row (wave_height_m, wavelength_m, floe_diameter_m, thickness_m) from
/// a case's result; fields it cannot find are left null.
using RowExtractor = std::function<nlohmann::json(const SweepCase&, const nlohmann::json&)>;

struct SweepOutcome {
  std::size_t ran = 0, skipped = 0, failed = 0, other_ranks = 0;
  std::vector<std::string> ran_cases;  // the names this rank ran (or tried: failures too)
  bool table_written = false;
  nlohmann::json summary;
};

SweepOutcome run_sweep(const std::vector<SweepCase>& cases, const std::string& out_dir,
                       const RankInfo& rank, const CaseRunner& run_case,
                       const RowExtractor& row_of);

}  // namespace wavetank::report
