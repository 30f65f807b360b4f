// mesh.repair's algorithm against CGAL Polygon Mesh Processing's soup repair on the same
// soup, in one process: repair_polygon_soup, orient_polygon_soup, polygon_soup_to_polygon_mesh
// and duplicate_non_manifold_vertices. Usage: delone_bench_repair_cgal IN [--soup] [REPEATS]
// (--soup first splits every triangle off with its own three corners, as STL stores meshes).
#include <delone/delone.hpp>
#include <delone_common/mesh_repair.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace PMP = CGAL::Polygon_mesh_processing;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s IN [--soup] [REPEATS]\n", argv[0]);
    return 2;
  }
  const bool make_soup = argc > 2 && std::string(argv[2]) == "--soup";
  const int repeats = argc > 2 + make_soup ? std::stoi(argv[2 + make_soup]) : 3;
  const delone::Mesh in = delone::Mesh::read(argv[1]);
  delone::SurfaceMesh soup{in.positions(), in.triangles()};
  if (make_soup) {
    delone::SurfaceMesh s;
    for (uint32_t v : soup.triangles) {
      s.triangles.push_back(static_cast<uint32_t>(s.vertex_count()));
      for (int k = 0; k < 3; ++k)
        s.positions.push_back(soup.positions[3 * v + k]);
    }
    soup = std::move(s);
  }
  auto now = [] { return std::chrono::steady_clock::now(); };
  auto seconds = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  std::vector<double> ours, theirs;
  delone::RepairedMesh r;
  size_t cgal_vertices = 0, cgal_faces = 0, cgal_split = 0;
  bool cgal_oriented = false;
  for (int i = 0; i < repeats; ++i) {
    auto t0 = now();
    r = delone::repair_mesh(soup, {});
    ours.push_back(seconds(t0, now()));

    std::vector<K::Point_3> points(soup.vertex_count());
    for (size_t v = 0; v < points.size(); ++v)
      points[v] = K::Point_3(soup.positions[3 * v], soup.positions[3 * v + 1], soup.positions[3 * v + 2]);
    std::vector<std::array<std::size_t, 3>> polygons(soup.triangle_count());
    for (size_t t = 0; t < polygons.size(); ++t)
      polygons[t] = {soup.triangles[3 * t], soup.triangles[3 * t + 1], soup.triangles[3 * t + 2]};
    t0 = now(); // the copy into CGAL's types is not timed
    PMP::repair_polygon_soup(points, polygons);
    cgal_oriented = PMP::orient_polygon_soup(points, polygons);
    CGAL::Surface_mesh<K::Point_3> mesh;
    PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
    std::vector<std::vector<CGAL::Surface_mesh<K::Point_3>::Vertex_index>> copies;
    cgal_split = PMP::duplicate_non_manifold_vertices(
        mesh, CGAL::parameters::output_iterator(std::back_inserter(copies)));
    theirs.push_back(seconds(t0, now()));
    cgal_vertices = mesh.number_of_vertices(), cgal_faces = mesh.number_of_faces();
  }
  std::sort(ours.begin(), ours.end());
  std::sort(theirs.begin(), theirs.end());
  const double a = ours[ours.size() / 2], b = theirs[theirs.size() / 2];
  std::printf("input: %zu vertices, %zu triangles%s\n", soup.vertex_count(), soup.triangle_count(),
              make_soup ? " (soup)" : "");
  std::printf(
      "delone repair_mesh: %.3f s (median of %d); %zu vertices, %zu triangles; welded %zu, repeated %zu, "
      "zero-area %zu, duplicates %zu, non-manifold edges %zu, split %zu, flipped %zu\n",
      a, repeats, r.mesh.vertex_count(), r.mesh.triangle_count(), r.counts.welded_vertices,
      r.counts.repeated_vertex_faces, r.counts.zero_area_faces, r.counts.duplicate_faces,
      r.counts.non_manifold_edges, r.counts.split_vertices, r.counts.flipped_faces);
  std::printf("cgal pmp soup repair: %.3f s (median of %d); %zu vertices, %zu triangles; oriented %s, "
              "non-manifold vertices duplicated %zu\n",
              b, repeats, cgal_vertices, cgal_faces, cgal_oriented ? "yes" : "no (points duplicated)",
              cgal_split);
  std::printf("ratio: delone is %.2fx faster\n", b / a);
  return 0;
}
