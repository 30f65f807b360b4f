// One run of an operation: progress, cancellation, log, timings, report and error.
#pragma once

#include <delone/plugin.h>

#include <nlohmann/json.hpp>

#include <atomic>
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
};

struct delone_report_t {
  std::string json;
  std::string message;
  delone_status status = DELONE_OK;
};
