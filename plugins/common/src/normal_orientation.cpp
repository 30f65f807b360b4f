#include <delone_common/normal_orientation.hpp>

#include <algorithm>
#include <cmath>

namespace delone {
namespace {

double dot3(const double* a, const double* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
bool has_normal(const std::vector<double>& n, size_t i) {
  return n[3 * i] != 0 || n[3 * i + 1] != 0 || n[3 * i + 2] != 0;
}
void flip(std::vector<double>& n, size_t i) {
  for (int k = 0; k < 3; ++k)
    n[3 * i + k] = -n[3 * i + k];
}

} // namespace

namespace {

// The MST's graph: each point's first neighbours (up to 16, the point itself left out) and the
// points that have it among theirs. The forward edges are read from the neighbour rows; only
// the reverse ones are stored (half the memory of a symmetric copy: 300 MB at 5M points).
struct Adjacency {
  const NeighborGraph& graph;
  size_t kk;
  std::vector<uint32_t> start, from; // reverse edges of i: from[start[i] .. start[i + 1]), by source

  // In the order a symmetric table filled by ascending source holds them: reverse edges from
  // smaller sources, the point's own row, then reverse edges from larger sources.
  template <class F> void for_each(uint32_t i, F&& f) const {
    uint32_t e = start[i];
    for (; e < start[i + 1] && from[e] < i; ++e)
      f(from[e]);
    const uint32_t* row = graph.row(i);
    for (size_t j = 1; j < std::min(kk, graph.count(i)); ++j)
      if (row[j] != i) f(row[j]);
    for (; e < start[i + 1]; ++e)
      f(from[e]);
  }
};

Adjacency reverse_adjacency(const NeighborGraph& graph, size_t n) {
  Adjacency a{graph, std::min<size_t>(graph.k, 16), std::vector<uint32_t>(n + 1, 0), {}};
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 1; j < std::min(a.kk, graph.count(i)); ++j)
      if (const uint32_t o = graph.row(i)[j]; o != i) ++a.start[o + 1];
  for (size_t i = 0; i < n; ++i)
    a.start[i + 1] += a.start[i];
  a.from.resize(a.start[n]);
  std::vector<uint32_t> fill(a.start.begin(), a.start.end() - 1);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 1; j < std::min(a.kk, graph.count(i)); ++j)
      if (const uint32_t o = graph.row(i)[j]; o != i) a.from[fill[o]++] = uint32_t(i);
  return a;
}

// Sum of each point's squared neighbour distances (a distance to the measure, squared and
// scaled by k): outliers are far from theirs.
std::vector<double> squared_distance_sums(const NeighborGraph& graph, size_t n) {
  std::vector<double> dtm(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    double sum = 0;
    for (size_t j = 0; j < graph.k; ++j)
      sum += graph.d2[i * graph.k + j];
    dtm[i] = sum;
  }
  return dtm;
}

// Seeds: inliers first (a squared distance sum within four times the median), the highest
// first among them (their normal is turned up).
std::vector<uint32_t> seed_order(const std::vector<double>& xyz, const std::vector<double>& dtm) {
  const size_t n = dtm.size();
  std::vector<double> sorted_dtm = dtm;
  std::nth_element(sorted_dtm.begin(), sorted_dtm.begin() + long(n / 2), sorted_dtm.end());
  const double far = n ? 4.0 * sorted_dtm[n / 2] : 0.0; // squared: twice the RMS distance
  std::vector<uint32_t> order(n);
  for (uint32_t i = 0; i < n; ++i)
    order[i] = i;
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    const bool oa = dtm[a] > far, ob = dtm[b] > far;
    if (oa != ob) return ob; // inliers first
    return xyz[3 * a + 2] > xyz[3 * b + 2];
  });
  return order;
}

// A component that clearly faces its centroid (most of the normals' weight towards it) is
// turned to face away, as a closed surface does.
void face_away_from_centroid(const std::vector<double>& xyz, const std::vector<uint32_t>& members,
                             std::vector<double>& normals) {
  double c[3] = {0, 0, 0};
  for (uint32_t i : members)
    for (int k = 0; k < 3; ++k)
      c[k] += xyz[3 * i + k] / double(members.size());
  double signed_sum = 0, total = 0;
  for (uint32_t i : members) {
    const double d[3] = {xyz[3 * i] - c[0], xyz[3 * i + 1] - c[1], xyz[3 * i + 2] - c[2]};
    const double v = dot3(&normals[3 * i], d);
    signed_sum += v;
    total += std::abs(v);
  }
  if (signed_sum < -0.2 * total)
    for (uint32_t i : members)
      flip(normals, i);
}

OrientationSummary orient(const std::vector<double>& xyz, NeighborGraph& graph, bool release_distances,
                          std::vector<double>& normals, const double* viewpoint, const ProgressFn& progress) {
  const size_t n = xyz.size() / 3;
  OrientationSummary s;
  std::vector<double> dtm = squared_distance_sums(graph, n);
  if (release_distances) graph.d2 = std::vector<float>();
  const Adjacency adjacency = reverse_adjacency(graph, n);
  if (progress) progress(0.2);

  const std::vector<uint32_t> order = seed_order(xyz, dtm);
  std::vector<char> visited(n, 0);
  // Prim's algorithm with the weights 1 - |cos| in [0, 1] quantized into 256 buckets: a
  // bucket queue instead of a binary heap makes the propagation linear in the edges, and
  // edges whose weights round alike are equally good for orientation.
  constexpr int kBuckets = 256;
  std::vector<std::vector<uint64_t>> buckets(kBuckets); // parent << 32 | node
  int lowest = kBuckets;
  size_t queued = 0;
  size_t reached = 0;
  std::vector<uint32_t> members;
  for (uint32_t seed : order) {
    if (visited[seed]) continue;
    if (!has_normal(normals, seed)) {
      visited[seed] = 1;
      ++s.unoriented;
      continue;
    }
    ++s.components;
    const double up[3] = {0, 0, 1};
    double towards[3] = {up[0], up[1], up[2]};
    if (viewpoint)
      for (int k = 0; k < 3; ++k)
        towards[k] = viewpoint[k] - xyz[3 * seed + k];
    if (dot3(&normals[3 * seed], towards) < 0) flip(normals, seed), ++s.flipped;
    visited[seed] = 1;
    size_t size = 1;
    members.push_back(seed);
    auto push_neighbours = [&](uint32_t i) {
      adjacency.for_each(i, [&](uint32_t o) {
        if (visited[o] || !has_normal(normals, o)) return;
        const double w = 1.0 - std::abs(dot3(&normals[3 * i], &normals[3 * o]));
        const int b = std::clamp(int(w * (kBuckets - 1) + 0.5), 0, kBuckets - 1);
        buckets[b].push_back((uint64_t(i) << 32) | o);
        lowest = std::min(lowest, b);
        ++queued;
      });
    };
    push_neighbours(seed);
    while (queued) {
      while (buckets[lowest].empty())
        ++lowest;
      const uint64_t edge = buckets[lowest].back();
      buckets[lowest].pop_back();
      --queued;
      const uint32_t parent = uint32_t(edge >> 32), node = uint32_t(edge & 0xffffffffu);
      if (visited[node]) continue;
      visited[node] = 1;
      ++size;
      members.push_back(node);
      if (dot3(&normals[3 * parent], &normals[3 * node]) < 0) flip(normals, node), ++s.flipped;
      push_neighbours(node);
      if (progress && (++reached & 0xfffff) == 0) progress(0.2 + 0.8 * double(reached) / double(n));
    }
    if (size == 1) ++s.unoriented;
    // The seed's normal decides the sign of the whole component, and under heavy noise it
    // can lie nearly horizontal. When the component clearly faces away from (or towards) its
    // centroid, as a closed surface does, let the majority decide instead.
    if (!viewpoint && size > 16) face_away_from_centroid(xyz, members, normals);
    members.clear();
  }
  for (size_t i = 0; i < n; ++i)
    if (!visited[i]) ++s.unoriented;
  return s;
}

} // namespace

OrientationSummary orient_normals_mst(const std::vector<double>& xyz, const NeighborGraph& graph,
                                      std::vector<double>& normals, const double* viewpoint,
                                      const ProgressFn& progress) {
  // Not released: const_cast only to share the body with the consuming overload.
  return orient(xyz, const_cast<NeighborGraph&>(graph), false, normals, viewpoint, progress);
}

OrientationSummary orient_normals_mst(const std::vector<double>& xyz, NeighborGraph&& graph,
                                      std::vector<double>& normals, const double* viewpoint,
                                      const ProgressFn& progress) {
  return orient(xyz, graph, true, normals, viewpoint, progress);
}

OrientationSummary orient_towards(const std::vector<double>& xyz, std::vector<double>& normals,
                                  const double viewpoint[3]) {
  OrientationSummary s;
  s.components = 1;
  for (size_t i = 0; i < xyz.size() / 3; ++i) {
    if (!has_normal(normals, i)) {
      ++s.unoriented;
      continue;
    }
    const double d[3] = {viewpoint[0] - xyz[3 * i], viewpoint[1] - xyz[3 * i + 1],
                         viewpoint[2] - xyz[3 * i + 2]};
    if (dot3(&normals[3 * i], d) < 0) flip(normals, i), ++s.flipped;
  }
  return s;
}

} // namespace delone
