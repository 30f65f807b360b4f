// Reading and writing meshes: glTF 2.0 (tinygltf), OBJ/PLY/OFF/STL (OpenMesh), XYZ.
#pragma once

#include <delone_formats/mesh_data.hpp>

#include <string>
#include <vector>

namespace delone {

struct ReadOptions {
  std::string format;      // "" : from the extension
  bool keep_local = false; // glTF: ignore node transforms
};

struct WriteOptions {
  std::string format; // "" : from the extension
  bool ascii = false; // PLY/STL
  bool embed = false; // .gltf: data-URI buffers instead of a .bin beside it
};

// Lower-case format name ("gltf", "glb", "obj", "ply", "off", "stl", "xyz") from an explicit
// override or the extension; throws NOT_FOUND-free UNSUPPORTED for anything else.
std::string format_of(const std::string& path, const std::string& override_format);

// Throws delone::Error with a message naming the file and what is wrong. `warnings` collects
// what was skipped (e.g. line primitives) so callers can log it.
MeshData read_mesh(const std::string& path, const ReadOptions& options,
                   std::vector<std::string>* warnings = nullptr);
// Atomic: writes beside `path` under a temporary name, then renames.
void write_mesh(const MeshData& mesh, const std::string& path, const WriteOptions& options);

// Per-format entry points, used by read_mesh/write_mesh.
MeshData read_gltf(const std::string& path, bool binary, const ReadOptions& options,
                   std::vector<std::string>& warnings);
void write_gltf(const MeshData& mesh, const std::string& path, bool binary, bool embed);
MeshData read_obj(const std::string& path, std::vector<std::string>& warnings);
void write_obj(const MeshData& mesh, const std::string& path);
MeshData read_off(const std::string& path, std::vector<std::string>& warnings);
void write_off(const MeshData& mesh, const std::string& path);
MeshData read_ply(const std::string& path, std::vector<std::string>& warnings);
void write_ply(const MeshData& mesh, const std::string& path, bool ascii);
MeshData read_stl(const std::string& path, std::vector<std::string>& warnings);
void write_stl(const MeshData& mesh, const std::string& path, bool ascii);
MeshData read_xyz(const std::string& path);
void write_xyz(const MeshData& mesh, const std::string& path);

// Writes `bytes` to `path` atomically (temporary file in the same folder, fsync, rename).
void write_file_atomically(const std::string& path, const std::string& bytes);
// A unique temporary path beside `path` (same folder, so rename is atomic).
std::string temporary_path_beside(const std::string& path, const std::string& suffix);
void commit_temporary(const std::string& temporary, const std::string& path);

} // namespace delone
