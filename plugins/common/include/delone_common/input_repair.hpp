// The `repair` and `allow_partial` parameters every geometry operation shares: the input mesh
// is repaired (mesh.repair's defaults) before the algorithm sees it, or refused with what is
// wrong, and a result that misses a promised guarantee fails unless a best effort was asked.
#pragma once

#include <delone_common/mesh_repair.hpp>
#include <delone_common/plugin_host.hpp>

#include <string>

namespace delone {

// `schema` (an operation's JSON Schema) with the `repair`, `allow_partial` and `time_limit`
// properties added (the engine stops a run past its time_limit).
std::string with_input_repair_parameters(const char* schema);
// `schema` with `time_limit` only (operations that take any input as it is).
std::string with_time_limit_parameter(const char* schema);

// The input as the operation will use it. params: the run's (validated) parameters.
// repair=auto runs repair_mesh and logs what it changed; repair=none refuses a mesh with a
// repeated-vertex or zero-area face, a non-manifold edge or vertex, or inconsistent winding,
// naming each count. Both refuse a mesh with no triangles (left).
RepairedMesh prepare_surface(const Host& host, delone_mesh input, const nlohmann::json& params,
                             const std::string& op);

// Where a guarantee the operation promises does not hold: with allow_partial the result is
// kept and `problem` logged as a warning (the caller also puts it in its report); otherwise
// throws PluginError(OPERATION_FAILED) with it, so nothing is written.
void check_guarantee(const Host& host, const nlohmann::json& params, bool holds, const std::string& problem);

} // namespace delone
