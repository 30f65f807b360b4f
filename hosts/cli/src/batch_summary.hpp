// A batch's summary: one JSON line per job (batch_runner.hpp's JobRecord), and the merge of
// the summaries of a batch's shards.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace delone::cli {

// Writes the records, ordered by index, atomically. Throws std::runtime_error.
void write_summary(const std::string& path, std::vector<nlohmann::json> records);

struct MergeResult {
  std::vector<nlohmann::json> records; // one per index, ordered
  size_t total = 0, ok = 0, skipped = 0, failed = 0;
  std::vector<size_t> missing; // indices below the batch's total with no record
};

// Joins summaries: per index the best record wins (ok or skipped over failed or cancelled;
// among equals the later file's). Throws std::invalid_argument naming a bad file or line.
MergeResult merge_summaries(const std::vector<std::string>& paths);

} // namespace delone::cli
