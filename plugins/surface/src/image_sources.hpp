// The readers behind image_implicit: a dense grid (NRRD, through teem) and OpenVDB's sparse
// grids, each as an interpolated scalar function in world coordinates.
#pragma once

#include "domains.hpp"

#include <vector>

namespace delone::surface {

// Samples on a regular grid, x fastest, placed in the world by world = origin + axes * index.
struct DenseImage {
  size_t size[3] = {0, 0, 0};
  std::vector<float> values;
  Vec3 origin{0, 0, 0};
  Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}; // one voxel step along each index axis
};

DenseImage read_nrrd(const std::string& path);

// value(p) trilinear in the voxel around p (paper 000, Figure 7.9), NaN outside the grid;
// `bounds` receives a ball containing the grid.
std::function<double(const Vec3&)> trilinear(std::shared_ptr<const DenseImage> image, Vec3& centre,
                                             double& radius);

// An OpenVDB float grid (the named one, or the first), sampled trilinearly; whether it is a
// level set; a ball containing its active voxels.
struct VdbImage {
  std::function<double(const Vec3&)> value;
  bool level_set = false;
  Vec3 centre{0, 0, 0};
  double radius = 0;
  std::string grid;
};
VdbImage read_vdb(const std::string& path, const std::string& grid);

} // namespace delone::surface
