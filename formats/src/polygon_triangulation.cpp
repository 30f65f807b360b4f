// Ear clipping (Meisters' two-ears theorem) of a simple polygon projected onto the plane of
// its Newell normal.
#include "polygon_triangulation.hpp"

#include <array>
#include <cmath>

namespace delone {
namespace {

using P2 = std::array<double, 2>;

double cross2(const P2& o, const P2& a, const P2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

void fan(std::vector<uint32_t>& triangles, const std::vector<uint32_t>& polygon) {
  for (size_t i = 1; i + 1 < polygon.size(); ++i)
    triangles.insert(triangles.end(), {polygon[0], polygon[i], polygon[i + 1]});
}

} // namespace

size_t append_polygon(std::vector<uint32_t>& triangles, const std::vector<uint32_t>& polygon,
                      const std::vector<double>& positions) {
  const size_t n = polygon.size();
  if (n < 3) return 0;
  // Ear clipping here is cubic in the corners at worst; non-convex polygons past this many
  // (none in the demo data) are fanned, so no file can stall the reader.
  constexpr size_t kLargest = 256;
  const size_t known = positions.size() / 3;
  bool all_known = n <= kLargest;
  for (size_t i = 0; all_known && i < n; ++i)
    all_known = polygon[i] < known;
  if (n == 3 || !all_known) {
    fan(triangles, polygon);
    return n - 2;
  }
  auto at = [&](size_t i) {
    const double* p = &positions[3 * size_t(polygon[i])];
    return std::array<double, 3>{p[0], p[1], p[2]};
  };
  // Newell's normal; project along its largest component, keeping the winding.
  double nx = 0, ny = 0, nz = 0;
  for (size_t i = 0; i < n; ++i) {
    const auto a = at(i), b = at((i + 1) % n);
    nx += (a[1] - b[1]) * (a[2] + b[2]);
    ny += (a[2] - b[2]) * (a[0] + b[0]);
    nz += (a[0] - b[0]) * (a[1] + b[1]);
  }
  const double ax = std::abs(nx), ay = std::abs(ny), az = std::abs(nz);
  const int drop = ax >= ay && ax >= az ? 0 : ay >= az ? 1 : 2;
  const double sign = (drop == 0 ? nx : drop == 1 ? ny : nz) >= 0 ? 1 : -1;
  if (!std::isfinite(sign * (ax + ay + az)) || ax + ay + az == 0) {
    fan(triangles, polygon);
    return n - 2;
  }
  std::vector<P2> q(n);
  for (size_t i = 0; i < n; ++i) {
    const auto p = at(i);
    const int u = (drop + 1) % 3, v = (drop + 2) % 3;
    q[i] = {p[size_t(u)], sign * p[size_t(v)]}; // counter-clockwise in (u, v)
  }
  bool convex = true;
  for (size_t i = 0; convex && i < n; ++i)
    convex = cross2(q[i], q[(i + 1) % n], q[(i + 2) % n]) >= 0;
  if (convex) {
    fan(triangles, polygon);
    return n - 2;
  }
  std::vector<size_t> ring(n);
  for (size_t i = 0; i < n; ++i)
    ring[i] = i;
  size_t stalled = 0;
  for (size_t i = 0; ring.size() > 3;) {
    const size_t m = ring.size(), a = ring[(i + m - 1) % m], b = ring[i % m], c = ring[(i + 1) % m];
    bool ear = cross2(q[a], q[b], q[c]) > 0;
    for (size_t k = 0; ear && k < m; ++k) {
      const size_t p = ring[k];
      if (p == a || p == b || p == c || q[p] == q[a] || q[p] == q[b] || q[p] == q[c]) continue;
      ear =
          !(cross2(q[a], q[b], q[p]) >= 0 && cross2(q[b], q[c], q[p]) >= 0 && cross2(q[c], q[a], q[p]) >= 0);
    }
    if (ear) {
      triangles.insert(triangles.end(), {polygon[a], polygon[b], polygon[c]});
      ring.erase(ring.begin() + std::ptrdiff_t(i % m));
      stalled = 0;
      continue;
    }
    ++i;
    if (++stalled > m) {
      // No ear: the polygon crosses itself. Its triangles so far are kept and the rest fanned,
      // as a reader that does not refuse faces for their shape must.
      std::vector<uint32_t> rest;
      for (const size_t r : ring)
        rest.push_back(polygon[r]);
      fan(triangles, rest);
      return n - 2;
    }
  }
  triangles.insert(triangles.end(), {polygon[ring[0]], polygon[ring[1]], polygon[ring[2]]});
  return n - 2;
}

} // namespace delone
