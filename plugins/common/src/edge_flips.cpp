#include <delone_common/edge_flips.hpp>
#include <delone_common/triangle_quality.hpp>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace delone {
namespace {

uint64_t key(uint32_t a, uint32_t b) {
  return a < b ? (uint64_t(a) << 32 | b) : (uint64_t(b) << 32 | a);
}

Vec3 unit_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = cross(sub(b, a), sub(c, a));
  const double l = norm(n);
  // Below a hundredth of the squared edge scale (an angle under about a degree) the triangle
  // is flat for the flips: its normal means nothing.
  const double scale2 = dot(sub(b, a), sub(b, a)) + dot(sub(c, a), sub(c, a));
  return l > 1e-2 * scale2 ? scale(1 / l, n) : Vec3{0, 0, 0};
}

} // namespace

size_t improve_by_flips(SurfaceMesh& mesh, const std::vector<uint8_t>& keep, const FlipOptions& o) {
  const double cos_limit = std::cos(o.max_normal_angle * M_PI / 180);
  size_t flips = 0;
  std::unordered_map<uint64_t, std::array<uint32_t, 2>> edge_faces; // two triangles per edge
  auto rebuild = [&] {
    edge_faces.clear();
    edge_faces.reserve(mesh.triangles.size());
    for (uint32_t t = 0; t < mesh.triangle_count(); ++t)
      for (int j = 0; j < 3; ++j) {
        auto [it, fresh] =
            edge_faces.try_emplace(key(mesh.triangles[3 * t + j], mesh.triangles[3 * t + (j + 1) % 3]),
                                   std::array<uint32_t, 2>{t, 0xffffffffu});
        if (!fresh) it->second[1] = t;
      }
  };
  rebuild();
  for (size_t pass = 0; pass < o.max_passes; ++pass) {
    size_t pass_flips = 0;
    std::vector<uint64_t> keys;
    keys.reserve(edge_faces.size());
    for (const auto& [k, f] : edge_faces)
      keys.push_back(k);
    std::sort(keys.begin(), keys.end()); // deterministic order
    for (uint64_t k : keys) {
      const auto it = edge_faces.find(k);
      if (it == edge_faces.end()) continue;
      const uint32_t t0 = it->second[0], t1 = it->second[1];
      if (t1 == 0xffffffffu) continue;
      const uint32_t a = uint32_t(k >> 32), b = uint32_t(k & 0xffffffffu);
      if (!keep.empty() && keep[a] && keep[b]) continue;
      // Orient: t0 = (a, b, c) and t1 = (b, a, d) in their windings.
      auto apex = [&](uint32_t t, uint32_t x, uint32_t y, bool& forward) {
        const uint32_t* v = &mesh.triangles[3 * t];
        for (int j = 0; j < 3; ++j) {
          if (v[j] == x && v[(j + 1) % 3] == y) return forward = true, v[(j + 2) % 3];
          if (v[j] == y && v[(j + 1) % 3] == x) return forward = false, v[(j + 2) % 3];
        }
        return forward = false, 0xffffffffu;
      };
      bool f0 = false, f1 = false;
      const uint32_t c = apex(t0, a, b, f0), d = apex(t1, a, b, f1);
      if (c == 0xffffffffu || d == 0xffffffffu || c == d || f0 == f1) continue;
      const uint32_t p = f0 ? a : b, q = f0 ? b : a; // t0 = (p, q, c), t1 = (q, p, d)
      if (edge_faces.count(key(c, d))) continue;     // the flipped edge exists already
      const Vec3 P = mesh.vertex(p), Q = mesh.vertex(q), C = mesh.vertex(c), D = mesh.vertex(d);
      Vec3 n0 = unit_normal(P, Q, C), n1 = unit_normal(Q, P, D);
      const Vec3 m0 = unit_normal(P, D, C), m1 = unit_normal(Q, C, D); // after: (p, d, c), (q, c, d)
      // A flat (zero-area) triangle has no normal: its neighbour's stands in, so it can be
      // flipped away.
      if (norm(n0) == 0) n0 = n1;
      if (norm(n1) == 0) n1 = n0;
      if (dot(n0, n1) < cos_limit || dot(m0, m1) < cos_limit) continue;
      if (dot(m0, n0) < cos_limit || dot(m1, n1) < cos_limit || dot(m0, n1) < cos_limit ||
          dot(m1, n0) < cos_limit)
        continue;
      const double before = std::min(smallest_angle(P, Q, C), smallest_angle(Q, P, D));
      const double after = std::min(smallest_angle(P, D, C), smallest_angle(Q, C, D));
      if (after <= before + 1e-9) continue;
      uint32_t* v0 = &mesh.triangles[3 * t0];
      uint32_t* v1 = &mesh.triangles[3 * t1];
      v0[0] = p, v0[1] = d, v0[2] = c;
      v1[0] = q, v1[1] = c, v1[2] = d;
      edge_faces.erase(it);
      // Edge (q, c) moves from t0 to t1, edge (p, d) from t1 to t0.
      auto replace = [&](uint32_t x, uint32_t y, uint32_t from, uint32_t to) {
        auto& f = edge_faces[key(x, y)];
        for (auto& t : f)
          if (t == from) t = to;
      };
      replace(q, c, t0, t1);
      replace(p, d, t1, t0);
      edge_faces[key(c, d)] = {t0, t1};
      ++pass_flips;
    }
    flips += pass_flips;
    if (pass_flips == 0) break;
  }
  return flips;
}

} // namespace delone
