#include "batch_progress.hpp"

#include <cstdio>
#include <filesystem>
#include <unistd.h>

namespace delone::cli {

namespace {

std::string clock_text(double seconds) {
  if (seconds < 0) return "--:--";
  const long s = long(seconds + 0.5);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

} // namespace

BatchProgress::BatchProgress(ProgressMode mode, size_t jobs) : mode_(mode), jobs_(jobs) {
  if (mode_ == ProgressMode::Auto) mode_ = ::isatty(STDERR_FILENO) ? ProgressMode::Bar : ProgressMode::None;
  start_ = last_ = std::chrono::steady_clock::now();
}

void BatchProgress::clear_line() {
  if (drawn_) std::fprintf(stderr, "\r\033[K");
  drawn_ = false;
}

void BatchProgress::update(const std::vector<RunningFile>& running, bool force) {
  if (mode_ != ProgressMode::Bar && mode_ != ProgressMode::Json) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && std::chrono::duration<double>(now - last_).count() < 0.2) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  // Work done in files actually run (skipped ones cost nothing), the running ones in part.
  double work = double(done_ - skipped_);
  for (const RunningFile& r : running)
    work += r.fraction;
  const double to_run = double(jobs_ - skipped_);
  const double eta = work > 0.01 ? elapsed * (to_run - work) / work : -1;
  if (mode_ == ProgressMode::Json) {
    nlohmann::json files = nlohmann::json::array();
    for (const RunningFile& r : running)
      files.push_back({{"input", r.input}, {"fraction", r.fraction}, {"stage", r.stage}});
    const nlohmann::json j = {{"type", "batch_progress"},
                              {"done", done_},
                              {"failed", failed_},
                              {"skipped", skipped_},
                              {"total", jobs_},
                              {"elapsed", elapsed},
                              {"eta", eta < 0 ? nlohmann::json() : nlohmann::json(eta)},
                              {"running", files}};
    std::fprintf(stderr, "%s\n", j.dump().c_str());
    std::fflush(stderr);
    return;
  }
  std::string current;
  for (const RunningFile& r : running) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s%s %d%%", current.empty() ? "" : ", ",
                  std::filesystem::path(r.input).filename().string().substr(0, 40).c_str(),
                  int(r.fraction * 100));
    current += buf;
  }
  std::fprintf(stderr, "\r\033[K[%zu/%zu]%s elapsed %s ETA %s  %s", done_, jobs_,
               failed_ ? (" " + std::to_string(failed_) + " failed").c_str() : "",
               clock_text(elapsed).c_str(), clock_text(eta).c_str(), current.substr(0, 120).c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void BatchProgress::job_done(const nlohmann::json& record) {
  ++done_;
  const std::string status = record.value("status", "");
  if (status == "skipped") ++skipped_;
  if (status == "failed" || status == "cancelled") ++failed_;
  clear_line();
  std::string inputs;
  for (const auto& in : record.value("inputs", nlohmann::json::array()))
    inputs += (inputs.empty() ? "" : " + ") + in.get<std::string>();
  const std::string output = record.value("output", "");
  const auto r = record.find("report");
  const std::string report_path = r != record.end() && r->is_string() ? r->get<std::string>() : "";
  // A job that ends before its run (an unreadable input) or dies writes no report.
  const std::string report = report_path.empty() ? "no report" : "report " + report_path;
  if (status == "ok" || status == "skipped") {
    std::printf("%-9s %7.2f s  %s -> %s  (%s)\n", status.c_str(), record.value("seconds", 0.0),
                inputs.c_str(), output.empty() ? report_path.c_str() : output.c_str(), report.c_str());
  } else {
    std::printf("%-9s %7.2f s  %s: %s  (%s)\n", status.c_str(), record.value("seconds", 0.0), inputs.c_str(),
                record.value("reason", "").c_str(), report.c_str());
  }
  std::fflush(stdout);
  if (mode_ == ProgressMode::Json) {
    nlohmann::json j = record;
    j["type"] = "job";
    std::fprintf(stderr, "%s\n", j.dump().c_str());
    std::fflush(stderr);
  }
}

void BatchProgress::finish() {
  clear_line();
}

} // namespace delone::cli
