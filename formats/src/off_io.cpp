// Geomview OFF with its [ST][C][N]OFF variants: per-vertex normals, colours (float 0..1 or
// integer 0..255) and texture coordinates, polygonal faces with optional colours. Comments
// ('#') may stand anywhere, also before the header.
#include "polygon_soup.hpp"
#include "polygon_triangulation.hpp"
#include "text_lines.hpp"

#include <delone_formats/mesh_io.hpp>

#include <cstdio>

namespace delone {

MeshData read_off(const std::string& path, std::vector<std::string>& warnings) {
  const std::string text = as_ascii_text(read_whole_file(path));
  if (text.empty()) fail(DELONE_ERROR_BAD_INPUT, "off '" + path + "' is empty");
  auto bad = [&](size_t line, const std::string& what) {
    fail(DELONE_ERROR_BAD_INPUT, "off '" + path + "' line " + std::to_string(line) + ": " + what);
  };
  TextLines lines(text, '#');
  if (!lines.next()) fail(DELONE_ERROR_BAD_INPUT, "off '" + path + "' has only comments");
  std::string header(lines.token());
  bool st = false, colour = false, normal = false;
  {
    std::string h = header;
    if (h.size() < 3 || h.compare(h.size() - 3, 3, "OFF") != 0)
      fail(DELONE_ERROR_BAD_INPUT,
           "off '" + path + "' does not start with an OFF header (found '" + header + "')");
    h.resize(h.size() - 3);
    if (h.rfind("ST", 0) == 0) st = true, h.erase(0, 2);
    if (!h.empty() && h[0] == 'C') colour = true, h.erase(0, 1);
    if (!h.empty() && h[0] == 'N') normal = true, h.erase(0, 1);
    if (!h.empty())
      fail(DELONE_ERROR_UNSUPPORTED, "off '" + path + "': header '" + header +
                                         "' is not supported (4OFF and nOFF are not 3D triangle data)");
  }
  if (lines.peek() && lines.line().find("BINARY") != std::string_view::npos)
    fail(DELONE_ERROR_UNSUPPORTED, "off '" + path + "': binary OFF is not supported");
  long long counts[3] = {-1, -1, 0};
  int found = 0;
  while (found < 2) {
    if (!lines.peek() && !lines.next())
      fail(DELONE_ERROR_BAD_INPUT, "off '" + path + "' ends before its vertex and face counts");
    while (lines.peek() && found < 3) {
      const std::string_view t = lines.token();
      if (t == "BINARY") fail(DELONE_ERROR_UNSUPPORTED, "off '" + path + "': binary OFF is not supported");
      if (!parse_integer(t, counts[found]) || counts[found] < 0)
        bad(lines.number(), "'" + std::string(t) + "' is not a vertex, face or edge count");
      ++found;
    }
  }
  const long long nv = counts[0], nf = counts[1];
  // Each vertex takes at least 6 bytes of text, each face 8: a count beyond that is a lie, not
  // a reason to allocate.
  if (nv > static_cast<long long>(text.size() / 6) + 1 || nf > static_cast<long long>(text.size() / 8) + 1)
    fail(DELONE_ERROR_BAD_INPUT, "off '" + path + "' declares " + std::to_string(nv) + " vertices and " +
                                     std::to_string(nf) + " faces, more than its " +
                                     std::to_string(text.size()) + " bytes can hold");
  auto truncated = [&](long long v, long long f) {
    fail(DELONE_ERROR_BAD_INPUT, "off '" + path + "' is truncated: its header declares " +
                                     std::to_string(nv) + " vertices and " + std::to_string(nf) +
                                     " faces, the file ends after " + std::to_string(v) + " vertices and " +
                                     std::to_string(f) + " faces");
  };
  MeshData m;
  m.positions.reserve(3 * nv);
  std::vector<float> normals, colours, uvs;
  bool colour_bytes = false;
  std::vector<double> x;
  for (long long i = 0; i < nv; ++i) {
    if (!lines.next()) truncated(i, 0);
    x.clear();
    while (lines.peek()) {
      const std::string_view t = lines.token();
      double value;
      if (!parse_number(t, value)) bad(lines.number(), not_a_number(t));
      x.push_back(value);
    }
    const size_t need = 3 + (normal ? 3 : 0) + (colour ? 3 : 0) + (st ? 2 : 0);
    if (x.size() < need && lines.offset() >= text.size()) truncated(i, 0);
    if (x.size() < need)
      bad(lines.number(), "vertex " + std::to_string(i) + " has " + std::to_string(x.size()) +
                              " numbers, the header '" + header + "' needs " + std::to_string(need));
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(x[k]))
        bad(lines.number(), "vertex " + std::to_string(i) + " has a non-finite coordinate");
    m.positions.insert(m.positions.end(), x.begin(), x.begin() + 3);
    size_t at = 3;
    if (normal) {
      for (int k = 0; k < 3; ++k)
        normals.push_back(static_cast<float>(x[at + k]));
      at += 3;
    }
    if (colour) {
      const size_t c = x.size() - at - (st ? 2 : 0) >= 4 ? 4 : 3;
      for (size_t k = 0; k < 4; ++k) {
        const double value = k < c ? x[at + k] : -1.0; // -1: no alpha, set below
        colour_bytes |= value > 1.0;
        colours.push_back(static_cast<float>(value));
      }
      at += c;
    }
    if (st) uvs.insert(uvs.end(), {static_cast<float>(x[at]), static_cast<float>(x[at + 1])});
  }
  std::vector<uint32_t> polygon;
  std::vector<float> face_colours;
  bool all_faces_coloured = true, face_colour_bytes = false;
  size_t short_faces = 0;
  for (long long i = 0; i < nf; ++i) {
    if (!lines.next()) truncated(nv, i);
    long long n = 0;
    const std::string_view first = lines.token();
    if (!parse_integer(first, n) || n < 0)
      bad(lines.number(),
          "face " + std::to_string(i) + " starts with '" + std::string(first) + "', not a corner count");
    polygon.clear();
    for (long long k = 0; k < n; ++k) {
      const std::string_view t = lines.token();
      long long id = 0;
      if (t.empty() && lines.offset() >= text.size()) truncated(nv, i);
      if (t.empty())
        bad(lines.number(), "face " + std::to_string(i) + " declares " + std::to_string(n) +
                                " corners, lists " + std::to_string(k));
      if (!parse_integer(t, id)) bad(lines.number(), "'" + std::string(t) + "' is not a vertex index");
      if (id < 0 || id >= nv)
        bad(lines.number(), "face " + std::to_string(i) + " refers to vertex " + std::to_string(id) +
                                ", but there are " + std::to_string(nv) + " vertices");
      polygon.push_back(static_cast<uint32_t>(id));
    }
    std::vector<double> c;
    while (lines.peek()) {
      double value;
      if (!parse_number(lines.token(), value)) break;
      c.push_back(value);
    }
    const size_t added = append_polygon(m.triangles, polygon, m.positions);
    if (!added) ++short_faces;
    all_faces_coloured &= c.size() >= 3;
    if (c.size() >= 3)
      for (size_t t = 0; t < added; ++t)
        for (size_t k = 0; k < 4; ++k) {
          const double value = k < c.size() ? c[k] : -1.0;
          face_colour_bytes |= value > 1.0;
          face_colours.push_back(static_cast<float>(value));
        }
  }
  if (short_faces)
    warnings.push_back(std::to_string(short_faces) + " faces with fewer than 3 corners skipped");
  // Colours written as bytes (0..255) or as floats (0..1), the file's choice; alpha defaults to opaque.
  auto finish_colours = [](std::vector<float>& c, bool bytes) {
    for (size_t i = 0; i < c.size(); ++i) {
      if (c[i] < 0)
        c[i] = 1.0f;
      else if (bytes)
        c[i] /= 255.0f;
    }
  };
  if (normal) m.set(float_attribute("NORMAL", DELONE_DOMAIN_VERTEX, 3, std::move(normals)));
  if (colour) {
    finish_colours(colours, colour_bytes);
    m.set(float_attribute("COLOR_0", DELONE_DOMAIN_VERTEX, 4, std::move(colours)));
  }
  if (st) m.set(float_attribute("TEXCOORD_0", DELONE_DOMAIN_VERTEX, 2, std::move(uvs)));
  if (all_faces_coloured && nf > 0 && !face_colours.empty()) {
    finish_colours(face_colours, face_colour_bytes);
    m.set(float_attribute("COLOR_0", DELONE_DOMAIN_FACE, 4, std::move(face_colours)));
  }
  if (m.positions.empty()) fail(DELONE_ERROR_BAD_INPUT, "off '" + path + "' has no vertices");
  return m;
}

void write_off(const MeshData& mesh, const std::string& path) {
  const auto [colour, uv, normal] = writable_channels(mesh);
  const Attribute* face_colour = mesh.find("COLOR_0", DELONE_DOMAIN_FACE);
  if (face_colour && !is_colour(*face_colour)) face_colour = nullptr;
  std::string out = std::string(uv ? "ST" : "") + (colour ? "C" : "") + (normal ? "N" : "") + "OFF\n";
  char buf[256];
  out.append(buf, std::snprintf(buf, sizeof buf, "%zu %zu 0\n", mesh.vertex_count(), mesh.triangle_count()));
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    const double* p = &mesh.positions[3 * i];
    int len = std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g", p[0], p[1], p[2]);
    if (normal)
      len += std::snprintf(buf + len, sizeof buf - len, " %.9g %.9g %.9g", normal->f[3 * i],
                           normal->f[3 * i + 1], normal->f[3 * i + 2]);
    if (colour) {
      const float* c = &colour->f[colour->components * i];
      len += std::snprintf(buf + len, sizeof buf - len, " %.9g %.9g %.9g %.9g", c[0], c[1], c[2],
                           colour->components == 4 ? c[3] : 1.0f);
    }
    if (uv) len += std::snprintf(buf + len, sizeof buf - len, " %.9g %.9g", uv->f[2 * i], uv->f[2 * i + 1]);
    out.append(buf, len).push_back('\n');
  }
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    int len = std::snprintf(buf, sizeof buf, "3 %u %u %u", mesh.triangles[3 * t], mesh.triangles[3 * t + 1],
                            mesh.triangles[3 * t + 2]);
    if (face_colour) {
      const float* c = &face_colour->f[face_colour->components * t];
      len += std::snprintf(buf + len, sizeof buf - len, " %.9g %.9g %.9g %.9g", c[0], c[1], c[2],
                           face_colour->components == 4 ? c[3] : 1.0f);
    }
    out.append(buf, len).push_back('\n');
  }
  write_file_atomically(path, out);
}

} // namespace delone
