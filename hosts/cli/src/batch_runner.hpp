// Runs a batch's jobs, each in a child process (`delone run`), at most `jobs` at a time: a
// per-job timeout and memory limit, progress from the children's JSON lines, and a record of
// how each job ended. A job that fails, crashes, hangs or runs out of memory fails alone.
#pragma once

#include "batch_jobs.hpp"
#include "progress_display.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace delone::cli {

struct BatchOptions {
  unsigned jobs = 1;
  double timeout_seconds = 0; // 0: none
  uint64_t memory_bytes = 0;  // address-space limit per job; 0: none
  bool resume = false;
  ProgressMode progress = ProgressMode::Auto;
  std::string program;                  // the delone executable the jobs run
  std::vector<std::string> engine_args; // --plugin-dir ... before `run`
  size_t total = 0;                     // jobs in the whole (unsharded) batch, for the records
};

// One summary line: index, total, inputs, output, report, op, status (ok, skipped, failed,
// cancelled), seconds, and for failures `failure` (exit, signal, timeout, memory) and `reason`.
using JobRecord = nlohmann::json;

// Set from a signal handler: stop starting jobs, cancel running ones (SIGTERM to each).
extern std::atomic<bool> batch_interrupted;

std::vector<JobRecord> run_batch(const std::vector<BatchJob>& jobs, const BatchOptions& options,
                                 const std::function<void(const JobRecord&)>& on_record);

} // namespace delone::cli
