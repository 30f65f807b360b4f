// The surface oracle: an Embree 3 scene over a triangle mesh answering first hits along
// segments and rays, closest points and inside/outside. Embree traverses in float; every
// answer is then recomputed in double on the triangle Embree found.
#pragma once

#include <delone/plugin.h>
#include <delone_formats/mesh_data.hpp>

#include <embree3/rtcore.h>

#include <memory>
#include <mutex>

namespace delone {

class SurfaceOracle {
public:
  SurfaceOracle(RTCDevice device, const MeshData& mesh);
  ~SurfaceOracle();
  SurfaceOracle(const SurfaceOracle&) = delete;
  SurfaceOracle& operator=(const SurfaceOracle&) = delete;

  // All batched calls run in parallel (TBB) and are safe to call from several threads.
  void segments(const double* segments, size_t n, delone_hit* hits) const;
  void rays(const double* rays, size_t n, double t_max, delone_hit* hits) const;
  void closest(const double* points, size_t n, delone_closest* out) const;
  void inside(const double* points, size_t n, uint8_t* inside) const;

  delone_hit first_hit(const double origin[3], const double direction[3], double t_min, double t_max) const;
  // hint: a triangle near p (the previous point's), or UINT32_MAX.
  delone_closest closest_point(const double p[3], uint32_t hint = UINT32_MAX) const;
  bool is_inside(const double p[3]) const;
  double diagonal() const { return diagonal_; }

private:
  RTCDevice device_;
  RTCScene scene_ = nullptr;
  std::vector<double> positions_;
  std::vector<uint32_t> triangles_;
  double diagonal_ = 0;
  double float_pad_ = 0; // above float rounding at this mesh's coordinates
  // A kd-tree over the surface's vertices: the nearest one bounds the closest-point distance
  // from above, so Embree's point query starts with a tight radius instead of infinity.
  struct VertexIndex;
  const VertexIndex& vertex_index() const;
  mutable std::once_flag vertex_index_once_;
  mutable std::unique_ptr<VertexIndex> vertex_index_;
};

} // namespace delone
