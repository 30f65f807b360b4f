#include "slurm_script.hpp"

#include "commands.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <sys/stat.h>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace delone::cli {

namespace {

// Single-quoted for bash.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

} // namespace

std::string write_slurm_batch(const std::vector<BatchJob>& jobs, const SlurmPlan& plan) {
  std::error_code ec;
  fs::create_directories(fs::path(plan.dir) / "logs", ec);
  if (ec) throw std::runtime_error("cannot make the folder '" + plan.dir + "': " + ec.message());
  const std::string manifest = (fs::path(plan.dir) / "manifest.jsonl").string();
  std::string lines;
  for (const BatchJob& j : jobs)
    lines += manifest_line(j).dump() + "\n";
  std::string error;
  if (!write_text_atomically(manifest, lines, error)) throw std::runtime_error(error);

  std::string s =
      "#!/bin/bash\n# Written by `delone batch --slurm`: " + std::to_string(jobs.size()) + " jobs in " +
      std::to_string(plan.tasks) +
      " array tasks, task i running the jobs whose index is i modulo the task count.\n"
      "# Resubmit after a failure with the same command and --resume (complete outputs are skipped).\n";
  s += "#SBATCH --job-name=delone-batch\n";
  s += "#SBATCH --array=0-" + std::to_string(plan.tasks - 1) + "\n";
  s += "#SBATCH --output=" + (fs::path(plan.dir) / "logs" / "task-%a.log").string() + "\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(plan.jobs_per_task) + "\n";
  for (const std::string& a : plan.sbatch_args)
    s += "#SBATCH " + a + "\n";
  s += "set -u\nexec " + quoted(plan.program);
  for (const std::string& a : plan.engine_args)
    s += " " + quoted(a);
  s += " batch --manifest " + quoted(manifest) + " --shard \"${SLURM_ARRAY_TASK_ID}/" +
       std::to_string(plan.tasks) + "\" --jobs " + std::to_string(plan.jobs_per_task) + " --progress none";
  if (plan.timeout_seconds > 0) s += " --timeout " + nlohmann::json(plan.timeout_seconds).dump();
  if (!plan.memory.empty()) s += " --memory " + quoted(plan.memory);
  if (plan.resume) s += " --resume";
  s += " --summary " + quoted((fs::path(plan.dir) / "summary-").string()) +
       "\"${SLURM_ARRAY_TASK_ID}.jsonl\"\n";
  const std::string script = (fs::path(plan.dir) / "batch.sbatch").string();
  if (!write_text_atomically(script, s, error)) throw std::runtime_error(error);
  ::chmod(script.c_str(), 0755);
  return script;
}

std::string submit_sbatch(const std::string& script) {
  const std::string command = "sbatch --parsable " + quoted(script) + " 2>&1";
  FILE* p = ::popen(command.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run sbatch");
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p))
    out += buf;
  const int status = ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r'))
    out.pop_back();
  if (status != 0 || out.empty())
    throw std::runtime_error(
        "sbatch failed" + (out.empty() ? std::string() : ": " + out) +
        (WIFEXITED(status) && WEXITSTATUS(status) == 127 ? " (is Slurm installed?)" : ""));
  return out.substr(0, out.find(';')); // --parsable: "jobid[;cluster]"
}

} // namespace delone::cli
