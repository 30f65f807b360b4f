#include "batch_summary.hpp"

#include "commands.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <stdexcept>

namespace delone::cli {

void write_summary(const std::string& path, std::vector<nlohmann::json> records) {
  std::stable_sort(records.begin(), records.end(),
                   [](const auto& a, const auto& b) { return a.value("index", 0) < b.value("index", 0); });
  std::string text;
  for (const auto& r : records)
    text += r.dump() + "\n";
  std::string error;
  if (!write_text_atomically(path, text, error)) throw std::runtime_error(error);
}

MergeResult merge_summaries(const std::vector<std::string>& paths) {
  const auto rank = [](const nlohmann::json& r) {
    const std::string s = r.value("status", "");
    return s == "ok" || s == "skipped" ? 1 : 0;
  };
  std::map<size_t, nlohmann::json> best;
  MergeResult m;
  for (const std::string& path : paths) {
    std::ifstream in(path);
    if (!in) throw std::invalid_argument("cannot open the summary '" + path + "'");
    std::string line;
    for (size_t n = 1; std::getline(in, line); ++n) {
      if (line.empty()) continue;
      const nlohmann::json r = nlohmann::json::parse(line, nullptr, false);
      const auto index = r.is_object() ? r.find("index") : r.end();
      if (!r.is_object() || index == r.end() || !index->is_number_unsigned())
        throw std::invalid_argument("summary '" + path + "' line " + std::to_string(n) +
                                    ": not a job record (a JSON object with an index)");
      m.total = std::max<size_t>(m.total, r.value("total", size_t(0)));
      const size_t i = index->get<size_t>();
      const auto it = best.find(i);
      if (it == best.end() || rank(r) >= rank(it->second)) best[i] = r;
    }
  }
  for (auto& [i, r] : best) {
    const std::string s = r.value("status", "");
    (s == "ok" ? m.ok : s == "skipped" ? m.skipped : m.failed)++;
    m.records.push_back(r);
  }
  m.total = std::max(m.total, best.empty() ? 0 : best.rbegin()->first + 1);
  for (size_t i = 0; i < m.total; ++i)
    if (!best.count(i)) m.missing.push_back(i);
  return m;
}

} // namespace delone::cli
