#include "progress_display.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <stdexcept>
#include <unistd.h>

namespace delone::cli {

ProgressMode parse_progress_mode(const std::string& s) {
  if (s == "auto") return ProgressMode::Auto;
  if (s == "bar") return ProgressMode::Bar;
  if (s == "json") return ProgressMode::Json;
  if (s == "none") return ProgressMode::None;
  throw std::invalid_argument("--progress must be auto, bar, json or none, not '" + s + "'");
}

ProgressDisplay::ProgressDisplay(ProgressMode mode) : mode_(mode) {
  if (mode_ == ProgressMode::Auto) mode_ = ::isatty(STDERR_FILENO) ? ProgressMode::Bar : ProgressMode::None;
  start_ = last_ = std::chrono::steady_clock::now();
}

void ProgressDisplay::update(double fraction, const char* stage) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const int percent = static_cast<int>(fraction * 100.0);
  if (mode_ == ProgressMode::Json) {
    // At most one line per percent and stage, so hosts are not flooded.
    if (percent == last_percent_ && last_stage_ == stage) return;
    last_percent_ = percent;
    last_stage_ = stage;
    nlohmann::json j = {{"type", "progress"}, {"fraction", fraction}, {"stage", stage}, {"elapsed", elapsed}};
    std::fprintf(stderr, "%s\n", j.dump().c_str());
    std::fflush(stderr);
    return;
  }
  if (mode_ != ProgressMode::Bar) return;
  if (percent == last_percent_ && last_stage_ == stage &&
      std::chrono::duration<double>(now - last_).count() < 0.2)
    return;
  last_ = now;
  last_percent_ = percent;
  last_stage_ = stage;
  const int width = 30, filled = static_cast<int>(fraction * width);
  std::string bar(filled, '#');
  bar.resize(width, '-');
  std::fprintf(stderr, "\r\033[K%-14.14s [%s] %3d%%  %.1fs", stage, bar.c_str(), percent, elapsed);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressDisplay::log(delone_log_level level, const char* message) {
  static const char* names[] = {"debug", "info", "warning", "error"};
  const char* name = names[level >= 0 && level <= 3 ? level : 1];
  if (mode_ == ProgressMode::Json) {
    nlohmann::json j = {{"type", "log"}, {"level", name}, {"message", message}};
    std::fprintf(stderr, "%s\n", j.dump().c_str());
    return;
  }
  if (level < DELONE_LOG_WARNING && mode_ == ProgressMode::None) return;
  if (drawn_) std::fprintf(stderr, "\r\033[K");
  std::fprintf(stderr, "delone: %s: %s\n", name, message);
}

void ProgressDisplay::finish(delone_status status, const std::string& message) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (mode_ == ProgressMode::Json) {
    nlohmann::json j = {
        {"type", "done"}, {"status", delone_status_name(status)}, {"message", message}, {"elapsed", elapsed}};
    std::fprintf(stderr, "%s\n", j.dump().c_str());
    return;
  }
  if (drawn_) std::fprintf(stderr, "\r\033[K");
}

} // namespace delone::cli
