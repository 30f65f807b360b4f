// `delone batch --slurm`: the batch as a Slurm job array, one shard per array task. The CLI
// writes the whole job list as a manifest of absolute paths and an sbatch script beside it,
// then submits it (or only writes it, for a site's own submission).
#pragma once

#include "batch_jobs.hpp"

#include <string>
#include <vector>

namespace delone::cli {

struct SlurmPlan {
  std::string dir;  // holds manifest.jsonl, batch.sbatch, logs/, summary-<task>.jsonl
  size_t tasks = 0; // array tasks (shards)
  unsigned jobs_per_task = 1;
  double timeout_seconds = 0;
  std::string memory; // as given to --memory
  bool resume = false;
  std::string program; // absolute path of delone
  std::vector<std::string> engine_args;
  std::vector<std::string> sbatch_args; // extra #SBATCH lines' arguments (--partition=...)
};

// Writes manifest.jsonl and batch.sbatch into plan.dir; returns the script's path.
// Throws std::runtime_error.
std::string write_slurm_batch(const std::vector<BatchJob>& jobs, const SlurmPlan& plan);

// Runs `sbatch --parsable SCRIPT`; returns the job id. Throws std::runtime_error with
// sbatch's own message.
std::string submit_sbatch(const std::string& script);

} // namespace delone::cli
