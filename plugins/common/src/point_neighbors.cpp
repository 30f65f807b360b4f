#include <delone_common/morton_order.hpp>
#include <delone_common/point_neighbors.hpp>

#include <nanoflann.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

namespace delone {
namespace {

struct Cloud {
  const std::vector<double>& xyz;
  size_t kdtree_get_point_count() const { return xyz.size() / 3; }
  double kdtree_get_pt(size_t i, size_t d) const { return xyz[3 * i + d]; }
  template <class Box> bool kdtree_get_bbox(Box&) const { return false; }
};
using Tree3 =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 3, uint32_t>;

} // namespace

struct PointIndex::Tree {
  Cloud cloud;
  Tree3 tree;
  explicit Tree(const std::vector<double>& xyz)
      : cloud{xyz}, tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(12)) {
    tree.buildIndex();
  }
};

PointIndex::PointIndex(const std::vector<double>& xyz) : tree_(std::make_unique<Tree>(xyz)) {}
PointIndex::~PointIndex() = default;
size_t PointIndex::size() const {
  return tree_->cloud.kdtree_get_point_count();
}

size_t PointIndex::knn(const double* q, size_t k, uint32_t* indices, double* squared_distances) const {
  return tree_->tree.knnSearch(q, k, indices, squared_distances);
}

size_t PointIndex::within(const double* q, double radius,
                          std::vector<std::pair<uint32_t, double>>& found) const {
  found.clear();
  nanoflann::SearchParams params;
  params.sorted = false;
  return tree_->tree.radiusSearch(q, radius * radius, found, params); // squared, for L2
}

NeighborGraph knn_graph(const PointIndex& index, const std::vector<double>& xyz, size_t k,
                        const ProgressFn& progress) {
  const size_t n = xyz.size() / 3;
  NeighborGraph g;
  g.k = std::min(k, n);
  g.idx.resize(n * g.k);
  g.d2.resize(n * g.k);
  // Query in Morton (Z-curve) order: consecutive queries then visit the same tree nodes and
  // points, which is several times faster than the input's order for scattered samples.
  const std::vector<uint32_t> order = morton_order(xyz);
  const size_t grain = 4096;
  for (size_t begin = 0; begin < n; begin += 64 * grain) {
    const size_t end = std::min(n, begin + 64 * grain);
    tbb::parallel_for(tbb::blocked_range<size_t>(begin, end, grain),
                      [&](const tbb::blocked_range<size_t>& r) {
                        std::vector<uint32_t> idx(g.k);
                        std::vector<double> d2(g.k);
                        for (size_t o = r.begin(); o != r.end(); ++o) {
                          const size_t i = order[o];
                          const size_t found = index.knn(&xyz[3 * i], g.k, idx.data(), d2.data());
                          for (size_t j = 0; j < g.k; ++j) {
                            // Fewer than k points found only in tiny sets: repeat the last neighbour.
                            const size_t s = std::min(j, found - 1);
                            g.idx[i * g.k + j] = idx[s];
                            g.d2[i * g.k + j] = static_cast<float>(d2[s]);
                          }
                        }
                      });
    if (progress) progress(double(end) / double(n));
  }
  return g;
}

void limit_to_radius(NeighborGraph& graph, double radius, size_t min_count) {
  const size_t n = graph.k ? graph.idx.size() / graph.k : 0;
  graph.counts.assign(n, uint32_t(graph.k));
  const float r2 = float(radius * radius);
  for (size_t i = 0; i < n; ++i) {
    size_t c = 0;
    while (c < graph.k && graph.d2[i * graph.k + c] <= r2)
      ++c;
    graph.counts[i] = uint32_t(std::min(graph.k, std::max(c, min_count)));
  }
}

} // namespace delone
