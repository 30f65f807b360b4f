// Wavefront OBJ: v (with the common `v x y z r g b` colour extension), vt, vn and polygonal f
// with v/vt/vn corners. A position used with two texture coordinates or normals (a seam)
// becomes two vertices, as glTF stores it; mesh.repair welds them by position.
#include "polygon_soup.hpp"
#include "polygon_triangulation.hpp"
#include "text_lines.hpp"

#include <delone_formats/mesh_io.hpp>

#include <array>
#include <cinttypes>
#include <cstdio>
#include <map>
#include <unordered_map>

namespace delone {
namespace {

struct Corner {
  long long v = 0, vt = -1, vn = -1; // 0-based; -1: absent
};

struct CornerHash {
  size_t operator()(const Corner& c) const {
    return std::hash<long long>()(c.v * 1000003 ^ (c.vt + 1) * 7919 ^ (c.vn + 1));
  }
};
bool operator==(const Corner& a, const Corner& b) {
  return a.v == b.v && a.vt == b.vt && a.vn == b.vn;
}

} // namespace

MeshData read_obj(const std::string& path, std::vector<std::string>& warnings) {
  const std::string text = as_ascii_text(read_whole_file(path));
  if (text.empty()) fail(DELONE_ERROR_BAD_INPUT, "obj '" + path + "' is empty");
  auto bad = [&](size_t line, const std::string& what) {
    fail(DELONE_ERROR_BAD_INPUT, "obj '" + path + "' line " + std::to_string(line) + ": " + what);
  };
  std::vector<double> v;
  std::vector<float> colours, vt, vn;
  bool any_colour = false;
  struct Face {
    size_t line;
    size_t first, count; // into corners
  };
  std::vector<Corner> corners;
  std::vector<Face> faces;
  size_t skipped_lines = 0, short_faces = 0;
  TextLines lines(text, '#');
  while (lines.next()) {
    const std::string_view key = lines.token();
    const size_t ln = lines.number();
    auto numbers = [&](std::array<double, 7>& out) {
      size_t n = 0;
      while (lines.peek()) {
        const std::string_view t = lines.token();
        if (n == out.size()) break;
        if (!parse_number(t, out[n])) bad(ln, not_a_number(t));
        ++n;
      }
      return n;
    };
    std::array<double, 7> x{};
    if (key == "v") {
      const size_t n = numbers(x);
      if (n < 3) bad(ln, "a vertex needs 3 coordinates, found " + std::to_string(n));
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(x[k])) bad(ln, "vertex " + std::to_string(v.size() / 3 + 1) + " is not finite");
      v.insert(v.end(), {x[0], x[1], x[2]});
      const bool coloured = n >= 6;
      any_colour |= coloured;
      for (int k = 3; k < 6; ++k)
        colours.push_back(coloured ? static_cast<float>(x[k]) : 1.0f);
    } else if (key == "vt") {
      const size_t n = numbers(x);
      if (n < 1) bad(ln, "a texture coordinate needs at least 1 number");
      vt.insert(vt.end(), {static_cast<float>(x[0]), n > 1 ? static_cast<float>(x[1]) : 0.0f});
    } else if (key == "vn") {
      if (numbers(x) < 3) bad(ln, "a normal needs 3 numbers");
      vn.insert(vn.end(), {static_cast<float>(x[0]), static_cast<float>(x[1]), static_cast<float>(x[2])});
    } else if (key == "f") {
      Face f{ln, corners.size(), 0};
      while (lines.peek()) {
        const std::string_view t = lines.token();
        Corner c;
        long long* slot[3] = {&c.v, &c.vt, &c.vn};
        const size_t counts[3] = {v.size() / 3, vt.size() / 2, vn.size() / 3};
        size_t field = 0, start = 0;
        for (size_t i = 0; i <= t.size(); ++i) {
          if (i < t.size() && t[i] != '/') continue;
          if (field > 2) bad(ln, "face corner '" + std::string(t) + "' has more than 3 fields");
          const std::string_view part = t.substr(start, i - start);
          if (!part.empty()) {
            long long k = 0;
            if (!parse_integer(part, k) || k == 0)
              bad(ln, "face corner '" + std::string(t) + "' is not a valid index");
            // Negative indices count back from the last element defined so far.
            *slot[field] = k > 0 ? k - 1 : static_cast<long long>(counts[field]) + k;
            if (*slot[field] < 0)
              bad(ln, "face corner '" + std::string(t) + "' refers before the first element");
          } else if (field == 0) {
            bad(ln, "face corner '" + std::string(t) + "' has no vertex index");
          }
          ++field, start = i + 1;
        }
        corners.push_back(c);
        ++f.count;
      }
      if (f.count < 3) {
        ++short_faces;
        corners.resize(f.first);
        continue;
      }
      faces.push_back(f);
    } else if (key == "l" || key == "p" || key == "curv" || key == "surf") {
      ++skipped_lines;
    }
    // Grouping, smoothing and material statements (o, g, s, usemtl, mtllib) carry no geometry.
  }
  if (v.empty()) fail(DELONE_ERROR_BAD_INPUT, "obj '" + path + "' has no vertices");
  const size_t nv = v.size() / 3;
  bool any_vt = false, any_vn = false;
  for (const Face& f : faces)
    for (size_t i = f.first; i < f.first + f.count; ++i) {
      const Corner& c = corners[i];
      if (c.v >= static_cast<long long>(nv))
        bad(f.line, "face refers to vertex " + std::to_string(c.v + 1) + ", but the file has " +
                        std::to_string(nv) + " vertices");
      if (c.vt >= static_cast<long long>(vt.size() / 2))
        bad(f.line, "face refers to texture coordinate " + std::to_string(c.vt + 1) + ", but the file has " +
                        std::to_string(vt.size() / 2));
      if (c.vn >= static_cast<long long>(vn.size() / 3))
        bad(f.line, "face refers to normal " + std::to_string(c.vn + 1) + ", but the file has " +
                        std::to_string(vn.size() / 3));
      any_vt |= c.vt >= 0, any_vn |= c.vn >= 0;
    }
  if (skipped_lines)
    warnings.push_back(std::to_string(skipped_lines) + " line, point or curve elements skipped");
  if (short_faces)
    warnings.push_back(std::to_string(short_faces) + " faces with fewer than 3 corners skipped");

  MeshData m;
  m.positions = std::move(v);
  std::vector<float> out_colours = colours, out_vt, out_vn;
  if (any_vt) out_vt.assign(2 * nv, 0.0f);
  if (any_vn) out_vn.assign(3 * nv, 0.0f);
  // A corner's vertex: the position's own index the first time it is used, a new vertex for
  // each further texture-coordinate/normal combination.
  std::vector<Corner> first_use(nv, Corner{-1, -1, -1});
  std::unordered_map<Corner, uint32_t, CornerHash> extra;
  auto vertex_of = [&](const Corner& c) -> uint32_t {
    Corner& first = first_use[c.v];
    auto assign = [&](uint32_t id) {
      if (any_vt && c.vt >= 0) out_vt[2 * id] = vt[2 * c.vt], out_vt[2 * id + 1] = vt[2 * c.vt + 1];
      if (any_vn && c.vn >= 0)
        for (int k = 0; k < 3; ++k)
          out_vn[3 * id + k] = vn[3 * c.vn + k];
    };
    if (first.v < 0) {
      first = c;
      assign(static_cast<uint32_t>(c.v));
      return static_cast<uint32_t>(c.v);
    }
    if (first == c) return static_cast<uint32_t>(c.v);
    auto [it, added] = extra.try_emplace(c, static_cast<uint32_t>(m.positions.size() / 3));
    if (added) {
      for (int k = 0; k < 3; ++k)
        m.positions.push_back(m.positions[3 * c.v + k]);
      for (int k = 0; k < 3; ++k)
        out_colours.push_back(colours[3 * c.v + k]);
      if (any_vt) out_vt.resize(out_vt.size() + 2);
      if (any_vn) out_vn.resize(out_vn.size() + 3);
      assign(it->second);
    }
    return it->second;
  };
  std::vector<uint32_t> polygon;
  for (const Face& f : faces) {
    polygon.clear();
    for (size_t i = f.first; i < f.first + f.count; ++i)
      polygon.push_back(vertex_of(corners[i]));
    append_polygon(m.triangles, polygon, m.positions);
  }
  if (any_colour) m.set(float_attribute("COLOR_0", DELONE_DOMAIN_VERTEX, 3, std::move(out_colours)));
  if (any_vt) m.set(float_attribute("TEXCOORD_0", DELONE_DOMAIN_VERTEX, 2, std::move(out_vt)));
  if (any_vn) m.set(float_attribute("NORMAL", DELONE_DOMAIN_VERTEX, 3, std::move(out_vn)));
  return m;
}

void write_obj(const MeshData& mesh, const std::string& path) {
  const auto [colour, uv, normal] = writable_channels(mesh);
  std::string out = "# written by Delone\n";
  char buf[160];
  const size_t n = mesh.vertex_count();
  for (size_t i = 0; i < n; ++i) {
    const double* p = &mesh.positions[3 * i];
    int len = std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g", p[0], p[1], p[2]);
    if (colour) {
      const float* c = &colour->f[colour->components * i];
      len += std::snprintf(buf + len, sizeof buf - len, " %.9g %.9g %.9g", c[0], c[1], c[2]);
    }
    out.append(buf, len).push_back('\n');
  }
  if (uv)
    for (size_t i = 0; i < n; ++i)
      out.append(buf, std::snprintf(buf, sizeof buf, "vt %.9g %.9g\n", uv->f[2 * i], uv->f[2 * i + 1]));
  if (normal)
    for (size_t i = 0; i < n; ++i)
      out.append(buf, std::snprintf(buf, sizeof buf, "vn %.9g %.9g %.9g\n", normal->f[3 * i],
                                    normal->f[3 * i + 1], normal->f[3 * i + 2]));
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    out += "f";
    for (int k = 0; k < 3; ++k) {
      const unsigned long long id = mesh.triangles[3 * t + k] + 1ull;
      int len;
      if (uv && normal)
        len = std::snprintf(buf, sizeof buf, " %llu/%llu/%llu", id, id, id);
      else if (uv)
        len = std::snprintf(buf, sizeof buf, " %llu/%llu", id, id);
      else if (normal)
        len = std::snprintf(buf, sizeof buf, " %llu//%llu", id, id);
      else
        len = std::snprintf(buf, sizeof buf, " %llu", id);
      out.append(buf, len);
    }
    out.push_back('\n');
  }
  write_file_atomically(path, out);
}

} // namespace delone
