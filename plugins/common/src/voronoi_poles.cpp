// Normals from Voronoi poles (paper 000, Exercise 7.5) on CGAL's 3D Delaunay triangulation.
#include <delone_common/normal_estimation.hpp>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <cmath>

namespace delone {

std::vector<double> pole_normals(const std::vector<double>& xyz, const ProgressFn& progress) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_3<uint32_t, K>;
  using Cb = CGAL::Delaunay_triangulation_cell_base_3<K>;
  using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
  using Dt = CGAL::Delaunay_triangulation_3<K, Tds>;
  const size_t n = xyz.size() / 3;
  std::vector<std::pair<K::Point_3, uint32_t>> points;
  points.reserve(n);
  for (size_t i = 0; i < n; ++i)
    points.emplace_back(K::Point_3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]), uint32_t(i));
  Dt dt(points.begin(), points.end()); // spatially sorted insertion
  if (progress) progress(0.5);

  // The convex hull contains the centroid: hull facet normals point away from it.
  K::Vector_3 centroid(0, 0, 0);
  for (const auto& pi : points)
    centroid = centroid + (pi.first - CGAL::ORIGIN);
  const K::Point_3 inside = CGAL::ORIGIN + centroid / double(std::max<size_t>(n, 1));
  std::vector<double> out(3 * n, 0.0);
  std::vector<char> done(n, 0);
  std::vector<Dt::Cell_handle> cells;
  size_t visited = 0;
  for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
    const uint32_t i = v->info();
    const K::Point_3& p = v->point();
    cells.clear();
    dt.incident_cells(v, std::back_inserter(cells));
    double best = -1;
    K::Vector_3 dir(0, 0, 0), hull(0, 0, 0);
    bool on_hull = false;
    for (const auto& c : cells) {
      if (dt.is_infinite(c)) {
        // The facet opposite the infinite vertex is on the convex hull; its outward normal.
        const int inf = c->index(dt.infinite_vertex());
        const K::Point_3& a = c->vertex((inf + 1) & 3)->point();
        const K::Point_3& b = c->vertex((inf + 2) & 3)->point();
        const K::Point_3& d = c->vertex((inf + 3) & 3)->point();
        K::Vector_3 nrm = CGAL::cross_product(b - a, d - a);
        if (nrm * (a - inside) < 0) nrm = -nrm;
        const double l = std::sqrt(nrm.squared_length());
        if (l > 0) hull = hull + nrm / l;
        on_hull = true;
        continue;
      }
      const K::Point_3 centre = dt.dual(c);
      const double d2 = CGAL::squared_distance(p, centre);
      if (d2 > best) best = d2, dir = centre - p;
    }
    const K::Vector_3 chosen = on_hull ? hull : dir;
    const double l = std::sqrt(chosen.squared_length());
    if (l > 0 && std::isfinite(l) && !done[i])
      for (int k = 0; k < 3; ++k)
        out[3 * i + k] = chosen[k] / l;
    done[i] = 1;
    if (progress && ++visited % 65536 == 0) progress(0.5 + 0.5 * double(visited) / double(n));
  }
  // The triangulation merges duplicate points: a duplicate takes the normal of its twin.
  for (size_t i = 0; i < n; ++i) {
    if (done[i]) continue;
    const auto v = dt.nearest_vertex(points[i].first);
    if (v != Dt::Vertex_handle() && !dt.is_infinite(v))
      for (int k = 0; k < 3; ++k)
        out[3 * i + k] = out[3 * v->info() + k];
  }
  return out;
}

} // namespace delone
