// `delone batch` and `delone batch merge`.
#pragma once

#include <delone/delone.hpp>

#include <string>
#include <vector>

namespace delone::cli {

struct BatchArgs {
  std::vector<std::string> sources;
  std::string manifest;
  bool recursive = false;
  std::string op;
  std::vector<std::string> sets;
  std::string params_file;
  std::string output_pattern, report_pattern, summary;
  unsigned jobs = 1;
  double timeout = 0;
  std::string memory = "auto";
  bool resume = false;
  std::string shard;
  std::string progress = "auto";
  bool slurm = false, slurm_no_submit = false;
  std::string slurm_dir = "delone-slurm";
  unsigned slurm_tasks = 0;
  std::vector<std::string> sbatch_args;
  std::vector<std::string> engine_args; // --plugin-dir / --no-default-plugins, for the jobs
};

int command_batch(const Engine& engine, const BatchArgs& args);
int command_batch_merge(const std::vector<std::string>& summaries, const std::string& output);

// "4G", "512M", "800K", bytes; "none" or 0 = no limit; "auto" = physical memory / jobs.
// Throws std::invalid_argument.
uint64_t parse_memory(const std::string& text, unsigned jobs);

} // namespace delone::cli
