// The plugin side of the service table, in C++: reading inputs, making outputs, progress
// that throws on cancel, the report, and the catch-all every operation runs under.
#pragma once

#include <delone/plugin.h>
#include <delone_common/surface_mesh.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <stdexcept>
#include <string>
#include <utility>

namespace delone {

// Thrown by plugin code; run_operation() turns it into a status and message.
class PluginError : public std::runtime_error {
public:
  PluginError(delone_status status, const std::string& message)
      : std::runtime_error(message), status_(status) {}
  delone_status status() const noexcept { return status_; }

private:
  delone_status status_;
};

class Host {
public:
  Host(const delone_services* services, delone_context* ctx) : s_(services), ctx_(ctx) {}
  const delone_services& services() const { return *s_; }
  delone_context* context() const { return ctx_; }

  SurfaceMesh read(delone_mesh mesh) const;
  // Reads a float attribute if present (empty otherwise).
  std::vector<float> read_float_attribute(delone_mesh mesh, const char* name, delone_domain domain,
                                          uint32_t components) const;
  delone_mesh create(const SurfaceMesh& mesh) const;
  // Copies every attribute of `from` on `domain` onto `to`, element i of `to` taking the
  // values of element source[i] of `from` (zeros where source[i] is UINT32_MAX), skipping
  // `except`.
  void copy_attributes(delone_mesh from, delone_mesh to, delone_domain domain,
                       const std::vector<uint32_t>& source, const std::string& except = "") const;
  void set_attribute(delone_mesh mesh, const char* name, delone_domain domain, uint32_t components,
                     const std::vector<float>& values) const;
  void check(delone_status status, const std::string& what) const;

  // Reports progress; throws PluginError(CANCELLED) when the run must stop.
  void progress(double fraction, const char* stage) const;
  void log(delone_log_level level, const std::string& message) const;
  void report(const nlohmann::json& object) const;
  void stage_time(const char* stage, double seconds) const;

private:
  const delone_services* s_;
  delone_context* ctx_;
};

// A mesh handle the plugin owns: destroyed with the scope unless released (an output handed
// to the engine).
class OwnedMesh {
public:
  OwnedMesh(const Host& host, delone_mesh mesh = nullptr) : s_(&host.services()), m_(mesh) {}
  ~OwnedMesh() {
    if (m_) s_->mesh_destroy(m_);
  }
  OwnedMesh(const OwnedMesh&) = delete;
  OwnedMesh& operator=(const OwnedMesh&) = delete;
  void reset(delone_mesh mesh) {
    if (m_) s_->mesh_destroy(m_);
    m_ = mesh;
  }
  delone_mesh get() const { return m_; }
  delone_mesh release() { return std::exchange(m_, nullptr); }

private:
  const delone_services* s_;
  delone_mesh m_;
};

// Times a stage into the report's timings.
class StageTimer {
public:
  StageTimer(const Host& host, const char* stage)
      : host_(host), stage_(stage), start_(std::chrono::steady_clock::now()) {}
  ~StageTimer() {
    host_.stage_time(stage_,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
  }

private:
  const Host& host_;
  const char* stage_;
  std::chrono::steady_clock::time_point start_;
};

// Runs `body(host, params)` catching everything, so no exception crosses the C boundary.
template <class Body>
delone_status run_operation(const delone_services* services, delone_context* ctx, const char* params_json,
                            Body&& body) noexcept {
  Host host(services, ctx);
  try {
    const nlohmann::json params = nlohmann::json::parse(params_json ? params_json : "{}");
    body(host, params);
    return DELONE_OK;
  } catch (const PluginError& e) {
    return services->set_error(ctx, e.status(), e.what());
  } catch (const std::bad_alloc&) {
    return services->set_error(ctx, DELONE_ERROR_OUT_OF_MEMORY, "out of memory");
  } catch (const std::exception& e) {
    return services->set_error(ctx, DELONE_ERROR_INTERNAL, e.what());
  } catch (...) {
    return services->set_error(ctx, DELONE_ERROR_INTERNAL, "unknown exception");
  }
}

} // namespace delone
