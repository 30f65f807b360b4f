// Nearest neighbours of 3D points (a nanoflann kd-tree) and the k-nearest-neighbour graph
// that normal estimation, orientation and later samplings are built on.
#pragma once

#include <delone_common/progress.hpp>

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace delone {

class PointIndex {
public:
  explicit PointIndex(const std::vector<double>& xyz); // 3 doubles per point, kept by reference
  ~PointIndex();
  PointIndex(const PointIndex&) = delete;
  PointIndex& operator=(const PointIndex&) = delete;

  size_t size() const;
  // The k nearest points to q (q itself first when it is a point of the set), nearest first.
  size_t knn(const double* q, size_t k, uint32_t* indices, double* squared_distances) const;
  // The points closer than `radius` to q, in no order: (index, squared
  // distance) pairs; returns their count.
  size_t within(const double* q, double radius, std::vector<std::pair<uint32_t, double>>& found) const;

private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

// For every point, its k nearest neighbours including itself (row i: idx[i*k .. i*k+k)).
struct NeighborGraph {
  size_t k = 0;
  std::vector<uint32_t> idx;
  std::vector<float> d2;        // squared distances, same layout
  std::vector<uint32_t> counts; // when limited by a radius: valid neighbours of each row
  const uint32_t* row(size_t i) const { return idx.data() + i * k; }
  size_t count(size_t i) const { return counts.empty() ? k : counts[i]; }
};

// Keeps, in each row, only the neighbours within `radius` (at least `min_count`, so a
// sparse region still gets a neighbourhood to fit).
void limit_to_radius(NeighborGraph& graph, double radius, size_t min_count);

NeighborGraph knn_graph(const PointIndex& index, const std::vector<double>& xyz, size_t k,
                        const ProgressFn& progress = {});

} // namespace delone
