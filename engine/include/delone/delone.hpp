// delone.hpp - header-only RAII C++ wrapper over delone.h. Errors become delone::Exception on
// the C++ side; nothing here crosses the C boundary.
#pragma once

#include <delone/delone.h>

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace delone {

class Exception : public std::runtime_error {
public:
  Exception(delone_status status, const std::string& message)
      : std::runtime_error(message), status_(status) {}
  delone_status status() const noexcept { return status_; }

private:
  delone_status status_;
};

inline void check(delone_status status) {
  if (status != DELONE_OK) throw Exception(status, delone_last_error());
}

class Mesh {
public:
  Mesh() { check(delone_mesh_create(&handle_)); }
  explicit Mesh(delone_mesh adopted) : handle_(adopted) {}
  ~Mesh() { delone_mesh_destroy(handle_); }
  Mesh(const Mesh& other) { check(delone_mesh_clone(other.handle_, &handle_)); }
  Mesh& operator=(const Mesh& other) {
    if (this != &other) *this = Mesh(other);
    return *this;
  }
  Mesh(Mesh&& other) noexcept : handle_(std::exchange(other.handle_, nullptr)) {}
  Mesh& operator=(Mesh&& other) noexcept {
    std::swap(handle_, other.handle_);
    return *this;
  }

  static Mesh read(const std::string& path, const char* format = nullptr, uint32_t flags = 0) {
    delone_io_options o{sizeof(delone_io_options), format, flags};
    delone_mesh m = nullptr;
    check(delone_mesh_read(path.c_str(), &o, &m));
    return Mesh(m);
  }
  void write(const std::string& path, const char* format = nullptr, uint32_t flags = 0) const {
    delone_io_options o{sizeof(delone_io_options), format, flags};
    check(delone_mesh_write(handle_, path.c_str(), &o));
  }

  size_t vertex_count() const { return delone_mesh_vertex_count(handle_); }
  size_t triangle_count() const { return delone_mesh_triangle_count(handle_); }

  std::vector<double> positions() const {
    std::vector<double> v(3 * vertex_count());
    check(delone_mesh_get_positions(handle_, v.data(), vertex_count()));
    return v;
  }
  void set_positions(const std::vector<double>& xyz) {
    check(delone_mesh_set_positions(handle_, xyz.data(), xyz.size() / 3));
  }
  std::vector<uint32_t> triangles() const {
    std::vector<uint32_t> v(3 * triangle_count());
    check(delone_mesh_get_triangles(handle_, v.data(), triangle_count()));
    return v;
  }
  void set_triangles(const std::vector<uint32_t>& indices) {
    check(delone_mesh_set_triangles(handle_, indices.data(), indices.size() / 3));
  }

  std::vector<delone_attribute_info> attributes() const {
    std::vector<delone_attribute_info> out(delone_mesh_attribute_count(handle_));
    for (size_t i = 0; i < out.size(); ++i) {
      out[i].struct_size = sizeof(delone_attribute_info);
      check(delone_mesh_attribute_info(handle_, i, &out[i]));
    }
    return out;
  }
  bool has_attribute(const std::string& name, delone_domain domain = DELONE_DOMAIN_VERTEX) const {
    delone_attribute_info info{};
    info.struct_size = sizeof info;
    return delone_mesh_find_attribute(handle_, name.c_str(), domain, &info) == DELONE_OK;
  }
  template <class T>
  std::vector<T> attribute(const std::string& name, delone_domain domain = DELONE_DOMAIN_VERTEX) const {
    static_assert(sizeof(T) == 4, "attributes are float or uint32");
    delone_attribute_info info{};
    info.struct_size = sizeof info;
    check(delone_mesh_find_attribute(handle_, name.c_str(), domain, &info));
    std::vector<T> v(info.count * info.components);
    check(delone_mesh_get_attribute(handle_, name.c_str(), domain, v.data(), v.size() * 4));
    return v;
  }
  void set_attribute(const std::string& name, delone_domain domain, uint32_t components,
                     const std::vector<float>& data) {
    check(delone_mesh_set_attribute(handle_, name.c_str(), domain, DELONE_SCALAR_FLOAT32, components,
                                    data.data(), data.size() / components));
  }
  void set_attribute(const std::string& name, delone_domain domain, uint32_t components,
                     const std::vector<uint32_t>& data) {
    check(delone_mesh_set_attribute(handle_, name.c_str(), domain, DELONE_SCALAR_UINT32, components,
                                    data.data(), data.size() / components));
  }

  delone_mesh get() const { return handle_; }
  delone_mesh release() { return std::exchange(handle_, nullptr); }

private:
  delone_mesh handle_ = nullptr;
};

class Job {
public:
  Job() { check(delone_job_create(&handle_)); }
  ~Job() { delone_job_destroy(handle_); }
  Job(const Job&) = delete;
  Job& operator=(const Job&) = delete;
  void cancel() { delone_job_cancel(handle_); }
  delone_job get() const { return handle_; }

private:
  delone_job handle_ = nullptr;
};

struct RunResult {
  delone_status status = DELONE_OK;
  std::string message;
  std::string report_json;
  bool has_output = false;
  Mesh output{nullptr};
};

using ProgressFn = std::function<bool(double fraction, const char* stage)>; // true cancels
using LogFn = std::function<void(delone_log_level, const char*)>;

struct OperationInfo {
  std::string id, title, description, schema_json, plugin;
  uint32_t flags = 0, min_inputs = 0, max_inputs = 0;
};

class Engine {
public:
  explicit Engine(const char* plugin_dir = nullptr, uint32_t flags = 0) {
    delone_engine_options o{sizeof(delone_engine_options), flags, plugin_dir};
    check(delone_engine_create(&o, &handle_));
  }
  ~Engine() { delone_engine_destroy(handle_); }
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  void load_plugins(const std::string& path) { check(delone_engine_load_plugins(handle_, path.c_str())); }
  std::string load_log() const { return delone_engine_load_log(handle_); }

  std::vector<OperationInfo> operations() const {
    std::vector<OperationInfo> out;
    for (size_t i = 0; i < delone_engine_operation_count(handle_); ++i) {
      delone_operation_info info{};
      info.struct_size = sizeof info;
      check(delone_engine_operation(handle_, i, &info));
      out.push_back(convert(info));
    }
    return out;
  }
  OperationInfo operation(const std::string& id) const {
    delone_operation_info info{};
    info.struct_size = sizeof info;
    check(delone_engine_find_operation(handle_, id.c_str(), &info));
    return convert(info);
  }
  std::string validate(const std::string& op, const std::string& params_json) const {
    char* out = nullptr;
    check(delone_validate_params(handle_, op.c_str(), params_json.c_str(), &out));
    std::string s(out);
    delone_free(out);
    return s;
  }

  // Runs without throwing for operation failures: the status and report come back in the
  // result (a report is what a host shows, failed or not).
  RunResult run(const std::string& op, const std::string& params_json, const std::vector<const Mesh*>& inputs,
                ProgressFn progress = {}, LogFn log = {}, Job* job = nullptr) const {
    struct Callbacks {
      ProgressFn* progress;
      LogFn* log;
    } cb{&progress, &log};
    delone_run_options o{};
    o.struct_size = sizeof o;
    o.user = &cb;
    if (progress)
      o.progress = [](void* user, double f, const char* stage) -> int {
        try {
          return (*static_cast<Callbacks*>(user)->progress)(f, stage) ? 1 : 0;
        } catch (...) {
          return 1; // an exception in a host callback cancels rather than crossing C
        }
      };
    if (log)
      o.log = [](void* user, delone_log_level level, const char* msg) {
        try {
          (*static_cast<Callbacks*>(user)->log)(level, msg);
        } catch (...) {
        }
      };
    o.job = job ? job->get() : nullptr;
    std::vector<delone_mesh> handles;
    for (const Mesh* m : inputs)
      handles.push_back(m->get());
    delone_mesh out = nullptr;
    delone_report report = nullptr;
    RunResult r;
    r.status = delone_run(handle_, op.c_str(), params_json.c_str(), handles.data(), handles.size(), &out, &o,
                          &report);
    r.message = report ? delone_report_message(report) : delone_last_error();
    if (report) r.report_json = delone_report_json(report);
    delone_report_destroy(report);
    if (out) {
      r.output = Mesh(out);
      r.has_output = true;
    }
    return r;
  }

  delone_engine get() const { return handle_; }

private:
  static OperationInfo convert(const delone_operation_info& i) {
    return {i.id, i.title, i.description, i.schema_json, i.plugin, i.flags, i.min_inputs, i.max_inputs};
  }
  delone_engine handle_ = nullptr;
};

} // namespace delone
