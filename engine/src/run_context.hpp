// One run of an operation: progress, cancellation, log, timings, report and error.
#pragma once

#include <delone/plugin.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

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
  double last_fraction = 0;
  // An operation whose schema has `time_limit` stops at the first progress call past it.
  double time_limit = 0; // seconds; 0: none
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  std::atomic<bool> timed_out{false};
  std::string stage; // the last stage reported, for the time limit's message
  // When the host last heard of the run (steady-clock nanoseconds): a plugin's cancellation
  // polls between its progress reports forward the last fraction and stage again once this is
  // kHeartbeat old, so a host hears from a run at least that often while the plugin polls.
  std::atomic<int64_t> last_report_ns{0};
};

inline constexpr std::chrono::milliseconds kHeartbeat{100};

struct delone_report_t {
  std::string json;
  std::string message;
  delone_status status = DELONE_OK;
};
