// Point sets sampled from a surface with their true normals, Gaussian noise and outliers:
// the inputs of the normal estimation tests and benchmarks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace delone::test {

struct PointSample {
  std::vector<double> xyz;
  std::vector<float> normals; // true normals; (0, 0, 0) for outliers, which have none
};

// `count` points uniform by area on the triangles, each moved by isotropic Gaussian noise of
// standard deviation noise x (bounding-box diagonal); then a fraction `outliers` of them
// replaced by points uniform in the bounding box. True normals: the vertex normals
// interpolated (when given, e.g. exact normals of an analytic shape), else the face normal.
PointSample sample_points(const std::vector<double>& positions, const std::vector<uint32_t>& triangles,
                          const std::vector<float>& vertex_normals, size_t count, double noise,
                          double outliers, uint64_t seed);

} // namespace delone::test
