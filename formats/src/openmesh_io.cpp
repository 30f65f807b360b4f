// OBJ, PLY (ascii and binary), OFF and STL through OpenMesh's readers and writers.
#include <delone_formats/error.hpp>
#include <delone_formats/mesh_io.hpp>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>

namespace delone {
namespace {

struct Traits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  using TexCoord2D = OpenMesh::Vec2f;
  using Color = OpenMesh::Vec4f;
};
using OMesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;

// OpenMesh reports problems on std::cerr through its global omerr stream (one line per bad
// face, which floods a terminal); capture them instead, so a failure message can quote the
// first one. The streams are global, hence the lock.
std::mutex openmesh_streams;

class CaptureOpenMeshErrors {
public:
  CaptureOpenMeshErrors() : lock_(openmesh_streams) {
    omerr().disconnect(std::cerr);
    omerr().connect(buffer_);
    omlog().disable();
    omout().disable();
  }
  ~CaptureOpenMeshErrors() {
    omerr().disconnect(buffer_);
    omerr().connect(std::cerr);
  }
  // The first distinct line OpenMesh printed, with how often it repeated.
  std::string text() const {
    std::istringstream in(buffer_.str());
    std::string first, line;
    size_t repeats = 0;
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      if (first.empty()) first = line;
      if (line == first) ++repeats;
    }
    while (!first.empty() && (first.back() == ' ' || first.back() == '\r'))
      first.pop_back();
    if (repeats > 1) first += " (" + std::to_string(repeats) + " times)";
    return first;
  }

private:
  std::lock_guard<std::mutex> lock_;
  std::ostringstream buffer_;
};

// What the file says it holds, read from its header (OFF, PLY) or by counting lines (OBJ,
// ASCII STL). OpenMesh's readers skip faces they cannot add and stop quietly at a truncated
// file; comparing with these counts turns that silent loss into an error.
struct Declared {
  long vertices = -1; // -1: unknown
  long faces = -1;
};

Declared declared_counts(const std::string& path, const std::string& format) {
  Declared d;
  std::ifstream in(path, std::ios::binary);
  if (format == "off") {
    std::string tok;
    std::vector<long> nums;
    in >> tok;
    if (tok.find("OFF") == std::string::npos || tok.find("BINARY") != std::string::npos) return d;
    std::string line;
    while (nums.size() < 2 && in >> tok) {
      if (tok[0] == '#') {
        std::getline(in, line);
        continue;
      }
      if (tok == "BINARY") return d;
      char* end = nullptr;
      const long v = std::strtol(tok.c_str(), &end, 10);
      if (*end) return d;
      nums.push_back(v);
    }
    if (nums.size() == 2) d.vertices = nums[0], d.faces = nums[1];
  } else if (format == "ply") {
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      std::string a, b;
      long n = -1;
      ls >> a >> b >> n;
      if (a == "element" && b == "vertex") d.vertices = n;
      if (a == "element" && b == "face") d.faces = n;
      if (a == "end_header") break;
    }
    if (d.faces < 0 && d.vertices >= 0) d.faces = 0;
  } else if (format == "obj") {
    d.vertices = 0, d.faces = 0;
    std::string line;
    while (std::getline(in, line)) {
      if (line.size() > 2 && line[0] == 'v' && (line[1] == ' ' || line[1] == '\t')) ++d.vertices;
      if (line.size() > 2 && line[0] == 'f' && (line[1] == ' ' || line[1] == '\t')) ++d.faces;
    }
  } else if (format == "stl") {
    char head[84] = {};
    in.read(head, 84);
    const std::streamsize got = in.gcount();
    const bool ascii = std::string(head, std::min<std::streamsize>(got, 5)) == "solid" &&
                       std::string(head, got).find("facet") != std::string::npos;
    if (!ascii && got == 84) {
      uint32_t n;
      std::memcpy(&n, head + 80, 4);
      in.seekg(0, std::ios::end);
      const auto size = static_cast<unsigned long long>(in.tellg());
      if (size < 84ull + 50ull * n)
        fail(DELONE_ERROR_BAD_INPUT, "stl '" + path + "' is truncated: its header declares " +
                                         std::to_string(n) + " triangles (" +
                                         std::to_string(84ull + 50ull * n) + " bytes), the file has " +
                                         std::to_string(size) + " bytes");
    }
  }
  return d;
}

} // namespace

MeshData read_openmesh(const std::string& path, const std::string& format,
                       std::vector<std::string>& warnings) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail(DELONE_ERROR_NOT_FOUND, "cannot open '" + path + "'");
  if (std::filesystem::file_size(path, ec) == 0)
    fail(DELONE_ERROR_BAD_INPUT, format + " '" + path + "' is empty");
  OMesh om;
  om.request_vertex_normals();
  om.request_vertex_colors();
  om.request_vertex_texcoords2D();
  OpenMesh::IO::Options opt;
  opt += OpenMesh::IO::Options::VertexNormal;
  opt += OpenMesh::IO::Options::VertexColor;
  opt += OpenMesh::IO::Options::VertexTexCoord;
  if (format == "ply" || format == "off") opt += OpenMesh::IO::Options::ColorFloat;
  bool ok;
  std::string log;
  {
    CaptureOpenMeshErrors capture;
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == "." + format) {
      ok = OpenMesh::IO::read_mesh(om, path, opt);
    } else {
      // OpenMesh picks its reader by extension: hand it a stream and the format instead.
      std::ifstream in(path, std::ios::binary);
      ok = OpenMesh::IO::read_mesh(om, in, format, opt);
    }
    log = capture.text();
  }
  if (!ok)
    fail(DELONE_ERROR_BAD_INPUT,
         format + " '" + path + "' cannot be read" + (log.empty() ? std::string() : ": " + log));
  if (!log.empty()) warnings.push_back(log);
  const Declared declared = declared_counts(path, format);
  // A polygon becomes several triangles, so only a shortfall of faces is an error.
  if ((declared.vertices >= 0 && long(om.n_vertices()) != declared.vertices) ||
      (declared.faces >= 0 && long(om.n_faces()) < declared.faces))
    fail(DELONE_ERROR_BAD_INPUT,
         format + " '" + path + "' declares " + std::to_string(declared.vertices) + " vertices and " +
             std::to_string(declared.faces) + " faces, but only " + std::to_string(om.n_vertices()) +
             " vertices and " + std::to_string(om.n_faces()) +
             " faces could be read (a malformed number, a face referring to a missing vertex, a "
             "non-manifold face, or a truncated file)" +
             (log.empty() ? std::string() : "; OpenMesh says: " + log));

  MeshData m;
  m.positions.reserve(om.n_vertices() * 3);
  for (auto v : om.vertices()) {
    const auto& p = om.point(v);
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(p[k]))
        fail(DELONE_ERROR_BAD_INPUT,
             format + " '" + path + "': vertex " + std::to_string(v.idx()) + " has a non-finite coordinate");
      m.positions.push_back(p[k]);
    }
  }
  for (auto f : om.faces()) {
    // OpenMesh's TriMesh triangulates polygons as a fan while reading.
    for (auto v : om.fv_range(f))
      m.triangles.push_back(static_cast<uint32_t>(v.idx()));
  }
  const size_t n = om.n_vertices();
  if (n == 0) fail(DELONE_ERROR_BAD_INPUT, format + " '" + path + "' has no vertices");
  if (opt.check(OpenMesh::IO::Options::VertexNormal)) {
    Attribute a{"NORMAL", DELONE_DOMAIN_VERTEX, DELONE_SCALAR_FLOAT32, 3, {}, {}};
    for (auto v : om.vertices())
      for (int k = 0; k < 3; ++k)
        a.f.push_back(static_cast<float>(om.normal(v)[k]));
    m.set(std::move(a));
  }
  if (opt.check(OpenMesh::IO::Options::VertexTexCoord)) {
    Attribute a{"TEXCOORD_0", DELONE_DOMAIN_VERTEX, DELONE_SCALAR_FLOAT32, 2, {}, {}};
    for (auto v : om.vertices())
      for (int k = 0; k < 2; ++k)
        a.f.push_back(om.texcoord2D(v)[k]);
    m.set(std::move(a));
  }
  if (opt.check(OpenMesh::IO::Options::VertexColor)) {
    Attribute a{"COLOR_0", DELONE_DOMAIN_VERTEX, DELONE_SCALAR_FLOAT32, 4, {}, {}};
    const bool has_alpha = opt.check(OpenMesh::IO::Options::ColorAlpha);
    for (auto v : om.vertices()) {
      const auto c = om.color(v);
      // OpenMesh hands integer colours over as 0..255 even with ColorFloat in some readers.
      const float scale = (c[0] > 1.0f || c[1] > 1.0f || c[2] > 1.0f) ? 1.0f / 255.0f : 1.0f;
      for (int k = 0; k < 3; ++k)
        a.f.push_back(c[k] * scale);
      a.f.push_back(has_alpha ? c[3] * scale : 1.0f);
    }
    m.set(std::move(a));
  }
  return m;
}

void write_openmesh(const MeshData& mesh, const std::string& path, const std::string& format, bool ascii) {
  OMesh om;
  std::vector<OMesh::VertexHandle> vh;
  vh.reserve(mesh.vertex_count());
  for (size_t i = 0; i < mesh.vertex_count(); ++i)
    vh.push_back(om.add_vertex(
        OMesh::Point(mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2])));
  // OpenMesh refuses faces that would make an edge non-manifold; write them with duplicated
  // vertices instead of dropping them, so no triangle is lost.
  std::vector<size_t> origin(mesh.vertex_count());
  for (size_t i = 0; i < origin.size(); ++i)
    origin[i] = i;
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    std::array<OMesh::VertexHandle, 3> f = {vh[mesh.triangles[3 * t]], vh[mesh.triangles[3 * t + 1]],
                                            vh[mesh.triangles[3 * t + 2]]};
    if (!om.add_face(f[0], f[1], f[2]).is_valid()) {
      for (int k = 0; k < 3; ++k) {
        f[k] = om.add_vertex(om.point(f[k]));
        origin.push_back(mesh.triangles[3 * t + k]);
      }
      om.add_face(f[0], f[1], f[2]);
    }
  }
  OpenMesh::IO::Options opt;
  if (!ascii && (format == "ply" || format == "stl")) opt += OpenMesh::IO::Options::Binary;
  const Attribute* normals = mesh.find("NORMAL", DELONE_DOMAIN_VERTEX);
  if (normals && normals->components == 3 && normals->scalar == DELONE_SCALAR_FLOAT32 && format != "stl") {
    om.request_vertex_normals();
    for (size_t i = 0; i < om.n_vertices(); ++i) {
      const size_t s = origin[i];
      om.set_normal(OMesh::VertexHandle(static_cast<int>(i)),
                    OMesh::Normal(normals->f[3 * s], normals->f[3 * s + 1], normals->f[3 * s + 2]));
    }
    opt += OpenMesh::IO::Options::VertexNormal;
  }
  const std::string tmp = temporary_path_beside(path, "." + format);
  bool ok;
  std::string log;
  {
    CaptureOpenMeshErrors capture;
    ok = OpenMesh::IO::write_mesh(om, tmp, opt, 17);
    log = capture.text();
  }
  if (!ok) {
    std::remove(tmp.c_str());
    fail(DELONE_ERROR_IO,
         "cannot write " + format + " '" + path + "'" + (log.empty() ? std::string() : ": " + log));
  }
  commit_temporary(tmp, path);
}

} // namespace delone
