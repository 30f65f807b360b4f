#include <delone_common/feature_curves.hpp>
#include <delone_common/metric_refinement.hpp>

#include <algorithm>

namespace delone {

double FeatureCurve::length() const {
  return cumulative.empty() ? 0.0 : cumulative.back();
}

Vec3 FeatureCurve::at(double s) const {
  if (points.size() < 2) return points.empty() ? Vec3{0, 0, 0} : points.front();
  // The ends exactly: the cumulative sums need not add up to the last point to the bit, and a
  // corner computed a rounding away from itself is a second vertex beside it.
  if (!(s > 0)) return points.front();
  if (s >= length()) return points.back();
  const size_t k =
      std::min<size_t>(size_t(std::upper_bound(cumulative.begin(), cumulative.end(), s) - cumulative.begin()),
                       points.size() - 1);
  const size_t i = k == 0 ? 0 : k - 1;
  const double span = cumulative[i + 1] - cumulative[i];
  const double t = span > 0 ? (s - cumulative[i]) / span : 0.0;
  // At a polyline vertex (to rounding), the vertex itself, for the same reason as the ends.
  if (t < 1e-12) return points[i];
  if (t > 1 - 1e-12) return points[i + 1];
  return add(points[i], scale(t, sub(points[i + 1], points[i])));
}

FeatureCurve feature_curve(std::vector<Vec3> points) {
  FeatureCurve c;
  c.points = std::move(points);
  c.closed = c.points.size() > 2 && c.points.front() == c.points.back();
  c.cumulative.assign(c.points.empty() ? 0 : 1, 0.0);
  for (size_t i = 1; i < c.points.size(); ++i)
    c.cumulative.push_back(c.cumulative.back() + norm(sub(c.points[i], c.points[i - 1])));
  return c;
}

std::vector<double> FeatureCurve::samples(double spacing, double deviation) const {
  const double L = length();
  const size_t n = std::max<size_t>(closed ? 3 : 1, size_t(std::ceil(L / spacing)));
  std::vector<double> out;
  // The largest distance of the polyline's points strictly inside (s0, s1) from the chord.
  auto bend = [&](double s0, double s1) {
    const Vec3 a = at(s0), b = at(s1), d = sub(b, a);
    const double dd = dot(d, d);
    double worst = 0;
    const size_t lo = size_t(std::upper_bound(cumulative.begin(), cumulative.end(), s0) - cumulative.begin());
    for (size_t i = lo; i < points.size() && cumulative[i] < s1; ++i) {
      const Vec3 w = sub(points[i], a);
      const double t = dd > 0 ? std::clamp(dot(w, d) / dd, 0.0, 1.0) : 0.0;
      worst = std::max(worst, norm(sub(w, scale(t, d))));
    }
    return worst;
  };
  std::vector<std::pair<double, double>> stack;
  for (size_t i = n; i-- > 0;)
    stack.emplace_back(L * double(i) / double(n), L * double(i + 1) / double(n));
  while (!stack.empty()) {
    const auto [s0, s1] = stack.back();
    stack.pop_back();
    if (bend(s0, s1) > deviation && s1 - s0 > 1e-6 * spacing) {
      stack.emplace_back(0.5 * (s0 + s1), s1);
      stack.emplace_back(s0, 0.5 * (s0 + s1));
      continue;
    }
    out.push_back(s0);
  }
  if (!closed) out.push_back(L);
  return out;
}

std::vector<FeatureCurve> feature_curves(const SurfaceMesh& mesh, const FeatureEdges& features) {
  // Adjacency of the feature edges, per vertex (sorted pairs: vertex, other end).
  std::vector<std::pair<uint32_t, uint32_t>> adj;
  adj.reserve(2 * features.edges.size());
  for (uint64_t e : features.edges) {
    const uint32_t a = uint32_t(e >> 32), b = uint32_t(e & 0xffffffffu);
    adj.emplace_back(a, b);
    adj.emplace_back(b, a);
  }
  std::sort(adj.begin(), adj.end());
  auto neighbours = [&](uint32_t v) {
    const auto lo = std::lower_bound(adj.begin(), adj.end(), std::make_pair(v, 0u));
    auto hi = lo;
    while (hi != adj.end() && hi->first == v)
      ++hi;
    return std::make_pair(lo, hi);
  };
  auto is_corner = [&](uint32_t v) {
    return std::binary_search(features.corners.begin(), features.corners.end(), v);
  };
  std::vector<char> walked(features.edges.size(), 0);
  auto edge_index = [&](uint32_t a, uint32_t b) {
    return size_t(std::lower_bound(features.edges.begin(), features.edges.end(), edge_key(a, b)) -
                  features.edges.begin());
  };
  std::vector<FeatureCurve> curves;
  // Walks from v along the unwalked edge to w until a corner or back at the start.
  auto walk = [&](uint32_t v, uint32_t w) {
    std::vector<uint32_t> chain = {v};
    uint32_t prev = v, cur = w;
    walked[edge_index(v, w)] = 1;
    while (true) {
      chain.push_back(cur);
      if (cur == v || is_corner(cur)) break;
      const auto [lo, hi] = neighbours(cur);
      uint32_t next = UINT32_MAX;
      for (auto it = lo; it != hi; ++it)
        if (it->second != prev && !walked[edge_index(cur, it->second)]) {
          next = it->second;
          break;
        }
      if (next == UINT32_MAX) break;
      walked[edge_index(cur, next)] = 1;
      prev = cur;
      cur = next;
    }
    std::vector<Vec3> points;
    for (uint32_t u : chain)
      points.push_back(mesh.vertex(u));
    curves.push_back(feature_curve(std::move(points)));
  };
  // From corners first, then what is left (closed loops), in vertex order (deterministic).
  for (uint32_t v : features.corners) {
    const auto [lo, hi] = neighbours(v);
    for (auto it = lo; it != hi; ++it)
      if (!walked[edge_index(v, it->second)]) walk(v, it->second);
  }
  for (size_t i = 0; i < features.edges.size(); ++i)
    if (!walked[i]) walk(uint32_t(features.edges[i] >> 32), uint32_t(features.edges[i] & 0xffffffffu));
  return curves;
}

} // namespace delone
