// Format dispatch by extension (or an explicit name).
#include <delone_formats/error.hpp>
#include <delone_formats/mesh_io.hpp>

#include <algorithm>
#include <filesystem>

namespace delone {

std::string format_of(const std::string& path, const std::string& override_format) {
  std::string f = override_format;
  if (f.empty()) {
    f = std::filesystem::path(path).extension().string();
    if (!f.empty() && f[0] == '.') f.erase(0, 1);
  }
  std::transform(f.begin(), f.end(), f.begin(), [](unsigned char c) { return std::tolower(c); });
  static const char* known[] = {"gltf", "glb", "obj", "ply", "off", "stl", "xyz"};
  for (const char* k : known)
    if (f == k) return f;
  fail(DELONE_ERROR_UNSUPPORTED,
       "'" + path + "': unknown format '" + f + "' (known: gltf, glb, obj, ply, off, stl, xyz)");
}

MeshData read_mesh(const std::string& path, const ReadOptions& options, std::vector<std::string>* warnings) {
  std::vector<std::string> local;
  std::vector<std::string>& w = warnings ? *warnings : local;
  const std::string f = format_of(path, options.format);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    fail(DELONE_ERROR_NOT_FOUND, "cannot open '" + path + "': no such file");
  if (std::filesystem::is_directory(path, ec)) fail(DELONE_ERROR_BAD_INPUT, "'" + path + "' is a folder");
  MeshData m;
  if (f == "gltf" || f == "glb")
    m = read_gltf(path, f == "glb", options, w);
  else if (f == "xyz")
    m = read_xyz(path);
  else if (f == "obj")
    m = read_obj(path, w);
  else if (f == "off")
    m = read_off(path, w);
  else if (f == "ply")
    m = read_ply(path, w);
  else
    m = read_stl(path, w);
  m.validate(path);
  return m;
}

void write_mesh(const MeshData& mesh, const std::string& path, const WriteOptions& options) {
  const std::string f = format_of(path, options.format);
  mesh.validate("mesh to write to '" + path + "'");
  if (mesh.vertex_count() == 0)
    fail(DELONE_ERROR_INVALID_ARGUMENT, "cannot write an empty mesh to '" + path + "'");
  if (f == "gltf" || f == "glb")
    write_gltf(mesh, path, f == "glb", options.embed);
  else if (f == "xyz")
    write_xyz(mesh, path);
  else if (f == "obj")
    write_obj(mesh, path);
  else if (f == "off")
    write_off(mesh, path);
  else if (f == "ply")
    write_ply(mesh, path, options.ascii);
  else {
    if (mesh.triangles.empty()) fail(DELONE_ERROR_UNSUPPORTED, "'" + path + "': stl cannot hold a point set");
    write_stl(mesh, path, options.ascii);
  }
}

} // namespace delone
