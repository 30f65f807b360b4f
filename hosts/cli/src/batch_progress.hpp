// Progress of a batch: on a terminal one redrawn line (files done, current files, elapsed,
// ETA); with --progress json, JSON lines on stderr; and always one line per finished file on
// stdout.
#pragma once

#include "progress_display.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <string>
#include <vector>

namespace delone::cli {

struct RunningFile {
  std::string input;
  double fraction = 0;
  std::string stage;
};

class BatchProgress {
public:
  BatchProgress(ProgressMode mode, size_t jobs);
  // At most every 200 ms (or when `force`).
  void update(const std::vector<RunningFile>& running, bool force = false);
  void job_done(const nlohmann::json& record);
  void finish();

private:
  void clear_line();
  ProgressMode mode_;
  size_t jobs_, done_ = 0, failed_ = 0, skipped_ = 0;
  std::chrono::steady_clock::time_point start_, last_;
  bool drawn_ = false;
};

} // namespace delone::cli
