// Carrying an input's vertex attributes (TEXCOORD_0, COLOR_0, custom `_` ones) onto a new
// mesh of the same surface: each output face corner takes the values at its vertex's closest
// input point (the engine's oracle), interpolated in the input triangle there; uint32 labels
// take the nearest corner's. Attribute seams (a welded input vertex whose sides differ, as
// glTF writes UV seams) are kept: a corner reads its values on its own face's side of any
// seam (searched from the input triangle nearest the face's centre without crossing one), and
// an output vertex whose corners then disagree is split into one copy per fan of agreeing
// corners.
#pragma once

#include <delone_common/mesh_repair.hpp>
#include <delone_common/plugin_host.hpp>

#include <string>
#include <vector>

namespace delone {

struct CarriedAttribute {
  std::string name;
  delone_scalar scalar = DELONE_SCALAR_FLOAT32;
  uint32_t components = 1;
  std::vector<float> f;    // per element, when FLOAT32
  std::vector<uint32_t> u; // per element, when UINT32
};

// The input's vertex attributes worth carrying: all but NORMAL (a function of the new
// geometry) and the names in `except` (what the operation writes itself).
std::vector<CarriedAttribute> read_carried_attributes(const Host& host, delone_mesh input,
                                                      const std::vector<std::string>& except);

struct TransferredMesh {
  SurfaceMesh mesh;                         // the output, seam vertices split
  std::vector<uint32_t> origin;             // per vertex, the vertex of the output it copies
  std::vector<CarriedAttribute> attributes; // per vertex of `mesh`
  size_t charts = 0, seam_copies = 0;
};

// `reference` is the input as the operation used it (repaired), whose corners name the input
// vertices the attributes belong to. Without attributes, returns `output` unchanged.
TransferredMesh transfer_attributes(const Host& host, const std::vector<CarriedAttribute>& attributes,
                                    const RepairedMesh& reference, const SurfaceMesh& output);

// The repaired mesh itself with its corners' input attributes: a vertex whose corners came
// from input vertices with different values (a seam welding crossed) is split into one copy
// per distinct set of values, so nothing the input held is lost. `origin` names the vertex
// of `repaired.mesh` each copy belongs to.
TransferredMesh split_at_attribute_seams(const std::vector<CarriedAttribute>& attributes,
                                         const RepairedMesh& repaired);

// Writes the carried attributes onto a mesh made from `transferred.mesh`.
void write_carried_attributes(const Host& host, delone_mesh mesh, const TransferredMesh& transferred);

// Per-vertex values of the unsplit output, copied to the split one.
template <class T>
std::vector<T> follow_origin(const std::vector<T>& values, const std::vector<uint32_t>& origin,
                             size_t per = 1) {
  std::vector<T> out(origin.size() * per);
  for (size_t i = 0; i < origin.size(); ++i)
    for (size_t k = 0; k < per; ++k)
      out[i * per + k] = values[origin[i] * per + k];
  return out;
}

} // namespace delone
