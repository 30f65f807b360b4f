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

OrientationSummary orient_normals_mst(const std::vector<double>& xyz, const NeighborGraph& graph,
                                      std::vector<double>& normals, const double* viewpoint,
                                      const ProgressFn& progress) {
  const size_t n = xyz.size() / 3;
  OrientationSummary s;
  // Hoppe's Riemannian graph needs only the nearest few neighbours; more edges cost time
  // and add long jumps across thin parts.
  const size_t kk = std::min<size_t>(graph.k, 16);
  // Undirected adjacency: the k-NN relation is not symmetric, and a point that is only in
  // others' lists must still be reached.
  std::vector<uint32_t> degree(n + 1, 0);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 1; j < std::min(kk, graph.count(i)); ++j) {
      const uint32_t o = graph.row(i)[j];
      if (o == i) continue;
      ++degree[i + 1];
      ++degree[o + 1];
    }
  for (size_t i = 0; i < n; ++i)
    degree[i + 1] += degree[i];
  std::vector<uint32_t> adj(degree[n]);
  {
    std::vector<uint32_t> fill(degree.begin(), degree.end() - 1);
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 1; j < std::min(kk, graph.count(i)); ++j) {
        const uint32_t o = graph.row(i)[j];
        if (o == i) continue;
        adj[fill[i]++] = o;
        adj[fill[o]++] = uint32_t(i);
      }
  }
  if (progress) progress(0.2);

  // Seeds: components in order of their highest point, found by scanning points by z. An
  // outlier above the surface must not be the seed (its normal is noise and would flip the
  // whole component), so points far from the measure (more than twice the median distance
  // to their neighbours) are tried as seeds only after every other point.
  std::vector<double> dtm(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    double sum = 0;
    for (size_t j = 0; j < graph.k; ++j)
      sum += graph.d2[i * graph.k + j];
    dtm[i] = sum;
  }
  std::vector<double> sorted_dtm = dtm;
  std::nth_element(sorted_dtm.begin(), sorted_dtm.begin() + n / 2, sorted_dtm.end());
  const double far = n ? 4.0 * sorted_dtm[n / 2] : 0.0; // squared: twice the RMS distance
  std::vector<uint32_t> order(n);
  for (uint32_t i = 0; i < n; ++i)
    order[i] = i;
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    const bool oa = dtm[a] > far, ob = dtm[b] > far;
    if (oa != ob) return ob; // inliers first
    return xyz[3 * a + 2] > xyz[3 * b + 2];
  });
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
      for (uint32_t e = degree[i]; e < degree[i + 1]; ++e) {
        const uint32_t o = adj[e];
        if (visited[o] || !has_normal(normals, o)) continue;
        const double w = 1.0 - std::abs(dot3(&normals[3 * i], &normals[3 * o]));
        const int b = std::clamp(int(w * (kBuckets - 1) + 0.5), 0, kBuckets - 1);
        buckets[b].push_back((uint64_t(i) << 32) | o);
        lowest = std::min(lowest, b);
        ++queued;
      }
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
    if (!viewpoint && size > 16) {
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
    members.clear();
  }
  for (size_t i = 0; i < n; ++i)
    if (!visited[i]) ++s.unoriented;
  return s;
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
