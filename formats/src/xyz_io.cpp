// XYZ point sets: one point a line, `x y z` or `x y z nx ny nz`; '#' starts a comment.
#include <delone_formats/error.hpp>
#include <delone_formats/mesh_io.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace delone {

MeshData read_xyz(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(DELONE_ERROR_NOT_FOUND, "cannot open '" + path + "'");
  MeshData m;
  std::vector<float> normals;
  int columns = -1;
  std::string line;
  size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    std::vector<double> v;
    std::string tok;
    while (ls >> tok) {
      char* end = nullptr;
      const double x = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0')
        fail(DELONE_ERROR_BAD_INPUT,
             "xyz '" + path + "' line " + std::to_string(line_no) + ": '" + tok + "' is not a number");
      if (!std::isfinite(x))
        fail(DELONE_ERROR_BAD_INPUT,
             "xyz '" + path + "' line " + std::to_string(line_no) + ": non-finite value " + tok);
      v.push_back(x);
    }
    if (v.empty()) continue;
    if (v.size() != 3 && v.size() != 6)
      fail(DELONE_ERROR_BAD_INPUT, "xyz '" + path + "' line " + std::to_string(line_no) +
                                       ": expected 3 or 6 numbers, found " + std::to_string(v.size()));
    if (columns < 0) columns = static_cast<int>(v.size());
    if (static_cast<int>(v.size()) != columns)
      fail(DELONE_ERROR_BAD_INPUT, "xyz '" + path + "' line " + std::to_string(line_no) + ": " +
                                       std::to_string(v.size()) + " numbers where earlier lines have " +
                                       std::to_string(columns));
    m.positions.insert(m.positions.end(), v.begin(), v.begin() + 3);
    if (columns == 6)
      for (int k = 3; k < 6; ++k)
        normals.push_back(static_cast<float>(v[k]));
  }
  if (m.positions.empty()) fail(DELONE_ERROR_BAD_INPUT, "xyz '" + path + "' has no points");
  if (columns == 6) m.set(Attribute{"NORMAL", DELONE_DOMAIN_VERTEX, DELONE_SCALAR_FLOAT32, 3, normals, {}});
  return m;
}

void write_xyz(const MeshData& mesh, const std::string& path) {
  const Attribute* n = mesh.find("NORMAL", DELONE_DOMAIN_VERTEX);
  if (n && (n->components != 3 || n->scalar != DELONE_SCALAR_FLOAT32)) n = nullptr;
  std::string out;
  out.reserve(mesh.vertex_count() * (n ? 100 : 60));
  char buf[256];
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    int len = std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g", mesh.positions[3 * i],
                            mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]);
    out.append(buf, len);
    if (n) {
      len = std::snprintf(buf, sizeof buf, " %.9g %.9g %.9g", n->f[3 * i], n->f[3 * i + 1], n->f[3 * i + 2]);
      out.append(buf, len);
    }
    out.push_back('\n');
  }
  write_file_atomically(path, out);
}

} // namespace delone
