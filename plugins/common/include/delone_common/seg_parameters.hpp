// The parameters of an SEG metric (paper 002) as operations take them: the embedding's
// attribute channels and weights, the position scale, and the scaling d. Shared by every
// operation offering metric = seg, so they read alike everywhere.
#pragma once

#include <delone_common/mesh_repair.hpp>
#include <delone_common/plugin_host.hpp>
#include <delone_common/seg_metric.hpp>

#include <nlohmann/json.hpp>

#include <string>

namespace delone {

// `schema` (an operation's JSON Schema) with the seg_* properties added.
std::string with_seg_parameters(const std::string& schema);

struct SegSetup {
  Embedding embedding; // of the repaired mesh's vertices
  SegScaling scaling;
  nlohmann::json report; // what was used: channels, weights, dimension, scaling
};

// The embedding x(p) = (seg_position_scale p, w_i diagonal f_i(p), ...) of `mesh` (the input as
// repaired, `vertex_source` mapping its vertices to the input's) from the seg_* parameters:
// NORMAL is the mesh's own angle-weighted vertex normals (the isophotic lift); any other name is
// a float vertex attribute of `input`, read through vertex_source. Throws PluginError(BAD_INPUT
// or INVALID_ARGUMENT) naming a missing attribute, a weight count that does not match, or the
// scaling condition that fails.
SegSetup seg_setup(const Host& host, delone_mesh input, const RepairedMesh& mesh,
                   const nlohmann::json& params, const std::string& op);

} // namespace delone
