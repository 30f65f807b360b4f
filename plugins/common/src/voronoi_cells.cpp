#include <delone_common/mesh_invariants.hpp>
#include <delone_common/voronoi_cells.hpp>

#include <delone_common/edge_table.hpp>
#include <delone_common/point_neighbors.hpp>
#include <delone_common/surface_metric.hpp>
#include <delone_common/union_find.hpp>

#include <Eigen/Eigenvalues>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace delone {
namespace {

double quadratic_form(const MetricTensor& m, const Vec3& e) {
  return m[0] * e[0] * e[0] + m[3] * e[1] * e[1] + m[5] * e[2] * e[2] +
         2 * (m[1] * e[0] * e[1] + m[2] * e[0] * e[2] + m[4] * e[1] * e[2]);
}

double smallest_eigenvalue(const MetricTensor& m) {
  Eigen::Matrix3d a;
  a << m[0], m[1], m[2], m[1], m[3], m[4], m[2], m[4], m[5];
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(a, Eigen::EigenvaluesOnly).eigenvalues()[0];
}

} // namespace

struct TensorSites::Index {
  std::vector<double> xyz;
  PointIndex points;
  explicit Index(std::vector<double> p) : xyz(std::move(p)), points(xyz) {}
};

TensorSites::TensorSites(const std::vector<Vec3>& sites, const std::vector<MetricTensor>& tensors)
    : sites_(sites), tensors_(tensors) {
  lambda_ = std::numeric_limits<double>::infinity();
  for (const MetricTensor& m : tensors)
    lambda_ = std::min(lambda_, smallest_eigenvalue(m));
  if (!(lambda_ > 0)) lambda_ = 0;
  std::vector<double> xyz(3 * sites.size());
  for (size_t s = 0; s < sites.size(); ++s)
    for (int k = 0; k < 3; ++k)
      xyz[3 * s + k] = sites[s][k];
  if (!sites.empty()) index_ = std::make_unique<Index>(std::move(xyz));
}

TensorSites::~TensorSites() = default;

CellLabel TensorSites::label(const Vec3& x) const {
  CellLabel l;
  const size_t ns = sites_.size();
  if (ns == 0) return l;
  // More Euclidean neighbours until the k-th is too far for its tensor distance to win:
  // d_s(x) >= sqrt(lambda) |x - p_s| for every s. The second nearest is exact among the
  // candidates and bounded below by that bound beyond them.
  size_t k = std::min<size_t>(16, ns);
  std::vector<uint32_t> idx;
  std::vector<double> d2;
  for (;;) {
    idx.resize(k);
    d2.resize(k);
    const size_t found = index_->points.knn(x.data(), k, idx.data(), d2.data());
    double best = std::numeric_limits<double>::infinity(), next = best;
    uint32_t who = UINT32_MAX, runner = UINT32_MAX;
    for (size_t i = 0; i < found; ++i) {
      const double d = quadratic_form(tensors_[idx[i]], sub(x, sites_[idx[i]]));
      if (d < best || (d == best && idx[i] < who)) {
        next = best, runner = who;
        best = d, who = idx[i];
      } else if (d < next) {
        next = d, runner = idx[i];
      }
    }
    const bool all = found < k || k == ns;
    if (all || lambda_ * d2[found - 1] > best) {
      l.site = who;
      l.distance = std::sqrt(std::max(0.0, best));
      l.second = runner;
      const double beyond = all ? std::numeric_limits<double>::infinity() : lambda_ * d2[found - 1];
      l.second_distance = std::sqrt(std::max(0.0, std::min(next, beyond)));
      return l;
    }
    k = std::min(ns, 4 * k);
  }
}

std::pair<uint32_t, double> TensorSites::nearest(const Vec3& x) const {
  const CellLabel l = label(x);
  return {l.site, l.distance};
}

std::vector<uint32_t> labelle_shewchuk_cells(const SurfaceMesh& mesh, const std::vector<Vec3>& sites,
                                             const std::vector<MetricTensor>& tensors,
                                             std::vector<double>* distances) {
  const size_t n = mesh.vertex_count();
  std::vector<uint32_t> owner(n, UINT32_MAX);
  if (distances) distances->assign(n, std::numeric_limits<double>::infinity());
  if (sites.empty()) return owner;
  const TensorSites index(sites, tensors);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 512), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t v = r.begin(); v != r.end(); ++v) {
      const auto [s, d] = index.nearest(mesh.vertex(v));
      owner[v] = s;
      if (distances) (*distances)[v] = d;
    }
  });
  return owner;
}

namespace {

// Triangle v with the midpoints m of its split edges (m[j] on v[j] v[j+1], UINT32_MAX where
// not split): the pieces, wound as v, into out.
void split_triangle(const SurfaceMesh& mesh, const uint32_t v[3], const uint32_t m[3],
                    std::vector<uint32_t>& out) {
  const int count = (m[0] != UINT32_MAX) + (m[1] != UINT32_MAX) + (m[2] != UINT32_MAX);
  auto emit = [&](uint32_t a, uint32_t b, uint32_t c) { out.insert(out.end(), {a, b, c}); };
  if (count == 0) {
    emit(v[0], v[1], v[2]);
  } else if (count == 3) {
    emit(v[0], m[0], m[2]);
    emit(m[0], v[1], m[1]);
    emit(m[2], m[1], v[2]);
    emit(m[0], m[1], m[2]);
  } else if (count == 1) {
    const int j = m[0] != UINT32_MAX ? 0 : (m[1] != UINT32_MAX ? 1 : 2); // edge v[j] v[j+1]
    const uint32_t a = v[j], b = v[(j + 1) % 3], c = v[(j + 2) % 3], x = m[j];
    emit(a, x, c);
    emit(x, b, c);
  } else {
    const int j = m[0] == UINT32_MAX ? 0 : (m[1] == UINT32_MAX ? 1 : 2); // the edge not split
    const uint32_t a = v[j], b = v[(j + 1) % 3], c = v[(j + 2) % 3];
    const uint32_t bc = m[(j + 1) % 3], ca = m[(j + 2) % 3];
    emit(c, ca, bc);
    // The quad a, b, bc, ca by its shorter diagonal.
    const double d1 = norm(sub(mesh.vertex(a), mesh.vertex(bc))),
                 d2 = norm(sub(mesh.vertex(b), mesh.vertex(ca)));
    if (d1 <= d2) {
      emit(a, b, bc);
      emit(a, bc, ca);
    } else {
      emit(a, b, ca);
      emit(b, bc, ca);
    }
  }
}

} // namespace

void refine_cell_boundaries(SurfaceMesh& mesh, std::vector<double>& data, size_t k,
                            std::vector<CellLabel>& labels, const CellQuery& label_of, int rounds,
                            double shortest, const ProgressFn& poll) {
  auto length = [&](uint32_t a, uint32_t b) {
    double s = 0;
    for (size_t c = 0; c < k; ++c)
      s += (data[k * a + c] - data[k * b + c]) * (data[k * a + c] - data[k * b + c]);
    return std::sqrt(s);
  };
  for (int round = 0; round < rounds; ++round) {
    // The edges to split, each given its midpoint's index.
    std::unordered_map<uint64_t, uint32_t> mid;
    const size_t nt = mesh.triangle_count();
    for (size_t t = 0; t < nt; ++t)
      for (int j = 0; j < 3; ++j) {
        if (j == 0) tick(poll, t, 0);
        const uint32_t a = mesh.triangles[3 * t + j], b = mesh.triangles[3 * t + (j + 1) % 3];
        if (labels[a].site == labels[b].site) continue;
        if (shortest > 0 && length(a, b) <= shortest) continue;
        mid.emplace(edge_key(a, b), UINT32_MAX);
      }
    if (mid.empty()) return;
    std::vector<uint64_t> keys;
    keys.reserve(mid.size());
    for (const auto& [key, unused] : mid)
      keys.push_back(key);
    std::sort(keys.begin(), keys.end()); // the same numbering on every run
    const size_t first = mesh.vertex_count();
    mesh.positions.resize(3 * (first + keys.size()));
    data.resize(k * (first + keys.size()));
    labels.resize(first + keys.size());
    for (size_t i = 0; i < keys.size(); ++i)
      mid[keys[i]] = uint32_t(first + i);
    // Labels are nearest-site queries (microseconds each): a poll every 2048.
    parallel_for_polled(
        keys.size(), 16, poll, 0,
        [&](const tbb::blocked_range<size_t>& r) {
          for (size_t i = r.begin(); i != r.end(); ++i) {
            const uint32_t a = uint32_t(keys[i] >> 32), b = uint32_t(keys[i] & 0xffffffffu);
            const size_t m = first + i;
            for (int c = 0; c < 3; ++c)
              mesh.positions[3 * m + c] = 0.5 * (mesh.positions[3 * a + c] + mesh.positions[3 * b + c]);
            for (size_t c = 0; c < k; ++c)
              data[k * m + c] = 0.5 * (data[k * a + c] + data[k * b + c]);
            labels[m] = label_of(data.data() + k * m);
          }
        },
        2048);
    auto split = [&](uint32_t a, uint32_t b) {
      const auto it = mid.find(edge_key(a, b));
      return it == mid.end() ? UINT32_MAX : it->second;
    };
    std::vector<uint32_t> out;
    out.reserve(mesh.triangles.size() * 2);
    for (size_t t = 0; t < nt; ++t) {
      tick(poll, t, 0);
      const uint32_t v[3] = {mesh.triangles[3 * t], mesh.triangles[3 * t + 1], mesh.triangles[3 * t + 2]};
      const uint32_t m[3] = {split(v[0], v[1]), split(v[1], v[2]), split(v[2], v[0])};
      split_triangle(mesh, v, m, out);
    }
    mesh.triangles.swap(out);
  }
}

size_t CellPieces::orphan_cells() const {
  size_t c = 0;
  for (uint32_t p : pieces_of_site)
    c += p > 1;
  return c;
}

CellPieces cell_pieces(const SurfaceMesh& mesh, const std::vector<uint32_t>& owner,
                       const std::vector<uint32_t>& site_vertex, const std::vector<double>& distance,
                       const ProgressFn& poll) {
  const size_t n = mesh.vertex_count();
  UnionFind uf(n);
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int j = 0; j < 3; ++j) {
      if (j == 0) tick(poll, t, 0);
      const uint32_t a = mesh.triangles[3 * t + j], b = mesh.triangles[3 * t + (j + 1) % 3];
      if (owner[a] == owner[b]) uf.unite(a, b);
    }
  CellPieces c;
  c.piece.assign(n, UINT32_MAX);
  c.pieces_of_site.assign(site_vertex.size(), 0);
  std::vector<uint32_t> root_piece(n, UINT32_MAX);
  for (uint32_t v = 0; v < n; ++v) {
    tick(poll, v, 0);
    if (owner[v] == UINT32_MAX) continue;
    const uint32_t r = uf.find(v);
    if (root_piece[r] == UINT32_MAX) {
      root_piece[r] = uint32_t(c.piece_site.size());
      c.piece_site.push_back(owner[v]);
      ++c.pieces_of_site[owner[v]];
    }
    c.piece[v] = root_piece[r];
  }
  std::vector<uint32_t> farthest(c.piece_site.size(), UINT32_MAX);
  for (uint32_t v = 0; v < n; ++v) {
    const uint32_t p = c.piece[v];
    if (p == UINT32_MAX) continue;
    if (farthest[p] == UINT32_MAX || distance[v] > distance[farthest[p]]) farthest[p] = v;
  }
  for (uint32_t p = 0; p < c.piece_site.size(); ++p) {
    const uint32_t s = c.piece_site[p];
    const uint32_t home = site_vertex[s];
    if (home < n && c.piece[home] == p) continue;
    c.orphan_pieces.push_back(p);
    c.orphan_vertices.push_back(farthest[p]);
  }
  return c;
}

size_t settle_unresolved_pieces(const SurfaceMesh& mesh, std::vector<CellLabel>& labels,
                                const std::vector<uint32_t>& site_vertex,
                                const std::function<double(uint32_t, uint32_t)>& edge_length,
                                const ProgressFn& poll) {
  const size_t n = mesh.vertex_count();
  std::vector<uint32_t> owner(n);
  std::vector<double> distance(n);
  for (size_t v = 0; v < n; ++v)
    owner[v] = labels[v].site, distance[v] = labels[v].distance;
  const CellPieces pieces = cell_pieces(mesh, owner, site_vertex, distance, poll);
  if (pieces.orphan_pieces.empty()) return 0;
  std::vector<double> longest(n, 0);
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int j = 0; j < 3; ++j) {
      if (j == 0) tick(poll, t, 0);
      const uint32_t a = mesh.triangles[3 * t + j], b = mesh.triangles[3 * t + (j + 1) % 3];
      const double l = edge_length(a, b);
      longest[a] = std::max(longest[a], l);
      longest[b] = std::max(longest[b], l);
    }
  std::vector<uint8_t> proven(pieces.piece_site.size(), 0);
  for (size_t v = 0; v < n; ++v)
    if (pieces.piece[v] != UINT32_MAX && labels[v].margin() > longest[v]) proven[pieces.piece[v]] = 1;
  std::vector<uint8_t> orphan(pieces.piece_site.size(), 0);
  for (uint32_t p : pieces.orphan_pieces)
    orphan[p] = !proven[p];
  size_t moved = 0;
  for (size_t v = 0; v < n; ++v) {
    const uint32_t p = pieces.piece[v];
    if (p == UINT32_MAX || !orphan[p] || labels[v].second == UINT32_MAX) continue;
    std::swap(labels[v].site, labels[v].second);
    std::swap(labels[v].distance, labels[v].second_distance);
    ++moved;
  }
  return moved;
}

CellMesh cut_along_cells(const SurfaceMesh& mesh, const std::vector<uint32_t>& owner,
                         const std::function<double(uint32_t, uint32_t)>& crossing, const ProgressFn& poll) {
  CellMesh out;
  out.mesh.positions = mesh.positions;
  out.vertex_source.resize(mesh.vertex_count());
  for (uint32_t v = 0; v < mesh.vertex_count(); ++v)
    out.vertex_source[v] = v;
  std::unordered_map<uint64_t, uint32_t> cuts;
  auto add_vertex = [&](const Vec3& p, uint32_t source) {
    for (int k = 0; k < 3; ++k)
      out.mesh.positions.push_back(p[k]);
    out.vertex_source.push_back(source);
    return uint32_t(out.vertex_source.size() - 1);
  };
  auto cut = [&](uint32_t u, uint32_t v) {
    const uint64_t key = u < v ? (uint64_t(u) << 32 | v) : (uint64_t(v) << 32 | u);
    const auto it = cuts.find(key);
    if (it != cuts.end()) return it->second;
    // Measured from the smaller index, so both triangles of the edge find one point.
    const uint32_t a = std::min(u, v), b = std::max(u, v);
    const double t = std::clamp(crossing(a, b), 1e-3, 1 - 1e-3); // never a zero-area piece
    const Vec3 p = add(scale(1 - t, mesh.vertex(a)), scale(t, mesh.vertex(b)));
    const uint32_t id = add_vertex(p, t < 0.5 ? a : b);
    cuts.emplace(key, id);
    return id;
  };
  auto emit = [&](uint32_t a, uint32_t b, uint32_t c, uint32_t region) {
    out.mesh.triangles.insert(out.mesh.triangles.end(), {a, b, c});
    out.region.push_back(region);
  };
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    tick(poll, t, 0);
    const auto v = mesh.triangle(t);
    const uint32_t o0 = owner[v[0]], o1 = owner[v[1]], o2 = owner[v[2]];
    if (o0 == o1 && o1 == o2) {
      emit(v[0], v[1], v[2], o0);
      continue;
    }
    if (o0 != o1 && o1 != o2 && o0 != o2) {
      const Vec3 g = scale(1.0 / 3, add(add(mesh.vertex(v[0]), mesh.vertex(v[1])), mesh.vertex(v[2])));
      const uint32_t c = add_vertex(g, v[0]);
      for (int j = 0; j < 3; ++j) {
        const uint32_t a = v[j], b = v[(j + 1) % 3], z = v[(j + 2) % 3];
        const uint32_t ab = cut(a, b), za = cut(z, a);
        emit(a, ab, c, owner[a]);
        emit(a, c, za, owner[a]);
      }
      continue;
    }
    // Two cells: the lone corner `a` (its owner differs from the other two), in winding order
    // a, b, c.
    int j = o1 == o2 ? 0 : (o0 == o2 ? 1 : 2);
    const uint32_t a = v[j], b = v[(j + 1) % 3], c = v[(j + 2) % 3];
    const uint32_t ab = cut(a, b), ca = cut(c, a);
    emit(a, ab, ca, owner[a]);
    emit(ab, b, c, owner[b]);
    emit(ab, c, ca, owner[b]);
  }
  DELONE_CHECK_MESH(out.mesh, kNoDegenerateFaces, "cutting along the cells");
  return out;
}

} // namespace delone
