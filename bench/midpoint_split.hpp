// Each triangle into four by its edge midpoints, `levels` times: large inputs for benchmarks
// from the real meshes of libcgal-demo (the surface is unchanged, only finer).
#pragma once

#include <delone/delone.hpp>

#include <map>

namespace delone::bench {

inline delone::Mesh subdivide(const delone::Mesh& in, int levels) {
  std::vector<double> p = in.positions();
  std::vector<uint32_t> t = in.triangles();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const uint32_t i = uint32_t(p.size() / 3);
      for (int k = 0; k < 3; ++k)
        p.push_back(0.5 * (p[3 * a + k] + p[3 * b + k]));
      mid.emplace(key, i);
      return i;
    };
    std::vector<uint32_t> s;
    s.reserve(t.size() * 4);
    for (size_t f = 0; f < t.size(); f += 3) {
      const uint32_t a = t[f], b = t[f + 1], c = t[f + 2];
      const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      s.insert(s.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
    }
    t.swap(s);
  }
  delone::Mesh m;
  m.set_positions(p);
  m.set_triangles(t);
  return m;
}

} // namespace delone::bench
