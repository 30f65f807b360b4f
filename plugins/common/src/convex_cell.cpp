#include <delone_common/convex_cell.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace delone {
namespace {

using Vec = Eigen::Vector3d;

// The 20 unit normals of the icosahedron's faces (a regular dodecahedron's vertices), in the
// order of CGAL's Sphere_discretization.
std::array<Vec, 20> icosahedron_normals() {
  const double phi = (1 + std::sqrt(5.0)) / 2, q = 1 / phi, s = 1 / std::sqrt(3.0);
  std::array<Vec, 20> normals;
  size_t i = 0;
  for (double z : {1.0, -1.0})
    for (double y : {1.0, -1.0})
      for (double x : {1.0, -1.0})
        normals[i++] = s * Vec(x, y, z);
  for (double a : {1.0, -1.0})
    for (double b : {1.0, -1.0})
      normals[i++] = s * Vec(0, b * q, a * phi);
  for (double a : {1.0, -1.0})
    for (double b : {1.0, -1.0})
      normals[i++] = s * Vec(b * q, a * phi, 0);
  for (double a : {1.0, -1.0})
    for (double b : {1.0, -1.0})
      normals[i++] = s * Vec(b * phi, 0, a * q);
  return normals;
}

} // namespace

Vec ConvexCell::corner(const std::array<uint16_t, 3>& t) const {
  const Eigen::Vector4d &a = planes_[t[0]], &b = planes_[t[1]], &c = planes_[t[2]];
  const Vec na = a.head<3>(), nb = b.head<3>(), nc = c.head<3>();
  const Vec bc = nb.cross(nc), ca = nc.cross(na), ab = na.cross(nb);
  return (a[3] * bc + b[3] * ca + c[3] * ab) / na.dot(bc);
}

void ConvexCell::reset_to_box(const Vec& centre, double half) {
  planes_.clear();
  for (int axis = 0; axis < 3; ++axis)
    for (double side : {1.0, -1.0}) {
      Vec n = Vec::Zero();
      n[axis] = side;
      planes_.emplace_back(n[0], n[1], n[2], half + n.dot(centre));
    }
  // The cube's corners, linked once: every cell starts from them.
  static const std::vector<Vertex> cube = [] {
    const auto normal = [](uint16_t plane) {
      Vec n = Vec::Zero();
      n[plane / 2] = plane % 2 ? -1.0 : 1.0;
      return n;
    };
    std::vector<Vertex> corners;
    // A corner is the triangle of its three planes, turned counter-clockwise seen from outside.
    for (int x = 0; x < 2; ++x)
      for (int y = 0; y < 2; ++y)
        for (int z = 0; z < 2; ++z) {
          std::array<uint16_t, 3> t = {uint16_t(x), uint16_t(2 + y), uint16_t(4 + z)};
          const Vec a = normal(t[0]), b = normal(t[1]), c = normal(t[2]);
          if ((b - a).cross(c - a).dot(a + b + c) < 0) std::swap(t[1], t[2]);
          corners.push_back({t, {}, {}, Vec::Zero()});
        }
    // Each edge's twin: the corner holding the same two planes the other way round.
    for (Vertex& v : corners)
      for (int e = 0; e < 3; ++e)
        for (uint16_t u = 0; u < corners.size(); ++u) {
          const int back = slot_of(corners[u], v.planes[(e + 1) % 3], v.planes[e]);
          if (back < 3) v.next[e] = u, v.twin[e] = uint8_t(back);
        }
    return corners;
  }();
  triangles_ = cube;
  for (Vertex& v : triangles_)
    v.x = corner(v.planes);
  empty_ = !(half > 0);
  failed_ = false;
  scale_ = half + centre.norm();
}

void ConvexCell::clip_to_icosahedron(const Vec& centre, double radius) {
  static const std::array<Vec, 20> normals = icosahedron_normals();
  if (!(radius > 0)) empty_ = true;
  for (const Vec& n : normals)
    clip(n, radius + n.dot(centre));
}

// The edge of v that runs from plane a to plane b (3 if none).
int ConvexCell::slot_of(const Vertex& v, uint16_t a, uint16_t b) {
  for (int e = 0; e < 3; ++e)
    if (v.planes[e] == a && v.planes[(e + 1) % 3] == b) return e;
  return 3;
}

bool ConvexCell::clip(const Vec& normal, double offset) {
  if (empty()) return false;
  const size_t n = triangles_.size();
  // A vertex on the plane, up to rounding, stays: the five planes through each corner of the
  // icosahedron would otherwise remove some of its coincident copies and not others.
  const double beyond = offset + 1e-12 * scale_ * normal.norm();
  removed_.resize(n);
  removed_list_.clear();
  for (uint16_t t = 0; t < n; ++t)
    if ((removed_[t] = normal.dot(triangles_[t].x) > beyond)) removed_list_.push_back(t);
  const size_t count = removed_list_.size();
  if (count == 0) return false;
  if (count == n || planes_.size() >= 0xFFFF || n + 2 >= 0xFFFF) {
    empty_ = true;
    return true;
  }
  if (!trace_boundary(count)) {
    failed_ = true;
    return true;
  }
  // Each new corner is where the cut crosses the edge from a removed corner to a kept one:
  // on that edge, which the three planes' intersection would only be up to rounding.
  for (Boundary& b : boundary_) {
    const Vec& out = triangles_[b.removed].x;
    const Vec edge = triangles_[b.kept].x - out;
    const double along = normal.dot(edge);
    b.x = along < 0 ? Vec(out + std::clamp((offset - normal.dot(out)) / along, 0.0, 1.0) * edge) : out;
  }
  const uint16_t added = uint16_t(planes_.size());
  planes_.emplace_back(normal[0], normal[1], normal[2], offset);
  // The fan around the new plane, one corner per boundary edge (a, b): (a, b, new), linked to
  // the kept corner across (a, b) and to its neighbours in the fan. It takes the removed
  // corners' slots first.
  const size_t m = boundary_.size();
  slots_.clear();
  for (size_t r = 0; r < count && slots_.size() < m; ++r)
    slots_.push_back(removed_list_[r]);
  while (slots_.size() < m) {
    slots_.push_back(uint16_t(triangles_.size()));
    triangles_.emplace_back();
    removed_.push_back(0);
  }
  for (size_t k = 0; k < m; ++k) {
    const Boundary& b = boundary_[k];
    const uint16_t t = slots_[k];
    Vertex& v = triangles_[t];
    v.planes = {b.a, b.b, added};
    v.next = {b.kept, slots_[(k + 1) % m], slots_[(k + m - 1) % m]};
    v.twin = {b.kept_edge, 2, 1};
    v.x = b.x;
    triangles_[b.kept].next[b.kept_edge] = t;
    triangles_[b.kept].twin[b.kept_edge] = 0;
    removed_[t] = 0;
  }
  compact(std::min(m, count));
  return true;
}

// From a removed corner, walks the boundary of the removed ones: each boundary edge (a, b) of
// a removed corner, whose twin is kept, is followed by the one that starts at b, found by
// turning about plane b through removed corners. A valid cut removes a disk: one cycle,
// through distinct planes, holding every boundary edge.
bool ConvexCell::trace_boundary(size_t count) {
  boundary_.clear();
  // The boundary edges, counted, and one of them to start from.
  uint16_t t = 0;
  int e = -1;
  size_t total = 0;
  for (const uint16_t r : removed_list_)
    for (int k = 0; k < 3; ++k)
      if (!removed_[triangles_[r].next[k]]) {
        ++total;
        if (e < 0) t = r, e = k;
      }
  if (e < 0) return false;
  const uint16_t first = triangles_[t].planes[e];
  if (plane_mark_.size() < planes_.size()) plane_mark_.resize(planes_.size(), 0);
  if (++generation_ == 0) std::fill(plane_mark_.begin(), plane_mark_.end(), 0), generation_ = 1;
  while (boundary_.size() < total) {
    const Vertex& v = triangles_[t];
    const uint16_t a = v.planes[e], b = v.planes[(e + 1) % 3];
    if (plane_mark_[a] == generation_) return false; // the cycle passes a plane twice
    plane_mark_[a] = generation_;
    boundary_.push_back({a, b, v.next[e], v.twin[e], t, Vec::Zero()});
    if (b == first) break;
    // Turn about b: the edge of t leaving b, then across it while the corner there is removed.
    int f = (e + 1) % 3;
    uint16_t u = t;
    for (size_t turn = 0; removed_[triangles_[u].next[f]]; ++turn) {
      if (turn > count) return false;
      const Vertex& at = triangles_[u];
      u = at.next[f];
      f = (at.twin[f] + 1) % 3; // the next corner's edge leaving b
    }
    t = u, e = f;
  }
  // One cycle, closed, holding every boundary edge.
  return boundary_.size() == total && boundary_.back().b == first;
}

// Fills the slots of the removed corners the fan did not take (removed_list_ from `unused`
// on, increasing) with the last corners, relinking their neighbours.
void ConvexCell::compact(size_t unused) {
  const auto drop_removed_tail = [&] {
    while (!triangles_.empty() && removed_[triangles_.size() - 1]) {
      triangles_.pop_back();
      removed_.pop_back();
    }
  };
  for (size_t r = unused; r < removed_list_.size(); ++r) {
    drop_removed_tail();
    const uint16_t to = removed_list_[r];
    if (to >= triangles_.size()) break;
    const uint16_t from = uint16_t(triangles_.size() - 1);
    triangles_[to] = triangles_[from];
    removed_[to] = 0;
    for (int k = 0; k < 3; ++k)
      triangles_[triangles_[to].next[k]].next[triangles_[to].twin[k]] = to;
    triangles_.pop_back();
    removed_.pop_back();
  }
  drop_removed_tail();
}

double ConvexCell::radius_about(const Vec& p) const {
  if (empty()) return 0;
  double r2 = 0;
  for (const Vertex& v : triangles_)
    r2 = std::max(r2, (v.x - p).squaredNorm());
  return std::sqrt(r2);
}

Eigen::Matrix3d ConvexCell::covariance_about(const Vec& p, double* volume) const {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  double total = 0;
  if (!empty()) {
    // Each face is a fan of tetrahedra from p over its edges, from one corner of the face:
    // the edge of face f on the line f ^ b runs from the corner (f, b, c) to its twin across
    // the dual edge (f, b).
    std::vector<int32_t>& first = first_;
    first.assign(planes_.size(), -1);
    for (uint32_t t = 0; t < triangles_.size(); ++t)
      for (int e = 0; e < 3; ++e) {
        const Vertex& v = triangles_[t];
        const uint16_t f = v.planes[e];
        if (first[f] < 0) first[f] = int32_t(t);
        const Vec a = triangles_[first[f]].x - p, u = v.x - p, w = triangles_[v.next[e]].x - p;
        const double v6 = a.dot(u.cross(w)); // six times the signed volume
        const Vec s = a + u + w;
        m += (v6 / 120.0) * (a * a.transpose() + u * u.transpose() + w * w.transpose() + s * s.transpose());
        total += v6 / 6.0;
      }
    if (total < 0) m = -m, total = -total;
  }
  if (volume) *volume = total;
  return m;
}

} // namespace delone
