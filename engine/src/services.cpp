// The service table handed to plugins: mesh access, run context and the surface oracle.
#include "engine_handle.hpp"
#include "error_state.hpp"
#include "mesh_handle.hpp"
#include "progress_pump.hpp"
#include "run_context.hpp"
#include "surface_oracle.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

struct delone_oracle_t {
  std::shared_ptr<delone::SurfaceOracle> oracle;
};

namespace delone {
namespace {

// DELONE_TRACE_POLLS=ms (for plugin authors): every stretch longer than that in which the
// operation neither reported nor polled is printed to stderr with its stage, since such a
// stretch is how long a cancel can wait.
void trace_poll(delone_context* ctx, double fraction = -1) {
  static const double threshold_ms = [] {
    const char* v = std::getenv("DELONE_TRACE_POLLS");
    return v ? std::atof(v) : -1.0;
  }();
  if (threshold_ms < 0) return;
  const int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::steady_clock::now().time_since_epoch())
                          .count();
  const int64_t last = ctx->last_poll_ns.exchange(now);
  const double prev = ctx->trace_fraction;
  if (fraction >= 0) ctx->trace_fraction = fraction;
  if (last == 0) return;
  if (double(now - last) / 1e6 > threshold_ms) {
    std::lock_guard<std::mutex> lock(ctx->mutex);
    std::fprintf(stderr, "delone: %.0f ms without a poll, until stage '%s' %.5f (%.5f) %.3f s into the run\n",
                 double(now - last) / 1e6, ctx->stage.c_str(), prev, fraction,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - ctx->start).count());
  }
}

// A host's cancel, or the run's time limit (checked at every poll, not only at reports).
bool cancel_requested(delone_context* ctx, double fraction = -1) {
  trace_poll(ctx, fraction);
  if (ctx->options.job && ctx->options.job->cancelled.load()) ctx->cancelled = true;
  if (!ctx->cancelled.load() && ctx->time_limit > 0 &&
      std::chrono::duration<double>(std::chrono::steady_clock::now() - ctx->start).count() >
          ctx->time_limit) {
    ctx->timed_out = true;
    ctx->cancelled = true;
  }
  return ctx->cancelled.load();
}

int ctx_cancelled(delone_context* ctx) {
  return ctx && cancel_requested(ctx) ? 1 : 0;
}

int ctx_progress(delone_context* ctx, double fraction, const char* stage) {
  if (!ctx) return 0;
  if (cancel_requested(ctx, fraction)) return 1;
  post_progress(ctx, std::clamp(fraction, 0.0, 1.0), stage);
  return ctx->cancelled.load() ? 1 : 0;
}

void ctx_log(delone_context* ctx, delone_log_level level, const char* message) {
  if (!ctx || !ctx->options.log || !message) return;
  post_log(ctx, level, message);
}

void ctx_stage_time(delone_context* ctx, const char* stage, double seconds) {
  if (!ctx || !stage) return;
  std::lock_guard<std::mutex> lock(ctx->mutex);
  ctx->timings[stage] = ctx->timings.value(stage, 0.0) + seconds;
}

delone_status ctx_report_merge(delone_context* ctx, const char* json_object) {
  if (!ctx || !json_object) return DELONE_ERROR_INVALID_ARGUMENT;
  return guarded([&] {
    nlohmann::json j = nlohmann::json::parse(json_object);
    if (!j.is_object()) fail(DELONE_ERROR_INVALID_ARGUMENT, "report_merge needs a JSON object");
    std::lock_guard<std::mutex> lock(ctx->mutex);
    ctx->report.merge_patch(j);
  });
}

delone_status ctx_set_error(delone_context* ctx, delone_status status, const char* message) {
  if (ctx) {
    std::lock_guard<std::mutex> lock(ctx->mutex);
    ctx->error = message ? message : "";
    ctx->error_status = status;
  }
  return status;
}

delone_status oracle_acquire(delone_context* ctx, delone_mesh mesh, delone_oracle** out) {
  return guarded([&] {
    if (!ctx || !ctx->engine) fail(DELONE_ERROR_INVALID_ARGUMENT, "oracle_acquire needs a run context");
    if (!mesh || !out) fail(DELONE_ERROR_INVALID_ARGUMENT, "oracle_acquire: null mesh or output");
    std::shared_ptr<SurfaceOracle> o;
    {
      std::lock_guard<std::mutex> lock(mesh->oracle_mutex);
      if (!mesh->oracle) mesh->oracle = std::make_shared<SurfaceOracle>(ctx->engine->device, mesh->data);
      o = mesh->oracle;
    }
    *out = new delone_oracle_t{std::move(o)};
  });
}

void oracle_release(delone_oracle* oracle) {
  delete oracle;
}

template <class F> delone_status with_oracle(delone_oracle* oracle, const void* in, const void* out, F&& f) {
  return guarded([&] {
    if (!oracle || !oracle->oracle) fail(DELONE_ERROR_INVALID_ARGUMENT, "oracle handle is null");
    if (!in || !out) fail(DELONE_ERROR_INVALID_ARGUMENT, "oracle query: null input or output");
    f(*oracle->oracle);
  });
}

delone_status oracle_segments(delone_oracle* o, const double* s, size_t n, delone_hit* hits) {
  if (n == 0) return DELONE_OK;
  return with_oracle(o, s, hits, [&](const SurfaceOracle& so) { so.segments(s, n, hits); });
}
delone_status oracle_rays(delone_oracle* o, const double* r, size_t n, double t_max, delone_hit* hits) {
  if (n == 0) return DELONE_OK;
  return with_oracle(o, r, hits, [&](const SurfaceOracle& so) { so.rays(r, n, t_max, hits); });
}
delone_status oracle_closest(delone_oracle* o, const double* p, size_t n, delone_closest* out) {
  if (n == 0) return DELONE_OK;
  return with_oracle(o, p, out, [&](const SurfaceOracle& so) { so.closest(p, n, out); });
}
delone_status oracle_inside(delone_oracle* o, const double* p, size_t n, uint8_t* in) {
  if (n == 0) return DELONE_OK;
  return with_oracle(o, p, in, [&](const SurfaceOracle& so) { so.inside(p, n, in); });
}

delone_services make_services() {
  delone_services s{};
  s.struct_size = sizeof(delone_services);
  s.abi_major = DELONE_ABI_MAJOR;
  s.abi_minor = DELONE_ABI_MINOR;
  s.mesh_create = delone_mesh_create;
  s.mesh_destroy = delone_mesh_destroy;
  s.mesh_clone = delone_mesh_clone;
  s.mesh_vertex_count = delone_mesh_vertex_count;
  s.mesh_triangle_count = delone_mesh_triangle_count;
  s.mesh_set_positions = delone_mesh_set_positions;
  s.mesh_get_positions = delone_mesh_get_positions;
  s.mesh_set_triangles = delone_mesh_set_triangles;
  s.mesh_get_triangles = delone_mesh_get_triangles;
  s.mesh_attribute_count = delone_mesh_attribute_count;
  s.mesh_attribute_info = delone_mesh_attribute_info;
  s.mesh_find_attribute = delone_mesh_find_attribute;
  s.mesh_set_attribute = delone_mesh_set_attribute;
  s.mesh_get_attribute = delone_mesh_get_attribute;
  s.mesh_read = delone_mesh_read;
  s.progress = ctx_progress;
  s.cancelled = ctx_cancelled;
  s.log = ctx_log;
  s.stage_time = ctx_stage_time;
  s.report_merge = ctx_report_merge;
  s.set_error = ctx_set_error;
  s.oracle_acquire = oracle_acquire;
  s.oracle_release = oracle_release;
  s.oracle_segments = oracle_segments;
  s.oracle_rays = oracle_rays;
  s.oracle_closest = oracle_closest;
  s.oracle_inside = oracle_inside;
  s.last_error = delone_last_error;
  return s;
}

} // namespace

// The stretch from the operation's last poll to its return, which a cancel also waits for.
void trace_run_end(delone_context* ctx) {
  trace_poll(ctx);
}

const delone_services& engine_services() {
  static const delone_services services = make_services();
  return services;
}

} // namespace delone
