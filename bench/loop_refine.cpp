// Writes a mesh refined `levels` times by Loop subdivision (CGAL's Subdivision_method_3): a real
// scan made near-smooth, for convergence runs whose reference must not be piecewise linear at the
// scale of the output (a flat-faceted input caps any remesher's error at O(h), not O(h^2)).
// Usage: delone_bench_loop_refine IN OUT LEVELS
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/subdivision_method_3.h>

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  using Mesh = CGAL::Surface_mesh<CGAL::Exact_predicates_inexact_constructions_kernel::Point_3>;
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s IN OUT LEVELS\n", argv[0]);
    return 2;
  }
  Mesh m;
  if (!CGAL::Polygon_mesh_processing::IO::read_polygon_mesh(argv[1], m) || !CGAL::is_triangle_mesh(m)) {
    std::fprintf(stderr, "%s: not a triangle mesh\n", argv[1]);
    return 1;
  }
  CGAL::Subdivision_method_3::Loop_subdivision(m, CGAL::parameters::number_of_iterations(std::stoi(argv[3])));
  if (!CGAL::IO::write_polygon_mesh(argv[2], m, CGAL::parameters::stream_precision(17))) {
    std::fprintf(stderr, "%s: cannot write\n", argv[2]);
    return 1;
  }
  std::printf("%zu vertices, %zu triangles\n", m.number_of_vertices(), m.number_of_faces());
  return 0;
}
