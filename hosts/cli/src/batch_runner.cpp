#include "batch_runner.hpp"

#include "batch_progress.hpp"
#include "child_process.hpp"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <memory>

#include <poll.h>

namespace delone::cli {

std::atomic<bool> batch_interrupted{false};

namespace {

using Clock = std::chrono::steady_clock;

// A job cancelled by SIGTERM (timeout, Ctrl-C) gets this long to stop cleanly before SIGKILL.
constexpr double kGraceSeconds = 2.0;

struct Running {
  const BatchJob* job = nullptr;
  std::unique_ptr<ChildProcess> child;
  Clock::time_point start, term_sent;
  RunningFile file;
  std::string done_message, last_error, last_line;
  bool timed_out = false, cancelled = false, term = false, killed = false;
};

JobRecord base_record(const BatchJob& job, const BatchOptions& o) {
  return {{"index", job.index},   {"total", o.total},     {"inputs", job.inputs},
          {"output", job.output}, {"report", job.report}, {"op", job.op}};
}

std::vector<std::string> job_argv(const BatchJob& job, const BatchOptions& o) {
  std::vector<std::string> a = {o.program};
  a.insert(a.end(), o.engine_args.begin(), o.engine_args.end());
  a.insert(a.end(), {"run", job.op});
  for (const std::string& in : job.inputs)
    a.insert(a.end(), {"-i", in});
  if (!job.output.empty()) a.insert(a.end(), {"-o", job.output});
  a.insert(a.end(), {"--params-json", job.params.dump(), "--report", job.report, "--progress", "json"});
  return a;
}

void take_lines(Running& r, const std::vector<std::string>& lines) {
  for (const std::string& line : lines) {
    if (line.empty()) continue;
    if (line.front() == '{') {
      const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_object()) {
        const std::string type = j.value("type", "");
        if (type == "progress") {
          r.file.fraction = j.value("fraction", r.file.fraction);
          r.file.stage = j.value("stage", r.file.stage);
        } else if (type == "done") {
          r.done_message = j.value("message", "");
        } else if (type == "log" && j.value("level", "") == "error") {
          r.last_error = j.value("message", "");
        }
        continue;
      }
    }
    static const std::string prefix = "delone: error: ";
    if (line.compare(0, prefix.size(), prefix) == 0)
      r.last_error = line.substr(prefix.size());
    else
      r.last_line = line;
  }
}

JobRecord finished_record(const Running& r, const ChildExit& e, const BatchOptions& o) {
  JobRecord rec = base_record(*r.job, o);
  const double seconds = std::chrono::duration<double>(Clock::now() - r.start).count();
  rec["seconds"] = std::round(seconds * 1000) / 1000;
  rec["peak_rss_mb"] = std::round(double(e.peak_rss_kb) / 1024 * 10) / 10;
  std::string message = !r.done_message.empty() ? r.done_message
                        : !r.last_error.empty() ? r.last_error
                                                : r.last_line;
  // A job killed before it wrote its report has none: the record says so instead of naming it.
  if (std::error_code ec; !std::filesystem::exists(r.job->report, ec)) rec["report"] = nullptr;
  if (e.exited && e.code == 0 && !r.timed_out) {
    rec["status"] = "ok";
    return rec;
  }
  rec["status"] = r.cancelled ? "cancelled" : "failed";
  if (e.exited) rec["exit_code"] = e.code;
  if (e.signal) rec["signal"] = e.signal;
  const std::string where = r.file.stage.empty() ? "" : " in stage '" + r.file.stage + "'";
  if (r.cancelled) {
    rec["failure"] = "cancelled";
    rec["reason"] = "cancelled (the batch was interrupted)";
  } else if (r.timed_out) {
    rec["failure"] = "timeout";
    rec["reason"] = "timed out after " + nlohmann::json(o.timeout_seconds).dump() + " s" + where +
                    (r.killed ? " (killed: it did not stop when cancelled)" : "");
  } else if (e.exited && e.code == 4 && message.find("out of memory") != std::string::npos) {
    rec["failure"] = "memory";
    rec["reason"] =
        message +
        (o.memory_bytes ? " (the job's limit: " + std::to_string(o.memory_bytes >> 20) + " MB)" : "");
  } else if (e.exited) {
    rec["failure"] = "exit";
    rec["reason"] = message.empty() ? "exited with code " + std::to_string(e.code) : message;
  } else {
    rec["failure"] = "signal";
    rec["reason"] =
        "crashed with signal " + std::to_string(e.signal) + " (" + strsignal(e.signal) + ")" + where +
        (e.signal == SIGKILL ? "; the kernel kills a process that exhausts memory with SIGKILL" : "") +
        (message.empty() ? "" : "; last message: " + message);
  }
  return rec;
}

} // namespace

std::vector<JobRecord> run_batch(const std::vector<BatchJob>& jobs, const BatchOptions& o,
                                 const std::function<void(const JobRecord&)>& on_record) {
  std::vector<JobRecord> records;
  BatchProgress progress(o.progress, jobs.size());
  const auto record = [&](const JobRecord& rec) {
    records.push_back(rec);
    progress.job_done(rec);
    if (on_record) on_record(rec);
  };
  std::vector<std::unique_ptr<Running>> running;
  size_t next = 0;
  bool interrupt_forwarded = false;
  const unsigned slots = std::max(1u, o.jobs);
  while ((next < jobs.size() && !batch_interrupted) || !running.empty()) {
    while (!batch_interrupted && running.size() < slots && next < jobs.size()) {
      const BatchJob& job = jobs[next++];
      if (o.resume && job_is_complete(job)) {
        JobRecord rec = base_record(job, o);
        rec["status"] = "skipped";
        rec["seconds"] = 0.0;
        record(rec);
        continue;
      }
      remove_stale_temporaries(job);
      std::error_code ec;
      for (const std::string* p : {&job.output, &job.report})
        if (!p->empty() && !std::filesystem::path(*p).parent_path().empty())
          std::filesystem::create_directories(std::filesystem::path(*p).parent_path(), ec);
      auto r = std::make_unique<Running>();
      r->job = &job;
      r->file.input = job.inputs.front();
      r->start = Clock::now();
      try {
        r->child = std::make_unique<ChildProcess>(job_argv(job, o), ChildLimits{o.memory_bytes});
      } catch (const std::exception& e) {
        JobRecord rec = base_record(job, o);
        rec["status"] = "failed";
        rec["failure"] = "exit";
        rec["reason"] = e.what();
        rec["seconds"] = 0.0;
        record(rec);
        continue;
      }
      running.push_back(std::move(r));
    }
    if (running.empty()) break;

    if (batch_interrupted && !interrupt_forwarded) {
      interrupt_forwarded = true;
      for (auto& r : running) {
        r->cancelled = r->term = true;
        r->term_sent = Clock::now();
        r->child->signal_group(SIGTERM);
      }
    }
    std::vector<pollfd> fds;
    for (auto& r : running)
      fds.push_back({r->child->stderr_fd(), POLLIN, 0});
    ::poll(fds.data(), fds.size(), 100);

    const auto now = Clock::now();
    std::vector<RunningFile> files;
    for (auto it = running.begin(); it != running.end();) {
      Running& r = **it;
      std::vector<std::string> lines;
      r.child->read_stderr(lines);
      take_lines(r, lines);
      const double age = std::chrono::duration<double>(now - r.start).count();
      if (o.timeout_seconds > 0 && age > o.timeout_seconds && !r.term) {
        r.timed_out = r.term = true;
        r.term_sent = now;
        r.child->signal_group(SIGTERM);
      }
      if (r.term && !r.killed && std::chrono::duration<double>(now - r.term_sent).count() > kGraceSeconds) {
        r.killed = true;
        r.child->signal_group(SIGKILL);
      }
      ChildExit e;
      if (r.child->poll_exit(e)) {
        lines.clear();
        r.child->read_stderr(lines);
        take_lines(r, lines);
        record(finished_record(r, e, o));
        it = running.erase(it);
        continue;
      }
      files.push_back(r.file);
      ++it;
    }
    progress.update(files);
  }
  progress.finish();
  return records;
}

} // namespace delone::cli
