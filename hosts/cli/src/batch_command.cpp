#include "batch_command.hpp"

#include "batch_jobs.hpp"
#include "batch_runner.hpp"
#include "batch_summary.hpp"
#include "cli_parameters.hpp"
#include "exit_codes.hpp"
#include "slurm_script.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <unistd.h>

namespace fs = std::filesystem;

namespace delone::cli {

namespace {

int usage_error(const std::string& message) {
  std::fprintf(stderr, "delone: error: %s\n", message.c_str());
  return kUsage;
}

std::string self_path() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the delone executable: " + ec.message());
  return p.string();
}

} // namespace

uint64_t parse_memory(const std::string& text, unsigned jobs) {
  if (text == "none" || text == "0") return 0;
  if (text == "auto") {
    const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page <= 0) return 0;
    return uint64_t(pages) * uint64_t(page) / std::max(1u, jobs);
  }
  size_t used = 0;
  double v = -1;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
  }
  const std::string unit = used < text.size() ? text.substr(used) : "";
  double scale = 1;
  if (unit == "K" || unit == "k")
    scale = 1024.0;
  else if (unit == "M" || unit == "m")
    scale = 1024.0 * 1024;
  else if (unit == "G" || unit == "g")
    scale = 1024.0 * 1024 * 1024;
  else if (unit == "T" || unit == "t")
    scale = 1024.0 * 1024 * 1024 * 1024;
  else if (!unit.empty())
    v = -1;
  if (!(v > 0) || v * scale < 64.0 * 1024 * 1024)
    throw std::invalid_argument(
        "--memory must be a size of at least 64M (e.g. 4G, 512M), 'auto' or 'none', not '" + text + "'");
  return uint64_t(v * scale);
}

int command_batch(const Engine& engine, const BatchArgs& a) {
  BatchOptions o;
  std::vector<BatchJob> jobs;
  try {
    if (a.jobs == 0) throw std::invalid_argument("--jobs must be at least 1");
    if (a.timeout < 0) throw std::invalid_argument("--timeout must be a number of seconds >= 0 (0: none)");
    o.jobs = a.jobs;
    o.timeout_seconds = a.timeout;
    o.memory_bytes = parse_memory(a.memory, a.jobs);
    o.progress = parse_progress_mode(a.progress);
    o.resume = a.resume;
    o.program = self_path();
    o.engine_args = a.engine_args;

    BatchSources s;
    s.paths = a.sources;
    s.manifest = a.manifest;
    s.recursive = a.recursive;
    s.op = a.op;
    s.output_pattern = a.output_pattern;
    s.report_pattern = a.report_pattern;
    if (!a.op.empty()) {
      const OperationInfo info = engine.operation(a.op);
      s.params = parameters_from_cli(nlohmann::json::parse(info.schema_json), a.params_file, a.sets);
    } else if (!a.sets.empty() || !a.params_file.empty()) {
      throw std::invalid_argument("--set and --params need --op (a manifest line carries its own 'params')");
    }
    jobs = expand_batch(s, [&](const std::string& op) {
      try {
        return bool(engine.operation(op).flags & DELONE_OP_PRODUCES_MESH);
      } catch (const Exception& e) {
        throw std::invalid_argument(e.what());
      }
    });
    // Every job's parameters and input count are checked before any runs: a typo in a
    // manifest fails the batch at once, not after hours.
    for (const BatchJob& j : jobs) {
      const OperationInfo info = engine.operation(j.op);
      try {
        engine.validate(j.op, j.params.dump());
      } catch (const Exception& e) {
        throw std::invalid_argument("job " + std::to_string(j.index) + " (" + j.inputs.front() +
                                    "): " + e.what());
      }
      if (j.inputs.size() < info.min_inputs || j.inputs.size() > info.max_inputs)
        throw std::invalid_argument(
            "job " + std::to_string(j.index) + ": '" + j.op + "' takes " + std::to_string(info.min_inputs) +
            (info.max_inputs != info.min_inputs ? " to " + std::to_string(info.max_inputs) : "") +
            " input(s), got " + std::to_string(j.inputs.size()));
    }
    o.total = jobs.size();
    if (a.slurm) {
      if (!a.shard.empty()) throw std::invalid_argument("--slurm makes its own shards: leave out --shard");
      SlurmPlan plan;
      plan.dir = fs::absolute(a.slurm_dir).string();
      plan.tasks =
          a.slurm_tasks ? std::min<size_t>(a.slurm_tasks, jobs.size()) : std::min<size_t>(jobs.size(), 16);
      plan.jobs_per_task = a.jobs;
      plan.timeout_seconds = a.timeout;
      plan.memory = a.memory;
      plan.resume = a.resume;
      plan.program = o.program;
      for (size_t i = 0; i < a.engine_args.size(); ++i)
        plan.engine_args.push_back(i > 0 && a.engine_args[i - 1] == "--plugin-dir"
                                       ? fs::absolute(a.engine_args[i]).string()
                                       : a.engine_args[i]);
      plan.sbatch_args = a.sbatch_args;
      const std::string script = write_slurm_batch(jobs, plan);
      const std::string merge =
          "delone batch merge -o " + plan.dir + "/summary.jsonl " + plan.dir + "/summary-*.jsonl";
      if (a.slurm_no_submit) {
        std::printf("wrote %s (%zu jobs in %zu array tasks); submit it with: sbatch %s\nthen: %s\n",
                    script.c_str(), jobs.size(), plan.tasks, script.c_str(), merge.c_str());
        return kOk;
      }
      const std::string id = submit_sbatch(script);
      std::printf("submitted Slurm job %s: %zu jobs in %zu array tasks (%s)\nwhen it ends: %s\n", id.c_str(),
                  jobs.size(), plan.tasks, script.c_str(), merge.c_str());
      return kOk;
    }
    if (!a.shard.empty()) {
      const auto [i, n] = parse_shard(a.shard);
      jobs = shard_of(jobs, i, n);
    }
  } catch (const Exception& e) {
    return usage_error(e.what());
  } catch (const std::exception& e) {
    return usage_error(e.what());
  }

  const std::string summary = a.summary.empty() ? "delone-batch-summary.jsonl" : a.summary;
  const std::vector<JobRecord> records = run_batch(jobs, o, nullptr);
  size_t ok = 0, skipped = 0, failed = 0;
  for (const JobRecord& r : records) {
    const std::string s = r.value("status", "");
    (s == "ok" ? ok : s == "skipped" ? skipped : failed)++;
  }
  const size_t not_run = jobs.size() - records.size();
  int code = failed ? kFailed : kOk;
  try {
    write_summary(summary, records);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "delone: error: %s\n", e.what());
    code = code == kOk ? kOutput : code;
  }
  std::fprintf(stderr, "delone: batch: %zu ok, %zu skipped (complete), %zu failed%s of %zu; summary in %s\n",
               ok, skipped, failed, not_run ? (", " + std::to_string(not_run) + " not started").c_str() : "",
               jobs.size(), summary.c_str());
  if (batch_interrupted) return kCancelled;
  return code;
}

int command_batch_merge(const std::vector<std::string>& summaries, const std::string& output) {
  MergeResult m;
  try {
    m = merge_summaries(summaries);
    if (!output.empty()) write_summary(output, m.records);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "delone: error: %s\n", e.what());
    return kBadInput;
  }
  std::string missing;
  for (size_t i = 0; i < m.missing.size() && i < 20; ++i)
    missing += (i ? ", " : "") + std::to_string(m.missing[i]);
  if (m.missing.size() > 20) missing += ", ...";
  std::printf("%zu jobs: %zu ok, %zu skipped (complete), %zu failed, %zu missing%s%s\n", m.total, m.ok,
              m.skipped, m.failed, m.missing.size(), m.missing.empty() ? "" : " (indices ",
              missing.empty() ? "" : (missing + ")").c_str());
  return m.failed || !m.missing.empty() ? kFailed : kOk;
}

} // namespace delone::cli
