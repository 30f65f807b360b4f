#include <delone_common/voronoi_cells.hpp>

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

std::vector<uint32_t> labelle_shewchuk_cells(const SurfaceMesh& mesh, const std::vector<Vec3>& sites,
                                             const std::vector<MetricTensor>& tensors,
                                             std::vector<double>* distances) {
  const size_t n = mesh.vertex_count(), ns = sites.size();
  std::vector<uint32_t> owner(n, UINT32_MAX);
  if (distances) distances->assign(n, std::numeric_limits<double>::infinity());
  if (ns == 0) return owner;
  double lambda = std::numeric_limits<double>::infinity();
  for (const MetricTensor& m : tensors)
    lambda = std::min(lambda, smallest_eigenvalue(m));
  if (!(lambda > 0)) lambda = 0;
  std::vector<double> xyz(3 * ns);
  for (size_t s = 0; s < ns; ++s)
    for (int k = 0; k < 3; ++k)
      xyz[3 * s + k] = sites[s][k];
  const PointIndex index(xyz);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 512), [&](const tbb::blocked_range<size_t>& r) {
    std::vector<uint32_t> idx;
    std::vector<double> d2;
    for (size_t v = r.begin(); v != r.end(); ++v) {
      const Vec3 x = mesh.vertex(v);
      // More Euclidean neighbours until the k-th is too far for its tensor distance to win:
      // d_s(x) >= sqrt(lambda) |x - p_s| for every s.
      size_t k = std::min<size_t>(16, ns);
      for (;;) {
        idx.resize(k);
        d2.resize(k);
        const size_t found = index.knn(x.data(), k, idx.data(), d2.data());
        double best = std::numeric_limits<double>::infinity();
        uint32_t who = UINT32_MAX;
        for (size_t i = 0; i < found; ++i) {
          const double d = quadratic_form(tensors[idx[i]], sub(x, sites[idx[i]]));
          if (d < best || (d == best && idx[i] < who)) best = d, who = idx[i];
        }
        const bool exhausted = found < k || k == ns;
        if (exhausted || lambda * d2[found - 1] > best) {
          owner[v] = who;
          if (distances) (*distances)[v] = std::sqrt(std::max(0.0, best));
          break;
        }
        k = std::min(ns, 4 * k);
      }
    }
  });
  return owner;
}

size_t CellPieces::orphan_cells() const {
  size_t c = 0;
  for (uint32_t p : pieces_of_site)
    c += p > 1;
  return c;
}

CellPieces cell_pieces(const SurfaceMesh& mesh, const std::vector<uint32_t>& owner,
                       const std::vector<uint32_t>& site_vertex, const std::vector<double>& distance) {
  const size_t n = mesh.vertex_count();
  UnionFind uf(n);
  for (size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int j = 0; j < 3; ++j) {
      const uint32_t a = mesh.triangles[3 * t + j], b = mesh.triangles[3 * t + (j + 1) % 3];
      if (owner[a] == owner[b]) uf.unite(a, b);
    }
  CellPieces c;
  c.piece.assign(n, UINT32_MAX);
  c.pieces_of_site.assign(site_vertex.size(), 0);
  std::vector<uint32_t> root_piece(n, UINT32_MAX);
  for (uint32_t v = 0; v < n; ++v) {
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

CellMesh cut_along_cells(const SurfaceMesh& mesh, const std::vector<uint32_t>& owner,
                         const std::function<double(uint32_t, uint32_t)>& crossing) {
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
    const double t = std::clamp(crossing(a, b), 0.02, 0.98);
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
  return out;
}

} // namespace delone
