#include <delone_common/metric_refinement.hpp>

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

namespace delone {

MetricRefinement refine_to_metric(SurfaceMesh& mesh, std::vector<MetricTensor>& metric,
                                  std::vector<uint64_t>& constrained, double max_length, size_t max_vertices,
                                  const ProgressFn& progress) {
  MetricRefinement r;
  std::unordered_set<uint64_t> fixed(constrained.begin(), constrained.end());
  auto length = [&](uint32_t a, uint32_t b) {
    return metric_length(metric[a], metric[b], sub(mesh.vertex(a), mesh.vertex(b)));
  };
  auto euclid2 = [&](uint32_t a, uint32_t b) {
    const Vec3 e = sub(mesh.vertex(a), mesh.vertex(b));
    return dot(e, e);
  };
  for (int pass = 0; pass < 64; ++pass) {
    std::unordered_map<uint64_t, uint32_t> split; // edge -> midpoint (assigned below)
    const size_t nt = mesh.triangle_count();
    for (size_t t = 0; t < nt; ++t)
      for (int j = 0; j < 3; ++j) {
        const uint32_t a = mesh.triangles[3 * t + j], b = mesh.triangles[3 * t + (j + 1) % 3];
        if (length(a, b) > max_length) split.emplace(edge_key(a, b), 0);
      }
    if (split.empty()) break;
    // Closure: a triangle with a split edge splits its longest edge too (terminates: the marks
    // only move to longer edges).
    auto longest_slot = [&](size_t t) {
      int best = 0;
      double bl = -1;
      for (int j = 0; j < 3; ++j) {
        const double l = euclid2(mesh.triangles[3 * t + j], mesh.triangles[3 * t + (j + 1) % 3]);
        if (l > bl) bl = l, best = j;
      }
      return best;
    };
    for (bool changed = true; changed;) {
      changed = false;
      for (size_t t = 0; t < nt; ++t) {
        const uint32_t* v = &mesh.triangles[3 * t];
        if (!split.count(edge_key(v[0], v[1])) && !split.count(edge_key(v[1], v[2])) &&
            !split.count(edge_key(v[2], v[0])))
          continue;
        const int j = longest_slot(t);
        if (split.emplace(edge_key(v[j], v[(j + 1) % 3]), 0).second) changed = true;
      }
    }
    if (mesh.vertex_count() + split.size() > max_vertices) {
      r.limited = true;
      break;
    }
    // Midpoints, in a deterministic order (sorted keys).
    std::vector<uint64_t> keys;
    keys.reserve(split.size());
    for (const auto& [k, v] : split)
      keys.push_back(k);
    std::sort(keys.begin(), keys.end());
    for (uint64_t k : keys) {
      const uint32_t a = uint32_t(k >> 32), b = uint32_t(k & 0xffffffffu);
      const uint32_t m = uint32_t(mesh.vertex_count());
      const Vec3 p = scale(0.5, add(mesh.vertex(a), mesh.vertex(b)));
      mesh.positions.insert(mesh.positions.end(), p.begin(), p.end());
      MetricTensor t;
      for (int c = 0; c < 6; ++c)
        t[size_t(c)] = 0.5 * (metric[a][size_t(c)] + metric[b][size_t(c)]);
      metric.push_back(t);
      split[k] = m;
      if (fixed.erase(k)) {
        fixed.insert(edge_key(a, m));
        fixed.insert(edge_key(m, b));
      }
    }
    r.added_vertices += keys.size();
    std::vector<uint32_t> out;
    out.reserve(mesh.triangles.size() * 2);
    auto mid = [&](uint32_t a, uint32_t b) -> int64_t {
      const auto it = split.find(edge_key(a, b));
      return it == split.end() ? -1 : int64_t(it->second);
    };
    auto emit = [&](uint32_t a, uint32_t b, uint32_t c) { out.insert(out.end(), {a, b, c}); };
    for (size_t t = 0; t < nt; ++t) {
      const uint32_t* v = &mesh.triangles[3 * t];
      const int64_t any = std::max({mid(v[0], v[1]), mid(v[1], v[2]), mid(v[2], v[0])});
      if (any < 0) {
        emit(v[0], v[1], v[2]);
        continue;
      }
      const int j = longest_slot(t);
      const uint32_t v0 = v[j], v1 = v[(j + 1) % 3], v2 = v[(j + 2) % 3];
      const uint32_t m = uint32_t(mid(v0, v1));
      // Halves (v0, m, v2) and (m, v1, v2); each splits again at its marked original edge.
      const int64_t m20 = mid(v2, v0), m12 = mid(v1, v2);
      if (m20 >= 0) {
        emit(v0, m, uint32_t(m20));
        emit(m, v2, uint32_t(m20));
      } else {
        emit(v0, m, v2);
      }
      if (m12 >= 0) {
        emit(m, v1, uint32_t(m12));
        emit(m, uint32_t(m12), v2);
      } else {
        emit(m, v1, v2);
      }
    }
    mesh.triangles.swap(out);
    r.passes = size_t(pass + 1);
    if (progress) progress(std::min(1.0, double(pass + 1) / 8));
  }
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int j = 0; j < 3; ++j)
      r.longest = std::max(r.longest, length(mesh.triangles[3 * t + j], mesh.triangles[3 * t + (j + 1) % 3]));
  constrained.assign(fixed.begin(), fixed.end());
  std::sort(constrained.begin(), constrained.end());
  return r;
}

} // namespace delone
