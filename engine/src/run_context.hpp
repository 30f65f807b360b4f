// One run of an operation: progress, cancellation, log, timings, report and error.
#pragma once

#include <delone/plugin.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <vector>

struct delone_job_t {
  std::atomic<int> cancelled{0};
};

struct delone_context_t {
  delone_engine engine = nullptr;
  delone_run_options options{};
  std::atomic<bool> cancelled{false};
  std::mutex mutex; // plugins may report from TBB worker threads
  nlohmann::json report = nlohmann::json::object();
  nlohmann::json timings = nlohmann::json::object();
  std::string error;
  delone_status error_status = DELONE_OK;
  // An operation whose schema has `time_limit` stops at the first progress call past it.
  double time_limit = 0; // seconds; 0: none
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  std::atomic<bool> timed_out{false};
  std::string stage; // the last stage reported, for the time limit's message
  // Reports on their way to the calling thread (progress_pump.hpp), under `mutex`.
  struct Event {
    bool is_log = false;
    delone_log_level level = DELONE_LOG_INFO;
    double fraction = 0;
    std::string text; // the stage, or the log message
  };
  std::atomic<int64_t> last_poll_ns{0}; // for DELONE_TRACE_POLLS
  double trace_fraction = 0;
  bool pumped = false; // set before the operation starts, cleared after it ends
  bool finished = false;
  std::vector<Event> events;
  uint64_t posted = 0, delivered = 0; // events queued and handed to the host so far
  std::condition_variable wake, handed;
};

// The longest the host waits to hear from a run with a progress callback.
inline constexpr std::chrono::milliseconds kHeartbeat{100};

struct delone_report_t {
  std::string json;
  std::string message;
  delone_status status = DELONE_OK;
};
