#include <delone_common/attribute_transfer.hpp>
#include <delone_common/edge_table.hpp>
#include <delone_common/union_find.hpp>
#include <delone_geometry/closest_point.hpp>

#include <algorithm>
#include <unordered_map>

namespace delone {
namespace {

// Corner values agree when they come from one input vertex or hold the same numbers.
bool same_values(const std::vector<CarriedAttribute>& attributes, uint32_t a, uint32_t b) {
  if (a == b) return true;
  if (a == kNoSource || b == kNoSource) return true; // a hole fill belongs to its surroundings
  for (const CarriedAttribute& c : attributes)
    for (uint32_t k = 0; k < c.components; ++k) {
      const bool equal = c.scalar == DELONE_SCALAR_FLOAT32
                             ? c.f[a * c.components + k] == c.f[b * c.components + k]
                             : c.u[a * c.components + k] == c.u[b * c.components + k];
      if (!equal) return false;
    }
  return true;
}

struct Charts {
  std::vector<uint32_t> of_triangle;
  std::vector<uint32_t> across; // corner-edge -> corner-edge, kNoSource on boundaries
  std::vector<uint8_t> joined;  // per corner-edge: not a seam (both ends agree)
  size_t count = 0;
};

// The corner-edge across each corner-edge (3t + k runs from corner k to k + 1) over manifold
// edges; kNoSource on boundaries and non-manifold edges.
std::vector<uint32_t> edges_across(const SurfaceMesh& m) {
  std::vector<uint32_t> across =
      EdgeTable(m.triangles, m.vertex_count()).manifold_opposites(m.triangles.size());
  for (uint32_t& c : across)
    if (c == kNoEdge) c = kNoSource;
  return across;
}

// Calls join(corner, corner) for the two pairs of corners at the ends of each shared edge.
template <class Join>
void for_corners_across(const SurfaceMesh& m, const std::vector<uint32_t>& across, Join join) {
  for (uint32_t e = 0; e < across.size(); ++e) {
    const uint32_t o = across[e];
    if (o == kNoSource || o < e) continue;
    // Matching corners: e's start is o's end when the two run opposite ways.
    const bool opposite = m.triangles[e] != m.triangles[o];
    join(e, opposite ? next_corner(o) : o, next_corner(e), opposite ? o : next_corner(o));
  }
}

Charts find_charts(const std::vector<CarriedAttribute>& attributes, const RepairedMesh& ref) {
  const SurfaceMesh& m = ref.mesh;
  const size_t nt = m.triangle_count();
  Charts charts;
  charts.across = edges_across(m);
  charts.joined.assign(charts.across.size(), 0);
  UnionFind sets(nt);
  for_corners_across(m, charts.across, [&](uint32_t e0, uint32_t o0, uint32_t e1, uint32_t o1) {
    if (same_values(attributes, ref.corner_source[e0], ref.corner_source[o0]) &&
        same_values(attributes, ref.corner_source[e1], ref.corner_source[o1])) {
      sets.unite(e0 / 3, o0 / 3);
      charts.joined[e0] = 1, charts.joined[charts.across[e0]] = 1;
    }
  });
  std::unordered_map<uint32_t, uint32_t> number;
  charts.of_triangle.resize(nt);
  for (uint32_t t = 0; t < nt; ++t)
    charts.of_triangle[t] =
        number.try_emplace(sets.find(t), static_cast<uint32_t>(number.size())).first->second;
  charts.count = number.size();
  return charts;
}

// Attributes of `element.size()` elements, element i taking the values of `from`'s element
// `element[i]` (zeros for kNoSource).
std::vector<CarriedAttribute> pick(const std::vector<CarriedAttribute>& from,
                                   const std::vector<uint32_t>& element) {
  std::vector<CarriedAttribute> out;
  for (const CarriedAttribute& a : from) {
    CarriedAttribute o;
    o.name = a.name, o.scalar = a.scalar, o.components = a.components;
    const size_t n = element.size() * a.components;
    o.f.assign(a.scalar == DELONE_SCALAR_FLOAT32 ? n : 0, 0.0f);
    o.u.assign(a.scalar == DELONE_SCALAR_UINT32 ? n : 0, 0u);
    for (size_t i = 0; i < element.size(); ++i) {
      if (element[i] == kNoSource) continue;
      for (uint32_t k = 0; k < a.components; ++k) {
        if (a.scalar == DELONE_SCALAR_FLOAT32)
          o.f[i * a.components + k] = a.f[element[i] * a.components + k];
        else
          o.u[i * a.components + k] = a.u[element[i] * a.components + k];
      }
    }
    out.push_back(std::move(o));
  }
  return out;
}

std::vector<delone_closest> closest_points(const Host& host, delone_mesh surface,
                                           const std::vector<double>& points) {
  const delone_services& s = host.services();
  delone_oracle* oracle = nullptr;
  host.check(s.oracle_acquire(host.context(), surface, &oracle), "building the surface oracle");
  std::vector<delone_closest> out(points.size() / 3);
  const delone_status status = s.oracle_closest(oracle, points.data(), out.size(), out.data());
  s.oracle_release(oracle);
  host.check(status, "closest-point queries");
  return out;
}

Vec3 barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 v0 = sub(b, a), v1 = sub(c, a), v2 = sub(p, a);
  const double d00 = dot(v0, v0), d01 = dot(v0, v1), d11 = dot(v1, v1), d20 = dot(v2, v0), d21 = dot(v2, v1);
  const double den = d00 * d11 - d01 * d01;
  if (!(std::abs(den) > 0)) return {1, 0, 0};
  const double v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
  return {1 - v - w, v, w};
}

// The input triangle a face's corner takes its values from: the nearest to p among the few
// rings reached from the face's own triangle without crossing a seam (a chart can touch
// itself across one, as a cube's cross-shaped unwrap does). Ties (p on an edge between
// faces) go to the triangle reached first, on the face's side.
uint32_t nearest_on_this_side(const RepairedMesh& ref, const Charts& charts, uint32_t start, const Vec3& p,
                              double tie) {
  // The queue is also the visited set: it never holds more than a few dozen triangles, and
  // this runs once per output corner, so no hash set is allocated.
  constexpr size_t kReach = 64;
  uint32_t queue[kReach + 3] = {start};
  size_t queued = 1;
  auto visited = [&](uint32_t t) { return std::find(queue, queue + queued, t) != queue + queued; };
  uint32_t best = start;
  double best_d = 1e300;
  for (size_t q = 0; q < queued && q < kReach; ++q) {
    const uint32_t t = queue[q];
    const auto v = ref.mesh.triangle(t);
    const double d =
        point_triangle_distance(p, ref.mesh.vertex(v[0]), ref.mesh.vertex(v[1]), ref.mesh.vertex(v[2]));
    if (d < best_d - tie) best_d = d, best = t;
    if (best_d <= tie) break; // on the surface, on this side
    for (int k = 0; k < 3; ++k) {
      const uint32_t o = charts.across[3 * t + k];
      if (o != kNoSource && charts.joined[3 * t + k] && queued < kReach + 3 && !visited(o / 3))
        queue[queued++] = o / 3;
    }
  }
  return best;
}

void interpolate(const std::vector<CarriedAttribute>& in, const RepairedMesh& ref, uint32_t t, const Vec3& p,
                 std::vector<CarriedAttribute>& out, size_t vertex) {
  const auto v = ref.mesh.triangle(t);
  const Vec3 w = barycentric(
      closest_point_on_triangle(p, ref.mesh.vertex(v[0]), ref.mesh.vertex(v[1]), ref.mesh.vertex(v[2])),
      ref.mesh.vertex(v[0]), ref.mesh.vertex(v[1]), ref.mesh.vertex(v[2]));
  uint32_t src[3];
  for (int k = 0; k < 3; ++k) {
    src[k] = ref.corner_source[3 * t + k];
    if (src[k] == kNoSource) src[k] = ref.vertex_source[v[k]];
  }
  const int nearest = int(std::max_element(w.begin(), w.end()) - w.begin());
  for (size_t a = 0; a < in.size(); ++a) {
    const CarriedAttribute& c = in[a];
    for (uint32_t k = 0; k < c.components; ++k) {
      if (c.scalar == DELONE_SCALAR_UINT32) {
        const uint32_t s = src[nearest] != kNoSource ? src[nearest] : src[0];
        out[a].u[vertex * c.components + k] = s != kNoSource ? c.u[s * c.components + k] : 0;
        continue;
      }
      double value = 0, weight = 0;
      for (int j = 0; j < 3; ++j)
        if (src[j] != kNoSource) value += w[j] * c.f[src[j] * c.components + k], weight += w[j];
      out[a].f[vertex * c.components + k] = weight != 0 ? static_cast<float>(value / weight) : 0.0f;
    }
  }
}

} // namespace

std::vector<CarriedAttribute> read_carried_attributes(const Host& host, delone_mesh input,
                                                      const std::vector<std::string>& except) {
  const delone_services& s = host.services();
  std::vector<CarriedAttribute> out;
  for (size_t i = 0; i < s.mesh_attribute_count(input); ++i) {
    delone_attribute_info info{};
    info.struct_size = sizeof info;
    host.check(s.mesh_attribute_info(input, i, &info), "reading attribute info");
    if (info.domain != DELONE_DOMAIN_VERTEX) continue;
    CarriedAttribute a;
    a.name = info.name;
    if (a.name == "NORMAL" || std::find(except.begin(), except.end(), a.name) != except.end()) continue;
    a.scalar = info.scalar, a.components = info.components;
    void* data;
    if (a.scalar == DELONE_SCALAR_FLOAT32)
      a.f.resize(info.count * a.components), data = a.f.data();
    else
      a.u.resize(info.count * a.components), data = a.u.data();
    host.check(s.mesh_get_attribute(input, a.name.c_str(), DELONE_DOMAIN_VERTEX, data,
                                    info.count * a.components * 4),
               "reading attribute " + a.name);
    out.push_back(std::move(a));
  }
  return out;
}

TransferredMesh transfer_attributes(const Host& host, const std::vector<CarriedAttribute>& attributes,
                                    const RepairedMesh& reference, const SurfaceMesh& output) {
  TransferredMesh r;
  r.mesh = output;
  r.origin.resize(output.vertex_count());
  for (uint32_t v = 0; v < r.origin.size(); ++v)
    r.origin[v] = v;
  if (attributes.empty() || reference.mesh.triangle_count() == 0 || output.vertex_count() == 0) return r;
  const Charts charts = find_charts(attributes, reference);
  r.charts = charts.count;
  OwnedMesh surface(host, host.create(reference.mesh));
  // The input triangle nearest each output face's centre and each output vertex.
  const size_t nf = output.triangle_count(), nv = output.vertex_count();
  std::vector<double> queries(3 * (nf + nv));
  for (size_t t = 0; t < nf; ++t) {
    const auto v = output.triangle(t);
    for (int k = 0; k < 3; ++k)
      queries[3 * t + k] =
          (output.positions[3 * v[0] + k] + output.positions[3 * v[1] + k] + output.positions[3 * v[2] + k]) /
          3;
  }
  std::copy(output.positions.begin(), output.positions.end(), queries.begin() + 3 * nf);
  const std::vector<delone_closest> hits = closest_points(host, surface.get(), queries);
  // Each corner's values, read on its face's side of any seam.
  const double tie = 1e-9 * reference.mesh.diagonal();
  std::vector<CarriedAttribute> corner_values = pick(attributes, std::vector<uint32_t>(3 * nf, kNoSource));
  for (uint32_t c = 0; c < 3 * nf; ++c) {
    const uint32_t v = output.triangles[c];
    const Vec3 p = output.vertex(v);
    interpolate(attributes, reference, nearest_on_this_side(reference, charts, hits[c / 3].triangle, p, tie),
                p, corner_values, c);
  }
  auto agree = [&](uint32_t a, uint32_t b) {
    for (const CarriedAttribute& x : corner_values)
      for (uint32_t k = 0; k < x.components; ++k) {
        if (x.scalar == DELONE_SCALAR_UINT32) {
          if (x.u[a * x.components + k] != x.u[b * x.components + k]) return false;
          continue;
        }
        const float u = x.f[a * x.components + k], w = x.f[b * x.components + k];
        if (std::abs(u - w) > 1e-5f * (1 + std::max(std::abs(u), std::abs(w)))) return false;
      }
    return true;
  };
  // One copy of a vertex per fan of corners joined across edges whose two ends agree; the
  // first keeps the vertex. An edge is shared or a seam at both ends, so no copy pinches two
  // fans at a point and the output stays a 2-manifold in its own indexing.
  UnionFind corners(3 * nf);
  for_corners_across(output, edges_across(output), [&](uint32_t e0, uint32_t o0, uint32_t e1, uint32_t o1) {
    if (agree(e0, o0) && agree(e1, o1)) corners.unite(e0, o0), corners.unite(e1, o1);
  });
  std::vector<uint32_t> vertex_group(nv, kNoSource), value_corner(nv, kNoSource);
  std::unordered_map<uint32_t, uint32_t> copies;
  for (uint32_t c = 0; c < 3 * nf; ++c) {
    const uint32_t v = output.triangles[c], group = corners.find(c);
    if (vertex_group[v] == kNoSource) vertex_group[v] = group, value_corner[v] = group;
    if (vertex_group[v] == group) continue;
    auto [it, added] = copies.try_emplace(group, static_cast<uint32_t>(r.origin.size()));
    if (added) {
      r.origin.push_back(v);
      value_corner.push_back(group);
      for (int k = 0; k < 3; ++k)
        r.mesh.positions.push_back(output.positions[3 * v + k]);
    }
    r.mesh.triangles[c] = it->second;
  }
  r.seam_copies = copies.size();
  r.attributes = pick(corner_values, value_corner); // a vertex no face uses: zeros
  return r;
}

TransferredMesh split_at_attribute_seams(const std::vector<CarriedAttribute>& attributes,
                                         const RepairedMesh& repaired) {
  TransferredMesh r;
  const SurfaceMesh& m = repaired.mesh;
  r.mesh = m;
  const size_t nv = m.vertex_count(), nc = m.triangles.size();
  r.origin.resize(nv);
  for (uint32_t v = 0; v < nv; ++v)
    r.origin[v] = v;
  // Corners around a vertex stay together across edges whose two ends both agree: an edge is
  // either shared or a seam at both ends, so each group is one fan and the copies keep the
  // mesh a 2-manifold in its own indexing (a seam at one end only would pinch the other).
  UnionFind corners(nc);
  for_corners_across(m, edges_across(m), [&](uint32_t e0, uint32_t o0, uint32_t e1, uint32_t o1) {
    if (same_values(attributes, repaired.corner_source[e0], repaired.corner_source[o0]) &&
        same_values(attributes, repaired.corner_source[e1], repaired.corner_source[o1]))
      corners.unite(e0, o0), corners.unite(e1, o1);
  });
  std::vector<uint32_t> source = repaired.vertex_source; // per copy, the input vertex of its values
  std::vector<uint32_t> group_of_vertex(nv, kNoSource);
  std::unordered_map<uint32_t, uint32_t> copy_of_group;
  for (uint32_t c = 0; c < nc; ++c) {
    const uint32_t v = m.triangles[c], group = corners.find(c);
    if (group_of_vertex[v] == kNoSource) {
      group_of_vertex[v] = group;
      if (repaired.corner_source[group] != kNoSource) source[v] = repaired.corner_source[group];
    }
    if (group_of_vertex[v] == group) continue;
    auto [it, added] = copy_of_group.try_emplace(group, static_cast<uint32_t>(r.origin.size()));
    if (added) {
      r.origin.push_back(v);
      source.push_back(repaired.corner_source[group] != kNoSource ? repaired.corner_source[group]
                                                                  : source[v]);
      for (int k = 0; k < 3; ++k)
        r.mesh.positions.push_back(m.positions[3 * v + k]);
    }
    r.mesh.triangles[c] = it->second;
  }
  r.seam_copies = r.origin.size() - nv;
  r.attributes = pick(attributes, source); // a hole fill's own vertex: zeros
  return r;
}

void write_carried_attributes(const Host& host, delone_mesh mesh, const TransferredMesh& transferred) {
  const delone_services& s = host.services();
  for (const CarriedAttribute& a : transferred.attributes) {
    const void* data = a.scalar == DELONE_SCALAR_FLOAT32 ? static_cast<const void*>(a.f.data()) : a.u.data();
    host.check(s.mesh_set_attribute(mesh, a.name.c_str(), DELONE_DOMAIN_VERTEX, a.scalar, a.components, data,
                                    transferred.origin.size()),
               "writing attribute " + a.name);
  }
}

} // namespace delone
