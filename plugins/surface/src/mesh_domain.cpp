// A closed triangle mesh as a surface domain, through the engine's Embree oracle.
#include "domains.hpp"

#include <delone_common/mesh_topology.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace delone::surface {
namespace {

class MeshDomain : public SurfaceDomain {
public:
  MeshDomain(const Host& host, delone_mesh mesh, SurfaceMesh surface, size_t per_component,
             std::vector<float> sizes, std::function<double(const Vec3&)> sizing)
      : mesh_(std::move(surface)), sizes_(std::move(sizes)), sizing_(std::move(sizing)) {
    open_ = boundary_edge_count(mesh_) != 0;
    host.check(services->oracle_acquire(host.context(), mesh, &oracle_), "building the surface oracle");
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (size_t i = 0; i < mesh_.positions.size(); ++i)
      lo[i % 3] = std::min(lo[i % 3], mesh_.positions[i]),
             hi[i % 3] = std::max(hi[i % 3], mesh_.positions[i]);
    centre_ = {(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
    radius_ = 0.5 * norm(sub(Vec3{hi[0], hi[1], hi[2]}, Vec3{lo[0], lo[1], lo[2]})) * 1.05;
    // Initial points on every connected component: its vertices, and on components with
    // fewer vertices than that, its triangles' centroids too (a tetrahedron's four vertices
    // alone make one Delaunay cell whose dual rays can all miss it).
    const std::vector<uint32_t> label = face_components(mesh_);
    std::vector<std::vector<uint32_t>> by_component;
    for (size_t f = 0; f < label.size(); ++f) {
      if (label[f] >= by_component.size()) by_component.resize(label[f] + 1);
      by_component[label[f]].push_back(uint32_t(f));
    }
    std::mt19937 rng(1);
    for (auto& faces : by_component) {
      std::shuffle(faces.begin(), faces.end(), rng);
      const size_t from_vertices = std::min(per_component, faces.size());
      for (size_t i = 0; i < from_vertices; ++i)
        initial_.push_back(mesh_.vertex(mesh_.triangles[3 * faces[i]]));
      for (size_t i = 0; i < std::min(per_component - from_vertices, faces.size()); ++i) {
        const uint32_t* t = &mesh_.triangles[3 * faces[i]];
        initial_.push_back(
            scale(1.0 / 3, add(add(mesh_.vertex(t[0]), mesh_.vertex(t[1])), mesh_.vertex(t[2]))));
      }
    }
  }
  ~MeshDomain() override { services->oracle_release(oracle_); }

  bool intersect(const Vec3& a, const Vec3& b, Vec3& hit) const override {
    const double seg[6] = {a[0], a[1], a[2], b[0], b[1], b[2]};
    delone_hit h;
    if (services->oracle_segments(oracle_, seg, 1, &h) != DELONE_OK || h.triangle == UINT32_MAX) return false;
    hit = {h.point[0], h.point[1], h.point[2]};
    return true;
  }
  // One oracle call for the batch: the engine's oracle runs it in parallel.
  void intersect_all(const std::vector<Vec3>& ends, std::vector<uint8_t>& crosses,
                     std::vector<Vec3>& hits) const override {
    const size_t n = ends.size() / 2;
    std::vector<delone_hit> h(n);
    services->oracle_segments(oracle_, ends.empty() ? nullptr : ends.front().data(), n, h.data());
    crosses.resize(n);
    hits.resize(n);
    for (size_t k = 0; k < n; ++k) {
      crosses[k] = h[k].triangle != UINT32_MAX;
      hits[k] = {h[k].point[0], h[k].point[1], h[k].point[2]};
    }
  }
  void inside_all(const std::vector<Vec3>& points, std::vector<uint8_t>& in) const override {
    in.assign(points.size(), 0);
    services->oracle_inside(oracle_, points.empty() ? nullptr : points.front().data(), points.size(),
                            in.data());
  }
  bool inside(const Vec3& p) const override {
    uint8_t in = 0;
    services->oracle_inside(oracle_, p.data(), 1, &in);
    return in != 0;
  }
  // A closed mesh has sides; an open one is met by first hits and oriented by its normals.
  bool two_sided() const override { return !open_; }
  bool orientation_normal(const Vec3& p, Vec3& n) const override {
    if (!open_) return false;
    delone_closest c;
    if (services->oracle_closest(oracle_, p.data(), 1, &c) != DELONE_OK || c.triangle == UINT32_MAX)
      return false;
    const uint32_t* t = &mesh_.triangles[3 * size_t(c.triangle)];
    n = cross(sub(mesh_.vertex(t[1]), mesh_.vertex(t[0])), sub(mesh_.vertex(t[2]), mesh_.vertex(t[0])));
    return true;
  }
  std::vector<Vec3> initial_points() const override { return initial_; }
  Vec3 centre() const override { return centre_; }
  double radius() const override { return radius_; }
  // The sizing field and the sizing attribute, the attribute linear on the triangle of the
  // closest surface point.
  double sizing(const Vec3& p) const override {
    const double field = sizing_ ? sizing_(p) : std::numeric_limits<double>::infinity();
    return std::min(field, attribute_size(p));
  }

private:
  double attribute_size(const Vec3& p) const {
    if (sizes_.empty()) return std::numeric_limits<double>::infinity();
    delone_closest c;
    if (services->oracle_closest(oracle_, p.data(), 1, &c) != DELONE_OK || c.triangle == UINT32_MAX)
      return std::numeric_limits<double>::infinity();
    const uint32_t* t = &mesh_.triangles[3 * size_t(c.triangle)];
    const Vec3 a = mesh_.vertex(t[0]), b = mesh_.vertex(t[1]), d = mesh_.vertex(t[2]);
    const Vec3 q = {c.point[0], c.point[1], c.point[2]};
    const Vec3 n = cross(sub(b, a), sub(d, a));
    const double area = dot(n, n);
    if (!(area > 0)) return std::min({sizes_[t[0]], sizes_[t[1]], sizes_[t[2]]});
    const double wa = dot(cross(sub(b, q), sub(d, q)), n) / area,
                 wb = dot(cross(sub(d, q), sub(a, q)), n) / area;
    return wa * sizes_[t[0]] + wb * sizes_[t[1]] + (1 - wa - wb) * sizes_[t[2]];
  }

  SurfaceMesh mesh_;
  bool open_ = false;
  delone_oracle* oracle_ = nullptr;
  Vec3 centre_{};
  double radius_ = 1;
  std::vector<Vec3> initial_;
  std::vector<float> sizes_; // per vertex, model units; empty without a sizing attribute
  std::function<double(const Vec3&)> sizing_;
};

} // namespace

std::unique_ptr<SurfaceDomain> make_mesh_domain(const Host& host, delone_mesh mesh,
                                                const SurfaceMesh& surface, size_t per_component,
                                                const std::string& size_attribute,
                                                std::function<double(const Vec3&)> sizing) {
  SurfaceMesh m = surface;
  std::vector<float> sizes;
  if (!size_attribute.empty()) {
    sizes = host.read_float_attribute(mesh, size_attribute.c_str(), DELONE_DOMAIN_VERTEX, 1);
    if (sizes.size() != m.vertex_count())
      throw PluginError(DELONE_ERROR_INVALID_ARGUMENT,
                        "parameter 'size_attribute' of 'surface.mesh': the input has no "
                        "per-vertex float attribute '" +
                            size_attribute + "' with one component");
    for (size_t i = 0; i < sizes.size(); ++i)
      if (!(sizes[i] > 0) || !std::isfinite(sizes[i]))
        throw PluginError(DELONE_ERROR_BAD_INPUT,
                          "sizing attribute '" + size_attribute + "' is " + std::to_string(sizes[i]) +
                              " at vertex " + std::to_string(i) + "; sizes must be positive and finite");
  }
  return std::make_unique<MeshDomain>(host, mesh, std::move(m), per_component, std::move(sizes),
                                      std::move(sizing));
}

} // namespace delone::surface
