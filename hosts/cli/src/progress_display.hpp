// Progress of a run: a bar on a terminal, JSON lines for hosts, or nothing.
#pragma once

#include <delone/delone.h>

#include <chrono>
#include <string>

namespace delone::cli {

enum class ProgressMode { Auto, Bar, Json, None };

ProgressMode parse_progress_mode(const std::string& s); // throws std::invalid_argument

class ProgressDisplay {
public:
  explicit ProgressDisplay(ProgressMode mode);
  void update(double fraction, const char* stage);
  void log(delone_log_level level, const char* message);
  void finish(delone_status status, const std::string& message);

private:
  ProgressMode mode_;
  std::chrono::steady_clock::time_point start_, last_;
  bool drawn_ = false;
  int last_percent_ = -1;
  std::string last_stage_;
};

} // namespace delone::cli
