// delone_run: validate, run the plugin under a catch-all, check its output, write the report.
#include "engine_handle.hpp"
#include "error_state.hpp"
#include "mesh_handle.hpp"
#include "parameter_schema.hpp"
#include "progress_pump.hpp"
#include "run_context.hpp"
#include "versioned_struct.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>

namespace delone {
Operation& find_operation(const delone_engine_t& engine, const char* id);
nlohmann::json parse_params(const char* params_json, const std::string& op_id);

namespace {

// Geometry squares lengths (areas, distances, circumspheres): coordinates beyond 1e150
// overflow and a model smaller than 1e-150 underflows to nothing, so every operation would
// compute infinities or zeros. Refused here once, with the fix, instead of in each plugin.
void check_input_scale(const MeshData& m, size_t index) {
  double lo[3], hi[3], largest = 0;
  for (int k = 0; k < 3; ++k)
    lo[k] = hi[k] = m.positions[k];
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const double x = m.positions[i];
    largest = std::max(largest, std::abs(x));
    lo[i % 3] = std::min(lo[i % 3], x);
    hi[i % 3] = std::max(hi[i % 3], x);
  }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  if (largest > 1e150)
    fail(DELONE_ERROR_BAD_INPUT, "input " + std::to_string(index) + " has coordinates up to " +
                                     nlohmann::json(largest).dump() +
                                     ": beyond 1e150 squared lengths overflow; scale the model down");
  if (extent > 0 && extent < 1e-150)
    fail(DELONE_ERROR_BAD_INPUT, "input " + std::to_string(index) + " is " + nlohmann::json(extent).dump() +
                                     " across: below 1e-150 squared lengths underflow; scale the model up");
}

nlohmann::json describe_mesh(const delone_mesh_t& m) {
  nlohmann::json j = {{"vertices", m.data.vertex_count()}, {"triangles", m.data.triangle_count()}};
  nlohmann::json attrs = nlohmann::json::array();
  for (const auto& a : m.data.attributes)
    attrs.push_back(a.name);
  j["attributes"] = attrs;
  return j;
}

// The inputs' count, presence, emptiness and scale against what the operation takes.
void check_inputs(const Operation& op, const char* op_id, const delone_mesh* inputs, size_t input_count) {
  if (input_count < op.desc.min_inputs || input_count > op.desc.max_inputs)
    fail(DELONE_ERROR_INVALID_ARGUMENT,
         "'" + std::string(op_id) + "' takes " + std::to_string(op.desc.min_inputs) +
             (op.desc.max_inputs != op.desc.min_inputs ? " to " + std::to_string(op.desc.max_inputs) : "") +
             " input mesh(es), got " + std::to_string(input_count));
  for (size_t i = 0; i < input_count; ++i) {
    if (!inputs || !inputs[i]) fail(DELONE_ERROR_INVALID_ARGUMENT, "input " + std::to_string(i) + " is null");
    if (inputs[i]->data.vertex_count() == 0)
      fail(DELONE_ERROR_BAD_INPUT, "input " + std::to_string(i) + " is empty (no vertices)");
    check_input_scale(inputs[i]->data, i);
  }
  if ((op.desc.flags & DELONE_OP_NEEDS_TRIANGLES) && inputs[0]->data.triangles.empty())
    fail(DELONE_ERROR_BAD_INPUT,
         "'" + std::string(op_id) + "' needs a triangle mesh, but the input is a point set");
}

// The plugin's entry on the pumped thread (serialised unless the operation is concurrent);
// an exception that escaped it becomes an error naming the plugin.
delone_status call_plugin(delone_context_t& ctx, Operation& op, const char* op_id,
                          const nlohmann::json& params, const delone_mesh* inputs, size_t input_count,
                          delone_mesh& produced) {
  std::unique_lock<std::mutex> serial(op.serial, std::defer_lock);
  if (!(op.desc.flags & DELONE_OP_CONCURRENT)) serial.lock();
  const std::string normalized = params.dump();
  delone_status s = DELONE_ERROR_INTERNAL;
  std::exception_ptr thrown;
  run_pumped(&ctx, [&] {
    try {
      s = op.desc.run(&ctx, normalized.c_str(), inputs, input_count, &produced);
    } catch (...) {
      thrown = std::current_exception();
    }
  });
  trace_run_end(&ctx);
  const std::string who = "operation '" + std::string(op_id) + "' (plugin '" + op.plugin + "')";
  try {
    if (thrown) std::rethrow_exception(thrown);
  } catch (const std::bad_alloc&) {
    fail(DELONE_ERROR_OUT_OF_MEMORY, who + " ran out of memory");
  } catch (const std::exception& e) {
    fail(DELONE_ERROR_INTERNAL, who + " failed with an exception: " + e.what());
  } catch (...) {
    fail(DELONE_ERROR_INTERNAL, who + " failed with an unknown exception");
  }
  return s;
}

// The run's outcome: its time limit, a cancel, the plugin's status, and a valid output mesh.
void check_outcome(const delone_context_t& ctx, const Operation& op, const char* op_id, delone_status s,
                   delone_mesh produced, const delone_mesh* inputs, size_t input_count) {
  if (ctx.timed_out)
    fail(DELONE_ERROR_OPERATION_FAILED, "operation '" + std::string(op_id) +
                                            "' stopped at its time limit of " +
                                            nlohmann::json(ctx.time_limit).dump() + " s (in stage '" +
                                            ctx.stage + "'); nothing was written; raise time_limit");
  if (ctx.cancelled || s == DELONE_ERROR_CANCELLED)
    fail(DELONE_ERROR_CANCELLED, "operation '" + std::string(op_id) + "' was cancelled");
  if (s != DELONE_OK)
    fail(s, ctx.error.empty() ? "operation '" + std::string(op_id) + "' failed: " + delone_status_name(s)
                              : ctx.error);
  if (op.desc.flags & DELONE_OP_PRODUCES_MESH) {
    if (!produced) fail(DELONE_ERROR_INTERNAL, "operation '" + std::string(op_id) + "' returned no mesh");
    produced->data.validate("output of '" + std::string(op_id) + "'");
    // A result of a glTF input keeps its look (materials, textures), so a remeshed textured
    // model still shows its texture where its UVs were carried.
    if (!produced->data.look && input_count > 0) produced->data.look = inputs[0]->data.look;
  }
}

// The report, written whatever happened: the plugin's own sections, the status and message,
// the parameters as validated, the inputs and output, and the timings.
delone_report make_report(const delone_context_t& ctx, const char* op_id, const Operation* op,
                          delone_status status, const std::string& message, const nlohmann::json& params,
                          const delone_mesh* inputs, size_t input_count, delone_mesh produced,
                          double seconds) {
  nlohmann::json j = ctx.report;
  j["operation"] = op_id ? op_id : "";
  if (op) j["plugin"] = op->plugin;
  j["status"] = delone_status_name(status);
  j["message"] = message;
  j["params"] = params;
  nlohmann::json in = nlohmann::json::array();
  for (size_t i = 0; inputs && i < input_count; ++i)
    if (inputs[i]) in.push_back(describe_mesh(*inputs[i]));
  j["inputs"] = in;
  if (produced) j["output"] = describe_mesh(*produced);
  nlohmann::json timings = ctx.timings;
  timings["total"] = seconds;
  j["timings"] = timings;
  auto r = std::make_unique<delone_report_t>();
  r->json = j.dump(2);
  r->status = status;
  r->message = message;
  return r.release();
}

} // namespace
} // namespace delone

using namespace delone;

extern "C" {

DELONE_API delone_status delone_job_create(delone_job* out) {
  return guarded([&] {
    if (!out) fail(DELONE_ERROR_INVALID_ARGUMENT, "output pointer is null");
    *out = new delone_job_t();
  });
}
DELONE_API void delone_job_cancel(delone_job job) {
  if (job) job->cancelled.store(1);
}
DELONE_API int delone_job_cancelled(delone_job job) {
  return job ? job->cancelled.load() : 0;
}
DELONE_API void delone_job_destroy(delone_job job) {
  delete job;
}

DELONE_API const char* delone_report_json(delone_report report) {
  return report ? report->json.c_str() : "{}";
}
DELONE_API delone_status delone_report_status(delone_report report) {
  return report ? report->status : DELONE_ERROR_INVALID_ARGUMENT;
}
DELONE_API const char* delone_report_message(delone_report report) {
  return report ? report->message.c_str() : "";
}
DELONE_API void delone_report_destroy(delone_report report) {
  delete report;
}

DELONE_API delone_status delone_run(delone_engine engine, const char* op_id, const char* params_json,
                                    const delone_mesh* inputs, size_t input_count, delone_mesh* output,
                                    const delone_run_options* options, delone_report* report) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  if (output) *output = nullptr;
  if (report) *report = nullptr;
  delone_context_t ctx;
  nlohmann::json params;
  Operation* op = nullptr;
  delone_mesh produced = nullptr;

  delone_status status = guarded([&] {
    if (!engine) fail(DELONE_ERROR_INVALID_ARGUMENT, "engine handle is null");
    ctx.engine = engine;
    ctx.options.struct_size = sizeof(ctx.options);
    if (options)
      ctx.options = read_versioned(*options, ctx.options, DELONE_RUN_OPTIONS_SIZE_1_0, "delone_run_options");
    ctx.stage = "starting";
    op = &find_operation(*engine, op_id);
    params = validate_params(op->schema, parse_params(params_json, op_id), op_id);
    if (const auto limit = params.find("time_limit"); limit != params.end() && limit->is_number())
      ctx.time_limit = limit->get<double>();
    check_inputs(*op, op_id, inputs, input_count);
    const delone_status s = call_plugin(ctx, *op, op_id, params, inputs, input_count, produced);
    check_outcome(ctx, *op, op_id, s, produced, inputs, input_count);
  });
  const std::string message = status == DELONE_OK ? "" : delone_last_error();
  if (status != DELONE_OK && produced) {
    delone_mesh_destroy(produced);
    produced = nullptr;
  }

  const delone_status report_status = guarded([&] {
    if (report)
      *report = make_report(ctx, op_id, op, status, message, params, inputs, input_count, produced,
                            std::chrono::duration<double>(clock::now() - start).count());
  });
  if (report_status != DELONE_OK && status == DELONE_OK) status = report_status;

  if (produced) {
    if (output)
      *output = produced;
    else
      delone_mesh_destroy(produced);
  }
  if (status != DELONE_OK) set_last_error(status, message);
  return status;
}

} // extern "C"
