// The CGAL peers of remesh.enet, each tuned to a target vertex count:
//  isotropic: PMP::isotropic_remeshing (3 iterations; sharp edges above 60 degrees protected as
//             constraints that may be split), target edge length searched;
//  mesh3:     Mesh_3 on Polyhedral_mesh_domain_3, facet criteria only (angle 30, size s,
//             distance s / 10, manifold; no cell criteria, no optimisers), s searched;
//  mesh3-parallel: the same with TBB.
// The length/size is adjusted from the previous run's count (n ~ 1 / length^2) until within 2
// percent (at most 6 runs); the time printed is that of the last run alone, which writes OUT.off.
// Usage: delone_bench_remesh_cgal MESH.off isotropic|mesh3|mesh3-parallel TARGET OUT.off [REPEATS]
//        [PARAMETER] (a length/size found before: no search, for interleaved timings)
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polyhedral_mesh_domain_3.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/facets_in_complex_3_to_triangle_mesh.h>
#include <CGAL/make_mesh_3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<K::Point_3>;
using Polyhedron = CGAL::Polyhedron_3<K>;
using Domain = CGAL::Polyhedral_mesh_domain_3<Polyhedron, K>;
namespace PMP = CGAL::Polygon_mesh_processing;
namespace params = CGAL::parameters;

struct Run {
  double seconds = 0;
  size_t vertices = 0;
};

Run isotropic(const SurfaceMesh& input, double length, const char* out) {
  SurfaceMesh m = input;
  const auto t0 = std::chrono::steady_clock::now();
  auto eif = m.add_property_map<SurfaceMesh::Edge_index, bool>("e:sharp", false).first;
  PMP::detect_sharp_edges(m, 60, eif);
  PMP::isotropic_remeshing(
      faces(m), length, m,
      params::number_of_iterations(3).edge_is_constrained_map(eif).protect_constraints(false));
  Run r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.vertices = m.number_of_vertices();
  if (out) CGAL::IO::write_polygon_mesh(out, m, params::stream_precision(17));
  return r;
}

template <class Tag> Run mesh3(const Polyhedron& poly, double size, const char* out) {
  using Tr = typename CGAL::Mesh_triangulation_3<Domain, CGAL::Default, Tag>::type;
  using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
  using Criteria = CGAL::Mesh_criteria_3<Tr>;
  const auto t0 = std::chrono::steady_clock::now();
  Domain domain(poly);
  Criteria criteria(params::facet_angle = 30, params::facet_size = size, params::facet_distance = size / 10);
  C3t3 c3t3 =
      CGAL::make_mesh_3<C3t3>(domain, criteria, params::no_perturb(), params::no_exude(), params::manifold());
  Run r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Polyhedron surface;
  CGAL::facets_in_complex_3_to_triangle_mesh(c3t3, surface);
  r.vertices = surface.size_of_vertices();
  if (out) CGAL::IO::write_polygon_mesh(out, surface, params::stream_precision(17));
  return r;
}

int main(int argc, char** argv) {
  if (argc < 5 || argc > 7) {
    std::fprintf(stderr,
                 "usage: %s MESH.off isotropic|mesh3|mesh3-parallel TARGET OUT.off [REPEATS] [PARAMETER]\n",
                 argv[0]);
    return 2;
  }
  const std::string mode = argv[2];
  const double target = std::stod(argv[3]);
  SurfaceMesh sm;
  Polyhedron poly;
  // Only the structure the mode uses stays in memory (peak memory is measured too).
  if (!CGAL::IO::read_polygon_mesh(argv[1], sm) || !CGAL::is_triangle_mesh(sm)) {
    std::fprintf(stderr, "cannot read a triangle mesh from %s\n", argv[1]);
    return 1;
  }
  // First guess: an equilateral triangulation of the area with `target` vertices.
  const double area = PMP::area(sm);
  if (mode != "isotropic") {
    sm = SurfaceMesh();
    if (!CGAL::IO::read_polygon_mesh(argv[1], poly)) {
      std::fprintf(stderr, "cannot read a triangle mesh from %s\n", argv[1]);
      return 1;
    }
  }
  double length = std::sqrt(area / (0.866 * target));
  auto once = [&](double l, const char* out) -> Run {
    if (mode == "isotropic") return isotropic(sm, l, out);
#ifdef CGAL_LINKED_WITH_TBB
    if (mode == "mesh3-parallel") return mesh3<CGAL::Parallel_tag>(poly, l, out);
#endif
    return mesh3<CGAL::Sequential_tag>(poly, l, out);
  };
  if (mode != "isotropic") length *= 0.6; // a size bound is a ball radius, above the edge length
  Run r;
  if (argc == 7) length = std::stod(argv[6]);
  for (int i = 0; i < 6 && argc < 7; ++i) {
    r = once(length, nullptr);
    if (std::abs(double(r.vertices) - target) <= 0.02 * target) break;
    length *= std::sqrt(double(r.vertices) / target);
  }
  // The timed runs at the size found: the median of REPEATS (default 1), and the fastest.
  const int repeats = argc >= 6 ? std::max(1, std::atoi(argv[5])) : 1;
  std::vector<double> seconds;
  for (int i = 0; i < repeats; ++i) {
    r = once(length, argv[4]);
    seconds.push_back(r.seconds);
  }
  std::sort(seconds.begin(), seconds.end());
  std::printf("{\"peer\": \"%s\", \"seconds\": %.3f, \"fastest\": %.3f, \"runs\": %d, \"vertices\": %zu, "
              "\"parameter\": %.6g}\n",
              mode.c_str(), seconds[seconds.size() / 2], seconds.front(), repeats, r.vertices, length);
  return 0;
}
