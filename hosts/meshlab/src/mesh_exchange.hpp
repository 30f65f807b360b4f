// The MeshLab document's mesh (CMeshO) to and from a Delone mesh, by direct buffers through the
// C ABI (delone.hpp). What crosses, both ways: positions, triangles, vertex normals, vertex and
// face colours, vertex texture coordinates and vertex quality; scalar results come back as
// MeshLab custom attributes as well, so nothing the engine returns is dropped.
#pragma once

#include <delone/delone.hpp>

#include <string>
#include <vector>

class MeshModel;

namespace delone_meshlab {

// The vertex attribute MeshLab's quality travels as: PLY's `quality` property, as Delone's PLY
// reader names it, so a mesh saved by MeshLab and one handed over directly agree.
constexpr const char kQualityAttribute[] = "_quality";

// Live vertices and faces only (MeshLab marks deleted ones); a mesh without faces is a point set.
delone::Mesh to_delone(const MeshModel& model);

// Replaces the model's mesh with `mesh` and returns what MeshLab should be told it holds now
// (a MeshModel::MM_* mask). Vertex quality comes from _EPSILON when the result has it (the
// net's local covering radius), else from _quality; face colours from a face COLOR_0, else from
// _REGION (one colour per region). `notes` gets one line per attribute that was mapped.
int from_delone(const delone::Mesh& mesh, MeshModel& model, std::vector<std::string>* notes = nullptr);

} // namespace delone_meshlab
