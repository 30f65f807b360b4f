// delone: the batch converter and out-of-process host of the Delone engine.
#include "batch_command.hpp"
#include "batch_runner.hpp"
#include "commands.hpp"
#include "exit_codes.hpp"

#include <CLI/CLI.hpp>

#include <malloc.h>

#include <atomic>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <unistd.h>

namespace {

std::atomic<delone_job> running_job{nullptr};
std::atomic<int> interrupts{0};

// First Ctrl-C cancels the run cleanly (no output is written); a second one kills.
void on_signal(int sig) {
  if (++interrupts > 1) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  if (delone_job job = running_job.load()) delone_job_cancel(job);
  delone::cli::batch_interrupted = true;
}

// The heap on transparent huge pages: on this kind of VM a fresh 4 KB page costs about 10 us
// to fault in, and a 1M-triangle remesh touches hundreds of MB (with them: 3-10 percent
// faster). glibc reads its malloc.hugetlb tunable only at start-up, so the process
// re-executes itself once with it set; if that fails it runs on as it is.
// DELONE_NO_HUGE_PAGES=1 turns this off.
void use_huge_pages(char** argv) {
  if (const char* off = std::getenv("DELONE_NO_HUGE_PAGES"); off && *off && std::strcmp(off, "0") != 0)
    return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables && std::strstr(tunables, "glibc.malloc.hugetlb")) return;
  const std::string before = tunables ? tunables : "";
  const std::string value = before.empty() ? "glibc.malloc.hugetlb=1" : before + ":glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  if (tunables)
    setenv("GLIBC_TUNABLES", before.c_str(), 1); // not re-executed
  else
    unsetenv("GLIBC_TUNABLES");
}

} // namespace

int main(int argc, char** argv) {
  using namespace delone::cli;
  use_huge_pages(argv);
  // One large job per process: freed memory stays in the heap for the next stage's arrays
  // instead of going back to the kernel (glibc maps blocks over 32 MB afresh each time, and
  // faulting their pages in again was a fifth of a 1M-triangle remesh). Library hosts keep
  // their own allocator settings; this is the CLI's choice only.
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, INT_MAX);
  // The heap grown 64 MB at a time: extents that large are backed by huge pages (above), where
  // glibc's default 128 KB steps were faulted in 4 KB at a time (surface.mesh on bunny00:
  // 10,000 page faults, 1,700 with it; the initialisation 0.09 -> 0.04 s).
  mallopt(M_TOP_PAD, 64 << 20);
  CLI::App app{"delone - mesh processing with certified guarantees (epsilon-nets, restricted Delaunay, "
               "Voronoi diagrams, normals)"};
  app.require_subcommand(1);
  std::string plugin_dir;
  bool no_default_plugins = false;
  app.add_option("--plugin-dir", plugin_dir, "Extra plugin folder, searched first");
  app.add_flag("--no-default-plugins", no_default_plugins,
               "Load only --plugin-dir (not DELONE_PLUGIN_PATH nor the installed plugins)");

  bool ops_json = false;
  auto* ops = app.add_subcommand("ops", "List the operations (with --json: their schemas)");
  ops->add_flag("--json", ops_json, "Print operations and schemas as JSON");

  std::string help_op;
  auto* help = app.add_subcommand("help", "Describe an operation and its parameters");
  help->add_option("OP", help_op, "Operation id")->required();

  RunArgs run_args;
  std::string progress = "auto";
  auto* run = app.add_subcommand("run", "Run an operation on mesh files");
  run->add_option("OP", run_args.op, "Operation id (see 'delone ops')")->required();
  run->add_option("-i,--input", run_args.inputs, "Input mesh (repeat for operations taking two)");
  run->add_option("-o,--output", run_args.output, "Output mesh (written atomically)");
  run->add_option("--set", run_args.sets, "Parameter key=value (repeatable)");
  run->add_option("--params", run_args.params_file, "JSON file with parameters (--set overrides)");
  run->add_option("--params-json", run_args.params_json,
                  "Parameters as a JSON object (--params, --set override)");
  run->add_option("--report", run_args.report_file, "Write the report JSON here instead of stdout");
  run->add_option("--format", run_args.output_format, "Output format, overriding the extension");
  run->add_option("--progress", progress, "auto (bar on a terminal), bar, json (lines on stderr), none");
  run->add_flag("--ascii", run_args.ascii, "PLY/STL output as ASCII");
  run->add_flag("--embed", run_args.embed, ".gltf output with embedded buffers");

  BatchArgs batch_args;
  auto* batch = app.add_subcommand(
      "batch",
      "Run an operation over many files: in parallel child processes, each with a timeout and memory limit");
  batch->add_option("SOURCE", batch_args.sources, "Folders, glob patterns ('in/*.off', quoted) or files");
  batch->add_option("--manifest", batch_args.manifest,
                    "JSON lines, one job each: input (path or list), output, op, params, report");
  batch->add_flag("-r,--recursive", batch_args.recursive,
                  "Folders: include their subfolders ({rel} keeps the tree)");
  batch->add_option("--op", batch_args.op, "Operation for folders and patterns (a manifest's default)");
  batch->add_option("--set", batch_args.sets, "Parameter key=value for --op (repeatable)");
  batch->add_option("--params", batch_args.params_file, "JSON file with parameters for --op");
  batch->add_option(
      "-o,--output", batch_args.output_pattern,
      "Output pattern: {stem} {name} {ext} {dir} {rel} {index}, or a folder ({rel}.glb; {rel}.json "
      "for report-only operations)");
  batch->add_option("--report", batch_args.report_pattern,
                    "Report pattern (default: the output's name + .report.json)");
  batch->add_option("--summary", batch_args.summary,
                    "Summary file, one JSON line per job (default delone-batch-summary.jsonl)");
  batch->add_option("-j,--jobs", batch_args.jobs, "Jobs at a time (default 1)");
  batch->add_option("--timeout", batch_args.timeout,
                    "Seconds per job before it is cancelled, then killed (0: none)");
  batch->add_option(
      "--memory", batch_args.memory,
      "Address-space limit per job: 4G, 512M, 'none', or 'auto' (physical memory / jobs; default)");
  batch->add_flag("--resume", batch_args.resume,
                  "Skip jobs whose output and report are complete and newer than the inputs");
  batch->add_option("--shard", batch_args.shard,
                    "Run shard i of N (i/N, 0 <= i < N): the jobs whose index is i mod N");
  batch->add_option("--progress", batch_args.progress,
                    "auto (bar on a terminal), bar, json (lines on stderr), none");
  batch->add_flag("--slurm", batch_args.slurm, "Submit the batch as a Slurm job array (one shard per task)");
  batch->add_flag("--slurm-script-only", batch_args.slurm_no_submit,
                  "With --slurm: write the sbatch script, do not submit");
  batch->add_option(
      "--slurm-dir", batch_args.slurm_dir,
      "With --slurm: folder for the manifest, script, logs and summaries (default delone-slurm)");
  batch->add_option("--slurm-tasks", batch_args.slurm_tasks,
                    "With --slurm: array tasks (default min(jobs, 16))");
  batch->add_option("--sbatch-arg", batch_args.sbatch_args,
                    "With --slurm: an extra #SBATCH argument (repeatable)");
  std::vector<std::string> merge_inputs;
  std::string merge_output;
  auto* merge = batch->add_subcommand(
      "merge", "Join the summaries of a batch's shards; exit 4 if a job failed or is missing");
  merge->add_option("SUMMARY", merge_inputs, "Summary files")->required();
  merge->add_option("-o,--output", merge_output, "Write the merged summary here");

  std::string conv_in, conv_out;
  bool conv_ascii = false, conv_embed = false, conv_local = false;
  auto* convert = app.add_subcommand("convert", "Convert between mesh formats");
  convert->add_option("IN", conv_in, "Input file")->required();
  convert->add_option("OUT", conv_out, "Output file (format by extension)")->required();
  convert->add_flag("--ascii", conv_ascii, "PLY/STL output as ASCII");
  convert->add_flag("--embed", conv_embed, ".gltf output with embedded buffers");
  convert->add_flag("--keep-local", conv_local, "glTF input: ignore node transforms");

  std::string info_file;
  bool info_json = false;
  auto* info = app.add_subcommand("info", "Counts, bounding box, attributes and quality of a mesh file");
  info->add_option("FILE", info_file, "Mesh file")->required();
  info->add_flag("--json", info_json, "Print as JSON");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kUsage;
  }

  if (convert->parsed()) return command_convert(conv_in, conv_out, conv_ascii, conv_embed, conv_local);
  if (merge->parsed()) return command_batch_merge(merge_inputs, merge_output);

  try {
    run_args.progress = parse_progress_mode(progress);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "delone: error: %s\n", e.what());
    return kUsage;
  }

  try {
    delone::Engine engine(plugin_dir.empty() ? nullptr : plugin_dir.c_str(),
                          no_default_plugins ? DELONE_ENGINE_NO_DEFAULT_PLUGINS : 0u);
    if (ops->parsed()) return command_ops(engine, ops_json);
    if (help->parsed()) return command_help(engine, help_op);
    if (info->parsed()) return command_info(engine, info_file, info_json);
    if (batch->parsed()) {
      if (!plugin_dir.empty()) batch_args.engine_args = {"--plugin-dir", plugin_dir};
      if (no_default_plugins) batch_args.engine_args.push_back("--no-default-plugins");
      std::signal(SIGINT, on_signal);
      std::signal(SIGTERM, on_signal);
      return command_batch(engine, batch_args);
    }
    if (run->parsed()) {
      delone::Job job;
      running_job = job.get();
      std::signal(SIGINT, on_signal);
      std::signal(SIGTERM, on_signal);
      const int code = command_run(engine, run_args, job);
      running_job = nullptr;
      return code;
    }
  } catch (const delone::Exception& e) {
    std::fprintf(stderr, "delone: error: %s\n", e.what());
    return e.status() == DELONE_ERROR_NOT_FOUND ? kPlugin : exit_code_for(e.status());
  }
  return kUsage;
}
