#include "surface_oracle.hpp"

#include <delone_formats/error.hpp>
#include <delone_geometry/closest_point.hpp>

#include <nanoflann.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace delone {
namespace {

struct ClosestQuery {
  const double* positions;
  const uint32_t* triangles;
  Vec3 p;
  double pad; // SurfaceOracle::float_pad_
  double best2 = std::numeric_limits<double>::infinity();
  Vec3 point{0, 0, 0};
  uint32_t triangle = UINT32_MAX;
};

bool closest_callback(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<ClosestQuery*>(args->userPtr);
  const uint32_t* t = q->triangles + 3 * size_t(args->primID);
  auto vtx = [&](uint32_t i) {
    const double* v = q->positions + 3 * size_t(i);
    return Vec3{v[0], v[1], v[2]};
  };
  const Vec3 a = vtx(t[0]), b = vtx(t[1]), cc = vtx(t[2]);
  // Cheap lower bound first: the distance to the triangle's bounding box.
  double box2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double lo = std::min({a[k], b[k], cc[k]}), hi = std::max({a[k], b[k], cc[k]}), x = q->p[k];
    const double d = x < lo ? lo - x : (x > hi ? x - hi : 0.0);
    box2 += d * d;
  }
  if (box2 >= q->best2) return false;
  const Vec3 c = closest_point_on_triangle(q->p, a, b, cc);
  const Vec3 d = sub(c, q->p);
  const double d2 = dot(d, d);
  if (d2 < q->best2) {
    q->best2 = d2;
    q->point = c;
    q->triangle = args->primID;
    // Embree prunes in float: keep the radius a little larger than the exact distance.
    args->query->radius = static_cast<float>(std::sqrt(d2) * (1 + 1e-5) + q->pad);
    return true;
  }
  return false;
}

struct VertexCloud {
  std::vector<double> points; // the vertices that some triangle uses
  size_t kdtree_get_point_count() const { return points.size() / 3; }
  double kdtree_get_pt(size_t i, size_t d) const { return points[3 * i + d]; }
  template <class Box> bool kdtree_get_bbox(Box&) const { return false; }
};
using VertexTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, VertexCloud>,
                                                       VertexCloud, 3, uint32_t>;

} // namespace

struct SurfaceOracle::VertexIndex {
  VertexCloud cloud;
  std::unique_ptr<VertexTree> tree;
};

SurfaceOracle::SurfaceOracle(RTCDevice device, const MeshData& mesh)
    : device_(device), positions_(mesh.positions), triangles_(mesh.triangles) {
  if (mesh.triangles.empty())
    fail(DELONE_ERROR_INVALID_ARGUMENT, "the surface oracle needs a triangle mesh, got a point set");
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t i = 0; i < positions_.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], positions_[i]);
    hi[i % 3] = std::max(hi[i % 3], positions_[i]);
  }
  diagonal_ = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                        (hi[2] - lo[2]) * (hi[2] - lo[2]));
  // Embree prunes by float distances: a search radius must exceed the exact one by more than
  // float rounding at these coordinates (a relative pad alone fails for points near the
  // surface far from the origin: a point 1e-3 off a unit sphere's vertex found no triangle).
  const double extent = std::max(
      {std::abs(lo[0]), std::abs(lo[1]), std::abs(lo[2]), std::abs(hi[0]), std::abs(hi[1]), std::abs(hi[2])});
  float_pad_ = 1e-6 * (diagonal_ + extent);
  rtcRetainDevice(device_);
  scene_ = rtcNewScene(device_);
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh.vertex_count()));
  auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(uint32_t), mesh.triangle_count()));
  if (!v || !idx) {
    rtcReleaseGeometry(geom);
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
    fail(DELONE_ERROR_OUT_OF_MEMORY, "Embree could not allocate the oracle's buffers");
  }
  for (size_t i = 0; i < positions_.size(); ++i)
    v[i] = static_cast<float>(positions_[i]);
  std::copy(triangles_.begin(), triangles_.end(), idx);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene_, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene_);
}

// Built on the first closest-point query: ray queries (most users) never need it.
const SurfaceOracle::VertexIndex& SurfaceOracle::vertex_index() const {
  std::call_once(vertex_index_once_, [&] {
    vertex_index_ = std::make_unique<VertexIndex>();
    std::vector<char> used(positions_.size() / 3, 0);
    for (uint32_t v : triangles_)
      used[v] = 1;
    for (size_t i = 0; i < used.size(); ++i)
      if (used[i])
        vertex_index_->cloud.points.insert(vertex_index_->cloud.points.end(), &positions_[3 * i],
                                           &positions_[3 * i] + 3);
    vertex_index_->tree =
        std::make_unique<VertexTree>(3, vertex_index_->cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    vertex_index_->tree->buildIndex();
  });
  return *vertex_index_;
}

SurfaceOracle::~SurfaceOracle() {
  rtcReleaseScene(scene_);
  rtcReleaseDevice(device_);
}

delone_hit SurfaceOracle::first_hit(const double o[3], const double d[3], double t_min, double t_max) const {
  delone_hit miss{};
  miss.triangle = UINT32_MAX;
  miss.t = INFINITY;
  // Embree asserts on invalid rays (and aborts the process): non-finite values, also those
  // that only overflow in float, never reach it.
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(float(o[k])) || !std::isfinite(float(d[k]))) return miss;
  if (!(d[0] != 0 || d[1] != 0 || d[2] != 0) || std::isnan(t_min) || std::isnan(t_max) || !(t_min <= t_max) ||
      t_min < 0)
    return miss;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = float(o[0]), rh.ray.org_y = float(o[1]), rh.ray.org_z = float(o[2]);
  rh.ray.dir_x = float(d[0]), rh.ray.dir_y = float(d[1]), rh.ray.dir_z = float(d[2]);
  rh.ray.tnear = float(t_min);
  rh.ray.tfar = float(t_max);
  rh.ray.time = 0, rh.ray.mask = UINT32_MAX, rh.ray.id = 0, rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &ctx, &rh);
  delone_hit hit{};
  hit.triangle = UINT32_MAX;
  hit.t = INFINITY;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return hit;
  // Refine in double: intersect the line with the plane of the triangle Embree found.
  const uint32_t* t = &triangles_[3 * size_t(rh.hit.primID)];
  auto vtx = [&](uint32_t i) {
    return Vec3{positions_[3 * i], positions_[3 * i + 1], positions_[3 * i + 2]};
  };
  const Vec3 a = vtx(t[0]), b = vtx(t[1]), c = vtx(t[2]);
  const Vec3 n = cross(sub(b, a), sub(c, a));
  const Vec3 org{o[0], o[1], o[2]}, dir{d[0], d[1], d[2]};
  const double denom = dot(n, dir);
  double tt = rh.ray.tfar;
  if (std::abs(denom) > 1e-300) {
    // For a grazing ray the plane intersection is ill-conditioned and can land far from the
    // hit; keep Embree's parameter then, so the point stays on the surface.
    // The tolerance is a distance: Embree's float hit is within a few float steps of the
    // coordinates, whatever the segment's length (a short segment's parameter errs more).
    const double exact = dot(n, sub(a, org)) / denom;
    const double length = std::sqrt(dot(dir, dir));
    const double tolerance =
        std::max(1e-4 * length * std::max(1.0, std::abs(double(rh.ray.tfar))), 10 * float_pad_);
    if (std::isfinite(exact) && std::abs(exact - rh.ray.tfar) * length <= tolerance)
      tt = std::clamp(exact, t_min, t_max);
  }
  hit.t = tt;
  const Vec3 p = add(org, scale(tt, dir));
  hit.point[0] = p[0], hit.point[1] = p[1], hit.point[2] = p[2];
  hit.triangle = rh.hit.primID;
  return hit;
}

delone_closest SurfaceOracle::closest_point(const double p[3], uint32_t hint) const {
  RTCPointQuery query;
  query.x = float(p[0]), query.y = float(p[1]), query.z = float(p[2]);
  double bound2 = 0;
  if (hint < triangles_.size() / 3) {
    // The last query's triangle, for a batch of nearby points (samples of one surface in
    // order): a point of the surface, so its distance bounds the answer, and near the next
    // point far more tightly than the nearest vertex (a third of the report's Hausdorff time
    // went to the vertex search and to the triangles its looser radius let in).
    const uint32_t* t = &triangles_[3 * size_t(hint)];
    auto vtx = [&](uint32_t i) {
      return Vec3{positions_[3 * size_t(i)], positions_[3 * size_t(i) + 1], positions_[3 * size_t(i) + 2]};
    };
    const Vec3 x{p[0], p[1], p[2]};
    const Vec3 d = sub(closest_point_on_triangle(x, vtx(t[0]), vtx(t[1]), vtx(t[2])), x);
    bound2 = dot(d, d);
  } else {
    uint32_t nearest = 0;
    vertex_index().tree->knnSearch(p, 1, &nearest, &bound2);
  }
  // A point of the surface: its distance bounds the answer (padded for float).
  query.radius = static_cast<float>(std::sqrt(bound2) * (1 + 1e-5) + float_pad_);
  query.time = 0;
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  ClosestQuery q{positions_.data(), triangles_.data(), Vec3{p[0], p[1], p[2]}, float_pad_};
  rtcPointQuery(scene_, &query, &ctx, closest_callback, &q);
  delone_closest out{};
  out.point[0] = q.point[0], out.point[1] = q.point[1], out.point[2] = q.point[2];
  out.distance = std::sqrt(q.best2);
  out.triangle = q.triangle;
  return out;
}

bool SurfaceOracle::is_inside(const double p[3]) const {
  // The winding number along three generic directions (each crossing counts +1 or -1 by the
  // side of the triangle it enters from); the majority decides, so a ray that grazes an edge
  // or a vertex (and double-counts) is outvoted. Non-zero is inside: for a closed mesh that
  // does not intersect itself this is the parity of crossings, and where the input's parts
  // overlap (an animal's leg pushed into its body, a CAD assembly's touching parts) it is the
  // union they bound, not the parity's alternating layers.
  // One ray settles it unless it passed near an edge or a vertex of a triangle it crossed, or
  // met one at a grazing angle: then all three vote (two thirds of the rays saved).
  static const double dirs[3][3] = {{0.5773502691896258, 0.5773502691896258, 0.5773502691896258},
                                    {-0.26726124191242440, 0.5345224838248488, 0.8017837257372732},
                                    {0.8164965809277260, -0.4082482904638630, 0.4082482904638630}};
  const double step = 1e-7 * diagonal_;
  auto vtx = [&](uint32_t i) {
    return Vec3{positions_[3 * i], positions_[3 * i + 1], positions_[3 * i + 2]};
  };
  auto vote = [&](const double* d, bool& doubtful) {
    int winding = 0;
    double t = 0;
    const Vec3 dir{d[0], d[1], d[2]};
    uint32_t last = UINT32_MAX;
    for (int guard = 0; guard < 100000; ++guard) {
      const delone_hit h = first_hit(p, d, t, INFINITY);
      if (h.triangle == UINT32_MAX) break;
      if (h.triangle == last) { // the same plane again (t refined below Embree's float hit)
        t = h.t + 16 * step;
        doubtful = true;
        continue;
      }
      last = h.triangle;
      const uint32_t* tri = &triangles_[3 * size_t(h.triangle)];
      const Vec3 a = vtx(tri[0]), b = vtx(tri[1]), c = vtx(tri[2]);
      const Vec3 n = cross(sub(b, a), sub(c, a));
      const double area = std::sqrt(dot(n, n));
      const double facing = dot(n, dir);
      winding += facing > 0 ? 1 : -1;
      // Barycentric coordinates of the hit (in double), the smallest one near 0: near an edge.
      const Vec3 q{h.point[0], h.point[1], h.point[2]};
      const double wa = dot(cross(sub(b, q), sub(c, q)), n), wb = dot(cross(sub(c, q), sub(a, q)), n),
                   wc = dot(cross(sub(a, q), sub(b, q)), n);
      if (!(area > 0) || std::min({wa, wb, wc}) < 1e-6 * area * area || std::abs(facing) < 1e-3 * area)
        doubtful = true;
      t = h.t + step;
    }
    return winding != 0 ? 1 : 0;
  };
  bool doubtful = false;
  const int first = vote(dirs[0], doubtful);
  if (!doubtful) return first != 0;
  return first + vote(dirs[1], doubtful) + vote(dirs[2], doubtful) >= 2;
}

// Small batches run on the calling thread: a task launch costs more than a few queries.
constexpr size_t kParallelBatch = 64;

void SurfaceOracle::segments(const double* s, size_t n, delone_hit* hits) const {
  if (n < kParallelBatch) {
    for (size_t i = 0; i < n; ++i) {
      const double* a = s + 6 * i;
      const double d[3] = {a[3] - a[0], a[4] - a[1], a[5] - a[2]};
      hits[i] = first_hit(a, d, 0.0, 1.0);
    }
    return;
  }
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) {
      const double* a = s + 6 * i;
      const double d[3] = {a[3] - a[0], a[4] - a[1], a[5] - a[2]};
      hits[i] = first_hit(a, d, 0.0, 1.0);
    }
  });
}

void SurfaceOracle::rays(const double* rays, size_t n, double t_max, delone_hit* hits) const {
  if (n < kParallelBatch) {
    for (size_t i = 0; i < n; ++i)
      hits[i] = first_hit(rays + 6 * i, rays + 6 * i + 3, 0.0, t_max);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i)
      hits[i] = first_hit(rays + 6 * i, rays + 6 * i + 3, 0.0, t_max);
  });
}

void SurfaceOracle::closest(const double* p, size_t n, delone_closest* out) const {
  if (n < kParallelBatch) {
    for (size_t i = 0; i < n; ++i)
      out[i] = closest_point(p + 3 * i);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
    uint32_t hint = UINT32_MAX;
    for (size_t i = r.begin(); i != r.end(); ++i) {
      out[i] = closest_point(p + 3 * i, hint);
      hint = out[i].triangle;
    }
  });
}

void SurfaceOracle::inside(const double* p, size_t n, uint8_t* in) const {
  if (n < kParallelBatch) {
    for (size_t i = 0; i < n; ++i)
      in[i] = is_inside(p + 3 * i) ? 1 : 0;
    return;
  }
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 64), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i != r.end(); ++i)
      in[i] = is_inside(p + 3 * i) ? 1 : 0;
  });
}

} // namespace delone
