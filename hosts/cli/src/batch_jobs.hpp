// The job list of `delone batch`: from folders, globs or a JSON-lines manifest, with output
// names from a pattern, split into shards, and the completeness test of --resume.
#pragma once

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace delone::cli {

struct BatchJob {
  size_t index = 0; // position in the whole list, before sharding; stable across runs
  std::vector<std::string> inputs;
  std::string output; // empty when the operation writes a report only
  std::string report;
  std::string op;
  nlohmann::json params = nlohmann::json::object();
};

struct BatchSources {
  std::vector<std::string> paths; // folders, glob patterns or files
  std::string manifest;           // or a manifest (JSON lines)
  bool recursive = false;
  std::string op;
  nlohmann::json params = nlohmann::json::object(); // typed --set/--params (for op)
  std::string output_pattern;
  std::string report_pattern;
};

// Whether an operation writes a mesh; throws std::invalid_argument for an unknown one.
using ProducesMesh = std::function<bool(const std::string& op)>;

// The whole job list, in a deterministic order (sorted paths; manifest order). Throws
// std::invalid_argument with a message naming the source, line or pattern at fault.
std::vector<BatchJob> expand_batch(const BatchSources& sources, const ProducesMesh& produces_mesh);

// A path from a pattern: {stem} {name} {ext} {dir} {rel} {index} from the first input.
std::string expand_pattern(const std::string& pattern, const std::string& input, const std::string& rel,
                           size_t index);

// "i/N" with 0 <= i < N (i as Slurm's SLURM_ARRAY_TASK_ID); throws std::invalid_argument.
std::pair<size_t, size_t> parse_shard(const std::string& text);
// The jobs of shard i of N: those whose index is i modulo N.
std::vector<BatchJob> shard_of(const std::vector<BatchJob>& jobs, size_t i, size_t n);

// --resume: the output (if any) and the report exist, are no older than every input, and the
// report says the run succeeded.
bool job_is_complete(const BatchJob& job);

// Removes temporary files a killed run left beside the job's output and report.
void remove_stale_temporaries(const BatchJob& job);

// The job as a manifest line (absolute paths), as the Slurm recipe writes it.
nlohmann::json manifest_line(const BatchJob& job);

} // namespace delone::cli
