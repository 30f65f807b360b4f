#include <delone_common/convex_cell.hpp>
#include <delone_common/morton_order.hpp>
#include <delone_common/voronoi_covariance.hpp>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <Eigen/Dense>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <numeric>

namespace delone {
namespace {

using Vec = Eigen::Vector3d;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

Vec point(const std::vector<double>& xyz, size_t i) {
  return Vec(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
}

// The sites whose cells are measured: a point each, with its power weight (0 for Voronoi
// cells) and the site standing for it (duplicates share one).
struct Sites {
  std::vector<Vec> centre;
  std::vector<double> weight;
  std::vector<uint32_t> of_point;
};

// Voronoi sites: the points themselves (equal points share one site once the triangulation
// has met them; see voronoi_cells).
Sites point_sites(const std::vector<double>& xyz) {
  const size_t n = xyz.size() / 3;
  Sites s;
  s.centre.resize(n);
  for (size_t i = 0; i < n; ++i)
    s.centre[i] = point(xyz, i);
  s.weight.assign(n, 0.0);
  s.of_point.resize(n);
  std::iota(s.of_point.begin(), s.of_point.end(), 0u);
  return s;
}

// Distance-to-measure sites: each point's barycentre b of its k nearest points (itself
// included) with weight the mean squared distance to b, so that the squared distance to the
// measure is, near the point, |x - b|^2 + weight (paper 000, section 11.2, witnessed by the
// data points).
Sites measure_sites(const std::vector<double>& xyz, const PointIndex& index, size_t k) {
  const size_t n = xyz.size() / 3;
  k = std::min(k, n);
  Sites s;
  s.centre.resize(n);
  s.weight.resize(n);
  s.of_point.resize(n);
  std::iota(s.of_point.begin(), s.of_point.end(), 0u);
  const std::vector<uint32_t> order = morton_order(xyz); // queries near each other in turn
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
    std::vector<uint32_t> nb(k);
    std::vector<double> d2(k);
    for (size_t o = r.begin(); o != r.end(); ++o) {
      const size_t i = order[o];
      const size_t found = index.knn(&xyz[3 * i], k, nb.data(), d2.data());
      Vec b = Vec::Zero();
      for (size_t j = 0; j < found; ++j)
        b += point(xyz, nb[j]);
      b /= double(found);
      double w = 0;
      for (size_t j = 0; j < found; ++j)
        w += (point(xyz, nb[j]) - b).squaredNorm();
      s.centre[i] = b;
      s.weight[i] = w / double(found);
    }
  });
  return s;
}

// Each site's neighbours in a triangulation of dimension below 3 (flat or collinear sets) as
// CSR rows: the edges, read once.
struct Adjacency {
  std::vector<uint32_t> start, neighbour;
};

template <class Triangulation> Adjacency adjacency_of(const Triangulation& t, size_t sites) {
  Adjacency a;
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  if (t.dimension() >= 1)
    for (auto e = t.finite_edges_begin(); e != t.finite_edges_end(); ++e) {
      const uint32_t i = e->first->vertex(e->second)->info(), j = e->first->vertex(e->third)->info();
      pairs.emplace_back(i, j);
      pairs.emplace_back(j, i);
    }
  std::sort(pairs.begin(), pairs.end());
  a.start.assign(sites + 1, 0);
  for (const auto& p : pairs)
    ++a.start[p.first + 1];
  std::partial_sum(a.start.begin(), a.start.end(), a.start.begin());
  a.neighbour.resize(pairs.size());
  for (size_t e = 0; e < pairs.size(); ++e)
    a.neighbour[e] = pairs[e].second;
  return a;
}

// Per-thread marks of the cells and sites a walk has met, by generation, so that a walk
// costs its own size and not a clearing of the marks.
struct WalkMarks {
  std::vector<uint32_t> cell, site;
  uint32_t generation = 0;
  void next(size_t cells, size_t sites) {
    if (cell.size() < cells) cell.resize(cells, 0);
    if (site.size() < sites) site.resize(sites, 0);
    if (++generation == 0) { // wrapped: start the marks again
      std::fill(cell.begin(), cell.end(), 0);
      std::fill(site.begin(), site.end(), 0);
      generation = 1;
    }
  }
};

// The neighbours of every site of a triangulation, read concurrently: in dimension 3 by a walk
// over the cells around the site's vertex that only reads the triangulation (CGAL's own
// incident-vertex queries mark cells, so they cannot run in parallel); the cells are numbered
// first, for the walk's marks.
template <class Triangulation> class Neighbours {
public:
  using Vertex = typename Triangulation::Vertex_handle;
  using Cell = typename Triangulation::Cell_handle;
  Neighbours(Triangulation& t, size_t sites) : t_(t), vertex_(sites) {
    for (auto v = t.finite_vertices_begin(); v != t.finite_vertices_end(); ++v) {
      vertex_[v->info()] = v;
      order_.push_back(v->info());
    }
    for (uint32_t i = 0; i < sites; ++i)
      if (vertex_[i] == Vertex()) order_.push_back(i);
    if (t.dimension() < 3) flat_ = adjacency_of(t, sites);
    for (auto c = t.cells_begin(); c != t.cells_end(); ++c)
      c->info() = uint32_t(cells_++);
  }
  // False for a site with no vertex (hidden in a power diagram).
  bool of(size_t site, std::vector<uint32_t>& out, std::vector<Cell>& cells, WalkMarks& marks) const {
    out.clear();
    const Vertex v = vertex_[site];
    if (v == Vertex()) return false;
    if (t_.dimension() < 3) {
      out.assign(flat_.neighbour.begin() + flat_.start[site],
                 flat_.neighbour.begin() + flat_.start[site + 1]);
      return true;
    }
    marks.next(cells_, vertex_.size());
    const uint32_t g = marks.generation;
    cells.assign(1, v->cell());
    marks.cell[v->cell()->info()] = g;
    for (size_t c = 0; c < cells.size(); ++c) {
      const Cell ch = cells[c];
      const int iv = ch->index(v);
      for (int j = 0; j < 4; ++j) {
        if (j == iv) continue;
        const Vertex w = ch->vertex(j);
        if (!t_.is_infinite(w) && marks.site[w->info()] != g) {
          marks.site[w->info()] = g;
          out.push_back(w->info());
        }
        const Cell next = ch->neighbor(j); // across a facet through v
        if (marks.cell[next->info()] != g) {
          marks.cell[next->info()] = g;
          cells.push_back(next);
        }
      }
    }
    return true;
  }
  // The sites in the order the triangulation stores their vertices (CGAL inserts them along a
  // Hilbert curve: neighbouring sites share cells and neighbours in cache), then the hidden.
  const std::vector<uint32_t>& order() const { return order_; }

private:
  const Triangulation& t_;
  std::vector<Vertex> vertex_;
  std::vector<uint32_t> order_;
  Adjacency flat_;
  size_t cells_ = 0;
};

// The covariance of site i's cell within its ball (radius^2 = R^2 - weight), about the site:
// the ball as CGAL's icosahedron, cut by the power bisector of each neighbour, nearest first.
struct CellScratch {
  ConvexCell cell;
  std::vector<uint32_t> neighbours;
  std::vector<std::pair<double, uint32_t>> near;
};

Eigen::Matrix3d cell_covariance(const Sites& s, const std::vector<uint32_t>& neighbours, size_t i,
                                double offset, CellScratch& scratch, bool& failed) {
  failed = false;
  const double r2 = offset * offset - s.weight[i];
  if (!(r2 > 0)) return Eigen::Matrix3d::Zero();
  auto& near = scratch.near;
  near.clear();
  for (const uint32_t j : neighbours)
    near.emplace_back((s.centre[j] - s.centre[i]).squaredNorm(), j);
  std::sort(near.begin(), near.end());
  // A cube holding the icosahedron is cut by the neighbours first (a few corners each), then
  // by the icosahedron, whose planes only trim the ends of the cell that is left.
  ConvexCell& cell = scratch.cell;
  const double radius = std::sqrt(r2);
  cell.reset_to_box(Vec::Zero(), 1.1 * radius);
  for (const auto& [d2, j] : near) {
    // |y|^2 + w_i <= |y - e|^2 + w_j, with y = x - c_i and e = c_j - c_i.
    cell.clip(s.centre[j] - s.centre[i], 0.5 * (d2 + s.weight[j] - s.weight[i]));
    if (cell.empty()) break;
  }
  cell.clip_to_icosahedron(Vec::Zero(), radius);
  failed = cell.failed();
  return cell.covariance_about(Vec::Zero());
}

struct CellCovariances {
  std::vector<Eigen::Matrix3d> cov;
  size_t failed = 0, hidden = 0;
};

template <class Triangulation>
CellCovariances measure_cells(Triangulation& t, const Sites& s, double offset, const ProgressFn& progress) {
  // Collinear sites: their cells are slabs of the ball, with no principal axis (the
  // icosahedron's section only makes one up).
  if (t.dimension() < 2)
    return {std::vector<Eigen::Matrix3d>(s.centre.size(), Eigen::Matrix3d::Zero()), 0, 0};
  const Neighbours<Triangulation> neighbours(t, s.centre.size());
  CellCovariances out;
  out.cov.resize(s.centre.size());
  std::atomic<size_t> failed{0}, hidden{0};
  const std::vector<uint32_t>& order = neighbours.order();
  struct Scratch {
    CellScratch cell;
    std::vector<typename Triangulation::Cell_handle> cells;
    WalkMarks marks;
  };
  tbb::enumerable_thread_specific<Scratch> scratches;
  parallel_for_polled(s.centre.size(), 2048, progress, 0.5, [&](const tbb::blocked_range<size_t>& r) {
    Scratch& local = scratches.local();
    CellScratch& scratch = local.cell;
    for (size_t o = r.begin(); o != r.end(); ++o) {
      const size_t i = order[o];
      bool broke = false;
      if (!neighbours.of(i, scratch.neighbours, local.cells, local.marks) ||
          !(offset * offset > s.weight[i])) {
        ++hidden;
        out.cov[i].setZero();
        continue;
      }
      out.cov[i] = cell_covariance(s, scratch.neighbours, i, offset, scratch, broke);
      if (broke) ++failed, out.cov[i].setZero();
    }
  });
  out.failed = failed;
  out.hidden = hidden;
  return out;
}

// The bounding box the concurrent triangulation's locks are laid over.
// Padded, so that a flat or collinear set does not give the grid a zero extent to divide by.
CGAL::Bbox_3 bounding_box(const Sites& s) {
  Vec lo = Vec::Constant(std::numeric_limits<double>::max()), hi = -lo;
  for (const Vec& c : s.centre)
    lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
  if (s.centre.empty()) lo = hi = Vec::Zero();
  const double pad = 1e-3 * (hi - lo).maxCoeff() + 1e-9 * std::max(lo.cwiseAbs().maxCoeff(), 1.0);
  return CGAL::Bbox_3(lo[0] - pad, lo[1] - pad, lo[2] - pad, hi[0] + pad, hi[1] + pad, hi[2] + pad);
}

// The Voronoi cells of the sites, from CGAL's Delaunay triangulation built concurrently.
CellCovariances voronoi_cells(Sites& s, const double& offset, const std::function<void()>& alongside,
                              const ProgressFn& progress) {
  using Vb = CGAL::Triangulation_vertex_base_with_info_3<uint32_t, K>;
  using Cb =
      CGAL::Triangulation_cell_base_with_info_3<uint32_t, K, CGAL::Delaunay_triangulation_cell_base_3<K>>;
  using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb, CGAL::Parallel_tag>;
  using Dt = CGAL::Delaunay_triangulation_3<K, Tds>;
  std::vector<std::pair<K::Point_3, uint32_t>> pts;
  pts.reserve(s.centre.size());
  for (uint32_t i = 0; i < s.centre.size(); ++i)
    pts.emplace_back(K::Point_3(s.centre[i][0], s.centre[i][1], s.centre[i][2]), i);
  typename Dt::Lock_data_structure locks(bounding_box(s), 50);
  Dt dt(&locks);
  // Spatially sorted and inserted in parallel, which leaves a core part idle: `alongside`
  // runs meanwhile.
  tbb::parallel_invoke([&] { dt.insert(pts.begin(), pts.end()); }, alongside);
  // The triangulation keeps one vertex of equal points (the last one's index): the others
  // measure its cell.
  if (dt.number_of_vertices() < s.centre.size()) {
    std::vector<uint8_t> has_vertex(s.centre.size(), 0);
    for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v)
      has_vertex[v->info()] = 1;
    for (size_t i = 0; i < s.centre.size(); ++i)
      if (!has_vertex[i]) s.of_point[i] = dt.nearest_vertex(pts[i].first)->info();
  }
  if (progress) progress(0.5);
  CellCovariances cells = measure_cells(dt, s, offset, progress);
  cells.hidden = 0; // equal points are not hidden sites
  return cells;
}

// The power cells of weighted sites, from CGAL's regular triangulation built concurrently.
CellCovariances power_cells(const Sites& s, const double& offset, const std::function<void()>& alongside,
                            const ProgressFn& progress) {
  using Vb =
      CGAL::Triangulation_vertex_base_with_info_3<uint32_t, K, CGAL::Regular_triangulation_vertex_base_3<K>>;
  using Cb =
      CGAL::Triangulation_cell_base_with_info_3<uint32_t, K, CGAL::Regular_triangulation_cell_base_3<K>>;
  using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb, CGAL::Parallel_tag>;
  using Rt = CGAL::Regular_triangulation_3<K, Tds>;
  // CGAL's power distance is |x - c|^2 - w: the weight is the largest spread minus the
  // site's (adding a constant to every weight leaves the diagram unchanged).
  const double top = s.weight.empty() ? 0 : *std::max_element(s.weight.begin(), s.weight.end());
  std::vector<std::pair<K::Weighted_point_3, uint32_t>> pts;
  pts.reserve(s.centre.size());
  for (uint32_t i = 0; i < s.centre.size(); ++i)
    pts.emplace_back(
        K::Weighted_point_3(K::Point_3(s.centre[i][0], s.centre[i][1], s.centre[i][2]), top - s.weight[i]),
        i);
  typename Rt::Lock_data_structure locks(bounding_box(s), 50);
  Rt rt(&locks);
  tbb::parallel_invoke([&] { rt.insert(pts.begin(), pts.end()); }, alongside);
  if (progress) progress(0.5);
  return measure_cells(rt, s, offset, progress);
}

// The normal of point i: the principal axis of the cells' covariances summed over the points
// within the convolution radius.
void principal_axis(size_t i, const std::vector<Eigen::Matrix3d>& cov, const Sites& sites,
                    const std::vector<double>& xyz, const PointIndex& index, const VcmOptions& options,
                    std::vector<std::pair<uint32_t, double>>& found, std::vector<double>& normals) {
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  if (options.convolution_radius > 0) {
    index.within(&xyz[3 * i], options.convolution_radius, found);
    for (const auto& f : found)
      c += cov[sites.of_point[f.first]];
  } else {
    c = cov[sites.of_point[i]];
  }
  if (!(c.trace() > 0)) return;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(c);
  const Vec nrm = es.eigenvectors().col(2); // the principal axis: cells are long across the surface
  if (!nrm.allFinite()) return;
  for (int d = 0; d < 3; ++d)
    normals[3 * i + d] = nrm[d];
}

} // namespace

double average_spacing(const std::vector<double>& xyz, const PointIndex& index, size_t k) {
  const size_t n = xyz.size() / 3;
  if (n < 2) return 0;
  // The point and its k nearest others, the point's zero distance counted (as CGAL does), each
  // place counted once: equal points (a mesh's split seams) do not shrink the spacing. Copies
  // take query slots: then the query is made again, wider.
  const size_t narrow = std::min(k + 1, n), wide = std::min(2 * k + 10, n);
  std::vector<double> mean(n);
  const std::vector<uint32_t> order = morton_order(xyz); // queries near each other in turn
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& r) {
    std::vector<uint32_t> nb(wide);
    std::vector<double> d2(wide);
    for (size_t o = r.begin(); o != r.end(); ++o) {
      const size_t i = order[o];
      double sum = 0;
      size_t taken = 0;
      for (const size_t query : {narrow, wide}) {
        const size_t found = index.knn(&xyz[3 * i], query, nb.data(), d2.data());
        sum = 0, taken = 0;
        for (size_t j = 0; j < found && taken < k; ++j) {
          // Equal points are equally far: only the neighbours just before can be copies.
          bool copy = j > 0 && d2[j] == 0;
          for (size_t b = j; b-- > 0 && !copy && d2[b] == d2[j];)
            copy = std::equal(&xyz[3 * nb[b]], &xyz[3 * nb[b] + 3], &xyz[3 * nb[j]]);
          if (!copy && j > 0) sum += std::sqrt(d2[j]), ++taken;
        }
        if (taken == k || found < query) break;
      }
      mean[i] = sum / double(taken + 1);
    }
  });
  return std::accumulate(mean.begin(), mean.end(), 0.0) / double(n);
}

VcmNormals vcm_normals(const std::vector<double>& xyz, const VcmOptions& options,
                       const ProgressFn& progress) {
  const size_t n = xyz.size() / 3;
  VcmNormals out;
  out.normals.assign(3 * n, 0.0);
  if (n == 0) return out;
  // The measure's sites need the neighbours first; the points' cells need them only for the
  // radii and the convolution, so their tree is built while the triangulation is.
  std::unique_ptr<PointIndex> index;
  if (options.dtm_neighbours > 0) index = std::make_unique<PointIndex>(xyz);
  Sites sites =
      options.dtm_neighbours > 0 ? measure_sites(xyz, *index, options.dtm_neighbours) : point_sites(xyz);
  VcmOptions radii = options;
  const auto resolve = [&] {
    if (!index) index = std::make_unique<PointIndex>(xyz);
    if (!options.in_average_spacings) return;
    out.average_spacing = average_spacing(xyz, *index, 6);
    radii.offset_radius *= out.average_spacing;
    radii.convolution_radius *= out.average_spacing;
  };
  const CellCovariances cells = options.dtm_neighbours > 0
                                    ? power_cells(sites, radii.offset_radius, resolve, progress)
                                    : voronoi_cells(sites, radii.offset_radius, resolve, progress);
  out.offset_radius = radii.offset_radius;
  out.convolution_radius = radii.convolution_radius;
  out.failed_cells = cells.failed;
  out.hidden_sites = options.dtm_neighbours > 0 ? cells.hidden : 0;
  const std::vector<Eigen::Matrix3d>& cov = cells.cov;
  if (progress) progress(0.8);
  const std::vector<uint32_t> order = morton_order(xyz);
  parallel_for_polled(n, 512, progress, 0.8, [&](const tbb::blocked_range<size_t>& r) {
    std::vector<std::pair<uint32_t, double>> found;
    for (size_t o = r.begin(); o != r.end(); ++o)
      principal_axis(order[o], cov, sites, xyz, *index, radii, found, out.normals);
  });
  return out;
}

} // namespace delone
