// STL, ASCII and binary. STL stores each triangle with its own three corners and a facet
// normal; the reader joins corners with identical coordinates (as every STL reader does, since
// the format has no vertex sharing) and keeps the facet normals as the face attribute NORMAL.
// STL holds no texture coordinates or colours, and none are made up.
#include "polygon_soup.hpp"
#include "text_lines.hpp"

#include <delone_formats/mesh_io.hpp>

#include <bit>
#include <cstdio>
#include <cstring>
#include <unordered_map>

namespace delone {
namespace {

struct Key {
  double x, y, z;
  bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct KeyHash {
  size_t operator()(const Key& k) const {
    uint64_t a, b, c;
    std::memcpy(&a, &k.x, 8), std::memcpy(&b, &k.y, 8), std::memcpy(&c, &k.z, 8);
    return std::hash<uint64_t>()(a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull) * 31 ^ c);
  }
};

class Welder {
public:
  explicit Welder(MeshData& m) : m_(m) {}
  uint32_t add(double x, double y, double z) {
    // -0 and +0 are one coordinate.
    const Key k{x + 0.0, y + 0.0, z + 0.0};
    auto [it, added] = ids_.try_emplace(k, static_cast<uint32_t>(m_.positions.size() / 3));
    if (added) m_.positions.insert(m_.positions.end(), {x, y, z});
    return it->second;
  }

private:
  MeshData& m_;
  std::unordered_map<Key, uint32_t, KeyHash> ids_;
};

float load_float(const char* p) {
  float f;
  std::memcpy(&f, p, 4);
  if constexpr (std::endian::native == std::endian::big) {
    uint32_t u = std::bit_cast<uint32_t>(f);
    u = __builtin_bswap32(u);
    f = std::bit_cast<float>(u);
  }
  return f;
}

} // namespace

MeshData read_stl(const std::string& path, std::vector<std::string>&) {
  const std::string bytes = read_whole_file(path);
  if (bytes.empty()) fail(DELONE_ERROR_BAD_INPUT, "stl '" + path + "' is empty");
  MeshData m;
  Welder weld(m);
  std::vector<float> normals;
  uint32_t declared = 0;
  if (bytes.size() >= 84) std::memcpy(&declared, bytes.data() + 80, 4);
  const bool exact_binary = bytes.size() >= 84 && bytes.size() == 84ull + 50ull * declared;
  // Some binary files also begin with "solid": only text with facets in its first lines is ASCII.
  const bool ascii = !exact_binary && bytes.compare(0, 5, "solid") == 0 &&
                     (bytes.substr(0, 1024).find("facet") != std::string::npos ||
                      bytes.substr(0, 1024).find("endsolid") != std::string::npos);
  if (!ascii) {
    if (bytes.size() < 84)
      fail(DELONE_ERROR_BAD_INPUT, "stl '" + path + "' is neither ASCII STL nor binary STL (" +
                                       std::to_string(bytes.size()) +
                                       " bytes, shorter than a binary header)");
    if (bytes.size() < 84ull + 50ull * declared)
      fail(DELONE_ERROR_BAD_INPUT, "stl '" + path + "' is truncated: its header declares " +
                                       std::to_string(declared) + " triangles (" +
                                       std::to_string(84ull + 50ull * declared) + " bytes), the file has " +
                                       std::to_string(bytes.size()) + " bytes");
    m.triangles.reserve(3ull * declared);
    normals.reserve(3ull * declared);
    for (uint32_t t = 0; t < declared; ++t) {
      const char* f = bytes.data() + 84 + 50ull * t;
      for (int k = 0; k < 3; ++k)
        normals.push_back(load_float(f + 4 * k));
      for (int c = 0; c < 3; ++c) {
        double p[3];
        for (int k = 0; k < 3; ++k) {
          p[k] = load_float(f + 12 + 12 * c + 4 * k);
          if (!std::isfinite(p[k]))
            fail(DELONE_ERROR_BAD_INPUT,
                 "stl '" + path + "': triangle " + std::to_string(t) + " has a non-finite coordinate");
        }
        m.triangles.push_back(weld.add(p[0], p[1], p[2]));
      }
    }
  } else {
    TextLines lines(bytes, 0);
    auto bad = [&](const std::string& what) {
      fail(DELONE_ERROR_BAD_INPUT, "stl '" + path + "' line " + std::to_string(lines.number()) + ": " + what);
    };
    auto numbers = [&](double* out, int n, const char* what) {
      for (int k = 0; k < n; ++k) {
        const std::string_view t = lines.token();
        if (!parse_number(t, out[k])) bad(std::string(what) + ": " + not_a_number(t));
      }
    };
    int corner = 0;
    bool in_facet = false;
    while (lines.next()) {
      const std::string_view key = lines.token();
      if (key == "facet") {
        if (in_facet) bad("a facet begins inside another");
        in_facet = true, corner = 0;
        double n[3] = {0, 0, 0};
        if (lines.token() == "normal") numbers(n, 3, "facet normal");
        normals.insert(normals.end(), {float(n[0]), float(n[1]), float(n[2])});
      } else if (key == "vertex") {
        if (!in_facet) bad("a vertex outside a facet");
        if (corner == 3) bad("a facet with more than 3 vertices");
        double p[3];
        numbers(p, 3, "vertex");
        for (double c : p)
          if (!std::isfinite(c)) bad("a non-finite coordinate");
        m.triangles.push_back(weld.add(p[0], p[1], p[2]));
        ++corner;
      } else if (key == "endfacet") {
        if (!in_facet || corner != 3) bad("a facet ends with " + std::to_string(corner) + " vertices, not 3");
        in_facet = false;
      } else if (key != "solid" && key != "endsolid" && key != "outer" && key != "endloop") {
        bad("unexpected '" + std::string(key) + "'");
      }
    }
    if (in_facet) fail(DELONE_ERROR_BAD_INPUT, "stl '" + path + "' is truncated inside a facet");
  }
  if (m.triangles.empty()) fail(DELONE_ERROR_BAD_INPUT, "stl '" + path + "' has no triangles");
  m.set(float_attribute("NORMAL", DELONE_DOMAIN_FACE, 3, std::move(normals)));
  return m;
}

void write_stl(const MeshData& mesh, const std::string& path, bool ascii) {
  const Attribute* facet = mesh.find("NORMAL", DELONE_DOMAIN_FACE);
  if (!is_float_vector(facet, 3)) facet = nullptr;
  auto normal_of = [&](size_t t, float n[3]) {
    if (facet) {
      for (int k = 0; k < 3; ++k)
        n[k] = facet->f[3 * t + k];
      return;
    }
    const double* a = &mesh.positions[3 * mesh.triangles[3 * t]];
    const double* b = &mesh.positions[3 * mesh.triangles[3 * t + 1]];
    const double* c = &mesh.positions[3 * mesh.triangles[3 * t + 2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
                 v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double x[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double len = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    for (int k = 0; k < 3; ++k)
      n[k] = len > 0 ? static_cast<float>(x[k] / len) : 0.0f;
  };
  std::string out;
  const size_t nt = mesh.triangle_count();
  if (ascii) {
    out = "solid delone\n";
    char buf[256];
    for (size_t t = 0; t < nt; ++t) {
      float n[3];
      normal_of(t, n);
      out.append(
          buf, std::snprintf(buf, sizeof buf, "facet normal %.9g %.9g %.9g\nouter loop\n", n[0], n[1], n[2]));
      for (int c = 0; c < 3; ++c) {
        const double* p = &mesh.positions[3 * mesh.triangles[3 * t + c]];
        out.append(buf, std::snprintf(buf, sizeof buf, "vertex %.9g %.9g %.9g\n", p[0], p[1], p[2]));
      }
      out += "endloop\nendfacet\n";
    }
    out += "endsolid delone\n";
  } else {
    if (nt > 0xFFFFFFFFull)
      fail(DELONE_ERROR_UNSUPPORTED, "'" + path + "': too many triangles for binary STL");
    out.assign(80, '\0');
    std::memcpy(out.data(), "binary STL written by Delone", 28);
    const uint32_t count = static_cast<uint32_t>(nt);
    out.append(reinterpret_cast<const char*>(&count), 4);
    out.reserve(84 + 50 * nt);
    for (size_t t = 0; t < nt; ++t) {
      float rec[12];
      normal_of(t, rec);
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < 3; ++k)
          rec[3 + 3 * c + k] = static_cast<float>(mesh.positions[3 * mesh.triangles[3 * t + c] + k]);
      out.append(reinterpret_cast<const char*>(rec), sizeof rec);
      out.append(2, '\0');
    }
  }
  write_file_atomically(path, out);
}

} // namespace delone
