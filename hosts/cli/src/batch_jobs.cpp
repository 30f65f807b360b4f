#include "batch_jobs.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <system_error>

#include <glob.h>

namespace fs = std::filesystem;

namespace delone::cli {

namespace {

bool is_mesh_file(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  static const char* known[] = {".gltf", ".glb", ".obj", ".ply", ".off", ".stl", ".xyz"};
  return std::any_of(std::begin(known), std::end(known), [&](const char* k) { return e == k; });
}

struct Found {
  std::string path, rel;
};

// Files of a folder (sorted), with their path relative to it, extension removed, as {rel}.
void list_folder(const fs::path& dir, bool recursive, std::vector<Found>& out) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (recursive) {
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec))
      if (it->is_regular_file(ec) && is_mesh_file(it->path())) files.push_back(it->path());
  } else {
    for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec))
      if (it->is_regular_file(ec) && is_mesh_file(it->path())) files.push_back(it->path());
  }
  if (ec) throw std::invalid_argument("cannot list the folder '" + dir.string() + "': " + ec.message());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    fs::path rel = f.lexically_relative(dir);
    rel.replace_extension();
    out.push_back({f.string(), rel.string()});
  }
}

void glob_pattern(const std::string& pattern, std::vector<Found>& out) {
  glob_t g{};
  const int r = ::glob(pattern.c_str(), GLOB_BRACE | GLOB_TILDE, nullptr, &g);
  if (r == GLOB_NOMATCH) {
    ::globfree(&g);
    throw std::invalid_argument("'" + pattern + "' matches no file");
  }
  if (r != 0) {
    ::globfree(&g);
    throw std::invalid_argument("cannot expand the pattern '" + pattern + "'");
  }
  std::vector<std::string> files;
  for (size_t i = 0; i < g.gl_pathc; ++i)
    if (std::error_code ec; fs::is_regular_file(g.gl_pathv[i], ec)) files.push_back(g.gl_pathv[i]);
  ::globfree(&g);
  std::sort(files.begin(), files.end());
  for (const std::string& f : files)
    out.push_back({f, fs::path(f).stem().string()});
}

std::string default_pattern(const std::string& pattern, bool mesh) {
  std::error_code ec;
  const bool dir = !pattern.empty() && (pattern.back() == '/' || fs::is_directory(pattern, ec));
  if (!dir) return pattern;
  return (fs::path(pattern) / (mesh ? "{rel}.glb" : "{rel}.json")).string();
}

fs::path resolve_against(const fs::path& base, const std::string& p) {
  const fs::path path(p);
  return path.is_absolute() ? path : base / path;
}

std::vector<BatchJob> from_manifest(const BatchSources& s, const ProducesMesh& produces_mesh) {
  std::ifstream in(s.manifest);
  if (!in) throw std::invalid_argument("cannot open the manifest '" + s.manifest + "'");
  const fs::path base = fs::path(s.manifest).parent_path();
  std::vector<BatchJob> jobs;
  std::string text;
  for (size_t line = 1; std::getline(in, text); ++line) {
    const auto where = [&] { return "manifest '" + s.manifest + "' line " + std::to_string(line) + ": "; };
    if (text.find_first_not_of(" \t\r") == std::string::npos || text[text.find_first_not_of(" \t\r")] == '#')
      continue;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) { // parse_error, or out_of_range for 1e99999
      throw std::invalid_argument(where() + "not JSON (" + e.what() + ")");
    }
    if (!j.is_object()) throw std::invalid_argument(where() + "expected a JSON object");
    BatchJob job;
    job.index = jobs.size();
    job.op = j.value("op", s.op);
    if (job.op.empty()) throw std::invalid_argument(where() + "no 'op' (and no --op given)");
    const auto input = j.find("input");
    if (input == j.end()) throw std::invalid_argument(where() + "no 'input'");
    if (input->is_string()) {
      job.inputs.push_back(resolve_against(base, input->get<std::string>()).string());
    } else if (input->is_array() && !input->empty() &&
               std::all_of(input->begin(), input->end(), [](const auto& v) { return v.is_string(); })) {
      for (const auto& v : *input)
        job.inputs.push_back(resolve_against(base, v.get<std::string>()).string());
    } else {
      throw std::invalid_argument(where() + "'input' must be a path or a list of paths");
    }
    if (job.op == s.op) job.params = s.params;
    if (const auto p = j.find("params"); p != j.end()) {
      if (!p->is_object()) throw std::invalid_argument(where() + "'params' must be an object");
      for (const auto& [k, v] : p->items())
        job.params[k] = v;
    }
    bool mesh = false;
    try {
      mesh = produces_mesh(job.op);
    } catch (const std::exception& e) {
      throw std::invalid_argument(where() + e.what());
    }
    const std::string first = job.inputs.front();
    if (const auto o = j.find("output"); o != j.end() && o->is_string())
      job.output = resolve_against(base, o->get<std::string>()).string();
    else if (!s.output_pattern.empty())
      job.output = expand_pattern(default_pattern(s.output_pattern, mesh), first,
                                  fs::path(first).stem().string(), job.index);
    if (job.output.empty()) throw std::invalid_argument(where() + "no 'output' (and no -o pattern given)");
    if (const auto r = j.find("report"); r != j.end() && r->is_string())
      job.report = resolve_against(base, r->get<std::string>()).string();
    if (!mesh) {
      if (job.report.empty()) job.report = job.output;
      job.output.clear();
    }
    jobs.push_back(std::move(job));
  }
  return jobs;
}

} // namespace

std::string expand_pattern(const std::string& pattern, const std::string& input, const std::string& rel,
                           size_t index) {
  const fs::path p(input);
  std::string ext = p.extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  const std::string dir = p.parent_path().empty() ? "." : p.parent_path().string();
  const std::map<std::string, std::string> values = {{"stem", p.stem().string()},
                                                     {"name", p.filename().string()},
                                                     {"ext", ext},
                                                     {"dir", dir},
                                                     {"rel", rel},
                                                     {"index", std::to_string(index)}};
  std::string out;
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '{') {
      out += pattern[i];
      continue;
    }
    const size_t close = pattern.find('}', i);
    const std::string key = close == std::string::npos ? "" : pattern.substr(i + 1, close - i - 1);
    const auto v = values.find(key);
    if (v == values.end())
      throw std::invalid_argument(
          "output pattern '" + pattern + "': unknown placeholder '" +
          pattern.substr(i, close == std::string::npos ? std::string::npos : close - i + 1) +
          "' (known: {stem} {name} {ext} {dir} {rel} {index})");
    out += v->second;
    i = close;
  }
  return out;
}

std::vector<BatchJob> expand_batch(const BatchSources& s, const ProducesMesh& produces_mesh) {
  std::vector<BatchJob> jobs;
  if (!s.manifest.empty()) {
    if (!s.paths.empty())
      throw std::invalid_argument("give either --manifest or folders and patterns, not both");
    jobs = from_manifest(s, produces_mesh);
  } else {
    if (s.paths.empty()) throw std::invalid_argument("nothing to do: give a folder, a pattern or --manifest");
    if (s.op.empty()) throw std::invalid_argument("a folder or pattern needs --op OPERATION");
    const bool mesh = produces_mesh(s.op);
    if (s.output_pattern.empty())
      throw std::invalid_argument(std::string("give -o PATTERN (e.g. 'out/{stem}.") +
                                  (mesh ? "glb" : "json") + "' or a folder) for the " +
                                  (mesh ? "outputs" : "reports"));
    const std::string pattern = default_pattern(s.output_pattern, mesh);
    std::vector<Found> found;
    for (const std::string& p : s.paths) {
      std::error_code ec;
      if (fs::is_directory(p, ec))
        list_folder(p, s.recursive, found);
      else if (fs::is_regular_file(p, ec))
        found.push_back({p, fs::path(p).stem().string()});
      else
        glob_pattern(p, found);
    }
    if (found.empty()) throw std::invalid_argument("no mesh file found in the given folders and patterns");
    for (const Found& f : found) {
      BatchJob job;
      job.index = jobs.size();
      job.op = s.op;
      job.params = s.params;
      job.inputs = {f.path};
      const std::string out = expand_pattern(pattern, f.path, f.rel, job.index);
      if (mesh) {
        job.output = out;
        if (!s.report_pattern.empty())
          job.report = expand_pattern(s.report_pattern, f.path, f.rel, job.index);
      } else {
        job.report = out;
      }
      jobs.push_back(std::move(job));
    }
  }
  // Two jobs writing one file would race; an output over an input would destroy it.
  std::map<std::string, size_t> written;
  std::map<std::string, size_t> read;
  for (const BatchJob& j : jobs)
    for (const std::string& in : j.inputs)
      read.emplace(fs::weakly_canonical(in).string(), j.index);
  for (BatchJob& j : jobs) {
    if (j.report.empty()) j.report = j.output + ".report.json";
    for (const std::string* path : {&j.output, &j.report}) {
      if (path->empty()) continue;
      const std::string key = fs::weakly_canonical(*path).string();
      if (const auto [it, fresh] = written.emplace(key, j.index); !fresh)
        throw std::invalid_argument("jobs " + std::to_string(it->second) + " and " + std::to_string(j.index) +
                                    " would both write '" + *path +
                                    "': use {rel}, {stem} or {index} in the pattern");
      if (const auto it = read.find(key); it != read.end())
        throw std::invalid_argument("job " + std::to_string(j.index) + " would overwrite the input '" +
                                    *path + "'");
    }
  }
  return jobs;
}

std::pair<size_t, size_t> parse_shard(const std::string& text) {
  const size_t slash = text.find('/');
  size_t i = 0, n = 0;
  try {
    size_t a = 0, b = 0;
    if (slash == std::string::npos) throw std::invalid_argument("");
    i = std::stoul(text.substr(0, slash), &a);
    n = std::stoul(text.substr(slash + 1), &b);
    if (a != slash || b != text.size() - slash - 1) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument("--shard must be i/N (0 <= i < N), not '" + text + "'");
  }
  if (n == 0 || i >= n) throw std::invalid_argument("--shard must be i/N (0 <= i < N), not '" + text + "'");
  return {i, n};
}

std::vector<BatchJob> shard_of(const std::vector<BatchJob>& jobs, size_t i, size_t n) {
  std::vector<BatchJob> out;
  for (const BatchJob& j : jobs)
    if (j.index % n == i) out.push_back(j);
  return out;
}

bool job_is_complete(const BatchJob& job) {
  std::error_code ec;
  fs::file_time_type newest_input = fs::file_time_type::min();
  for (const std::string& in : job.inputs) {
    const auto t = fs::last_write_time(in, ec);
    if (ec) return false;
    newest_input = std::max(newest_input, t);
  }
  for (const std::string* path : {&job.output, &job.report}) {
    if (path->empty()) continue;
    const auto t = fs::last_write_time(*path, ec);
    if (ec || t < newest_input) return false;
  }
  std::ifstream in(job.report);
  const nlohmann::json report = nlohmann::json::parse(in, nullptr, false);
  return report.is_object() && report.value("status", "") == "ok";
}

void remove_stale_temporaries(const BatchJob& job) {
  for (const std::string* path : {&job.output, &job.report}) {
    if (path->empty()) continue;
    const fs::path p(*path);
    const std::string prefix = p.filename().string() + ".tmp";
    std::error_code ec;
    const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
      const std::string name = it->path().filename().string();
      // Only the names formats/atomic_file and the CLI give temporaries: NAME.tmp<pid>...
      if (name.size() > prefix.size() && name.compare(0, prefix.size(), prefix) == 0 &&
          std::isdigit(static_cast<unsigned char>(name[prefix.size()])))
        fs::remove(it->path(), ec);
    }
  }
}

nlohmann::json manifest_line(const BatchJob& job) {
  nlohmann::json inputs = nlohmann::json::array();
  for (const std::string& in : job.inputs)
    inputs.push_back(fs::absolute(in).string());
  nlohmann::json j = {{"input", inputs},
                      {"op", job.op},
                      {"params", job.params},
                      {"report", fs::absolute(job.report).string()}};
  j["output"] = job.output.empty() ? fs::absolute(job.report).string() : fs::absolute(job.output).string();
  return j;
}

} // namespace delone::cli
