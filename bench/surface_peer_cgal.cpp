// CGAL's Mesh_3 as the peer for surface.mesh: Polyhedral_mesh_domain_3, facet criteria only
// (angle, size, distance; no cell criteria, no optimisers) and the manifold criterion,
// sequential or parallel (TBB). Writes the surface (OFF) for measure.hausdorff.
// With `features`: Polyhedral_mesh_domain_with_features_3 with detect_features(60) and
// edge_size = SIZE (protecting balls on the creases), sequential.
// Usage: delone_bench_surface_cgal MESH.off ANGLE SIZE DISTANCE OUT.off [parallel|features]
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_polyhedron_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polyhedral_mesh_domain_3.h>
#include <CGAL/Polyhedral_mesh_domain_with_features_3.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/facets_in_complex_3_to_triangle_mesh.h>
#include <CGAL/make_mesh_3.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Polyhedron = CGAL::Polyhedron_3<K>;
using Domain = CGAL::Polyhedral_mesh_domain_3<Polyhedron, K>;

// Writes the surface of a Mesh_3 complex (OFF, all digits) and prints the timing line.
template <class C3t3> int report(const C3t3& c3t3, double seconds, const char* peer, const char* out) {
  Polyhedron surface;
  CGAL::facets_in_complex_3_to_triangle_mesh(c3t3, surface);
  CGAL::IO::write_polygon_mesh(out, surface, CGAL::parameters::stream_precision(17));
  std::printf("{\"peer\": \"%s\", \"seconds\": %.3f, \"vertices\": %zu, \"triangles\": %zu}\n", peer, seconds,
              surface.size_of_vertices(), surface.size_of_facets());
  return 0;
}

template <class Tag>
int mesh(const Polyhedron& poly, double angle, double size, double distance, const char* out) {
  using Tr = typename CGAL::Mesh_triangulation_3<Domain, CGAL::Default, Tag>::type;
  using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
  using Criteria = CGAL::Mesh_criteria_3<Tr>;
  namespace params = CGAL::parameters;
  const auto t0 = std::chrono::steady_clock::now();
  Domain domain(poly);
  Criteria criteria(params::facet_angle = angle, params::facet_size = size,
                    params::facet_distance = distance);
  C3t3 c3t3 =
      CGAL::make_mesh_3<C3t3>(domain, criteria, params::no_perturb(), params::no_exude(), params::manifold());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report(c3t3, seconds,
                std::is_same<Tag, CGAL::Sequential_tag>::value ? "CGAL Mesh_3 sequential"
                                                               : "CGAL Mesh_3 parallel",
                out);
}

int mesh_with_features(const char* path, double angle, double size, double distance, const char* out) {
  using FPolyhedron = CGAL::Mesh_polyhedron_3<K>::type;
  using FDomain = CGAL::Polyhedral_mesh_domain_with_features_3<K>;
  using Tr = CGAL::Mesh_triangulation_3<FDomain, CGAL::Default, CGAL::Sequential_tag>::type;
  using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr, FDomain::Corner_index, FDomain::Curve_index>;
  using Criteria = CGAL::Mesh_criteria_3<Tr>;
  namespace params = CGAL::parameters;
  FPolyhedron poly;
  if (!CGAL::IO::read_polygon_mesh(path, poly) || !CGAL::is_triangle_mesh(poly)) {
    std::fprintf(stderr, "cannot read a triangle mesh from %s\n", path);
    return 1;
  }
  const auto t0 = std::chrono::steady_clock::now();
  FDomain domain(poly);
  domain.detect_features(60);
  Criteria criteria(params::edge_size = size, params::facet_angle = angle, params::facet_size = size,
                    params::facet_distance = distance);
  C3t3 c3t3 =
      CGAL::make_mesh_3<C3t3>(domain, criteria, params::no_perturb(), params::no_exude(), params::manifold());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report(c3t3, seconds, "CGAL Mesh_3 with features", out);
}

int main(int argc, char** argv) {
  if (argc < 6) {
    std::fprintf(stderr, "usage: %s MESH.off ANGLE SIZE DISTANCE OUT.off [parallel|features]\n", argv[0]);
    return 2;
  }
  const double angle = std::stod(argv[2]), size = std::stod(argv[3]), distance = std::stod(argv[4]);
  if (argc > 6 && std::string(argv[6]) == "features")
    return mesh_with_features(argv[1], angle, size, distance, argv[5]);
  Polyhedron poly;
  if (!CGAL::IO::read_polygon_mesh(argv[1], poly) || !CGAL::is_triangle_mesh(poly)) {
    std::fprintf(stderr, "cannot read a triangle mesh from %s\n", argv[1]);
    return 1;
  }
#ifdef CGAL_LINKED_WITH_TBB
  if (argc > 6 && std::string(argv[6]) == "parallel")
    return mesh<CGAL::Parallel_tag>(poly, angle, size, distance, argv[5]);
#endif
  return mesh<CGAL::Sequential_tag>(poly, angle, size, distance, argv[5]);
}
