#pragma once
// A plan as Slurm job arrays: one task per sequence to make, one task per run. Each task calls
// this same pgdvio binary (`bench --make-sequence N` / `bench --run-task N`, on the plan in the
// output folder), so a cluster does exactly what a local bench does; `bench --collect` then
// builds the tables. Paths are absolute: the nodes must see the output folder and the binary
// at the same paths (a shared file system).
#include <filesystem>
#include <string>
#include <vector>

#include "pgdvio/suite/plan.hpp"

namespace pgdvio::suite {

struct SlurmScripts {
  std::filesystem::path make_script;  ///< "" when no sequence needs making
  std::filesystem::path run_script;
  std::filesystem::path submit_script;  ///< submits both, the runs after the sequences
  std::size_t make_tasks = 0;
  std::size_t run_tasks = 0;
};

/// Writes OUT/slurm/{make-sequences,runs}.sbatch and submit.sh.
SlurmScripts write_slurm_scripts(const Plan& plan);

/// Indices into plan.sequences of the sequences a task has to make (simulated or given an IMU),
/// one per cache folder.
std::vector<std::size_t> sequences_to_make(const Plan& plan);

/// Submits with `sbatch` (found on PATH): the sequence array first, then the run array with
/// --dependency=afterany on it (a run task makes a sequence that is still missing itself).
/// Returns the job ids; throws InputError with sbatch's message when it fails.
std::vector<std::string> submit_slurm(const Plan& plan, const SlurmScripts& scripts);

}  // namespace pgdvio::suite
