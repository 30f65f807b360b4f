// CGAL's implicit-surface meshing as the peer for surface.mesh's implicit domain: Mesh_3 on a
// Labeled_mesh_domain_3::create_implicit_mesh_domain (facet criteria only, manifold, no
// optimisers) and the older 2D Surface_mesher (make_surface_mesh, Manifold_tag), on the same
// functions as Delone's named surfaces. Writes the surface (OFF) for measure.hausdorff.
// Usage: delone_bench_surface_implicit_cgal sphere|torus|ellipsoid|genus3 mesh3|surface_mesher
//        ANGLE SIZE DISTANCE OUT.off        (SIZE, DISTANCE absolute)
//        delone_bench_surface_implicit_cgal NAME measure MESH.off
//        (the largest first-order distance |f| / |grad f| to the surface over the vertices and
//        200k points uniform on the triangles, the same for every tool's output)
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/make_mesh_3.h>
#include <CGAL/Complex_2_in_triangulation_3.h>
#include <CGAL/Implicit_surface_3.h>
#include <CGAL/IO/facets_in_complex_2_to_triangle_mesh.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Surface_mesh_default_triangulation_3.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>
#include <CGAL/facets_in_complex_3_to_triangle_mesh.h>
#include <CGAL/make_surface_mesh.h>

#include <chrono>
#include <random>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>
#include <array>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;

// The formulas of plugins/surface/src/named_surfaces.cpp (f < 0 inside) and their balls.
struct Named {
  double (*f)(const Point&);
  double radius;
};
double sphere(const Point& p) { return p.x() * p.x() + p.y() * p.y() + p.z() * p.z() - 1.0; }
double torus(const Point& p) {
  const double q = std::sqrt(p.x() * p.x() + p.y() * p.y()) - 1.0;
  return q * q + p.z() * p.z() - 0.16;
}
double ellipsoid(const Point& p) { return p.x() * p.x() / 4.0 + p.y() * p.y() + p.z() * p.z() / 0.25 - 1.0; }
double genus3(const Point& p) {
  const double x = p.x(), y = p.y();
  double phi = -(4.0 - x * x - y * y);
  for (double c : {-1.1, 0.0, 1.1})
    phi *= (x - c) * (x - c) + y * y - 0.16;
  return p.z() * p.z() + 0.05 * phi;
}

double distance_to_surface(const Named& named, const char* path) {
  CGAL::Polyhedron_3<K> mesh;
  if (!CGAL::IO::read_polygon_mesh(path, mesh)) return -1;
  auto distance = [&](const Point& x) {
    const double h = 1e-7, f = named.f(x);
    const double gx = (named.f(Point(x.x() + h, x.y(), x.z())) - named.f(Point(x.x() - h, x.y(), x.z()))) / (2 * h);
    const double gy = (named.f(Point(x.x(), x.y() + h, x.z())) - named.f(Point(x.x(), x.y() - h, x.z()))) / (2 * h);
    const double gz = (named.f(Point(x.x(), x.y(), x.z() + h)) - named.f(Point(x.x(), x.y(), x.z() - h))) / (2 * h);
    return std::abs(f) / std::max(std::sqrt(gx * gx + gy * gy + gz * gz), 1e-300);
  };
  double worst = 0, total_area = 0;
  std::vector<std::array<Point, 3>> tris;
  std::vector<double> area;
  for (auto f = mesh.facets_begin(); f != mesh.facets_end(); ++f) {
    auto h = f->halfedge();
    tris.push_back({h->vertex()->point(), h->next()->vertex()->point(), h->next()->next()->vertex()->point()});
    area.push_back(std::sqrt(CGAL::squared_area(tris.back()[0], tris.back()[1], tris.back()[2])));
    total_area += area.back();
  }
  for (auto v = mesh.vertices_begin(); v != mesh.vertices_end(); ++v)
    worst = std::max(worst, distance(v->point()));
  std::mt19937_64 rng(1);
  std::discrete_distribution<size_t> pick(area.begin(), area.end());
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 200000; ++i) {
    const auto& t = tris[pick(rng)];
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Point x = t[0] + a * (t[1] - t[0]) + b * (t[2] - t[0]);
    worst = std::max(worst, distance(x));
  }
  return worst;
}

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[2]) == "measure") {
    const std::string name = argv[1];
    const Named named = name == "sphere" ? Named{sphere, 1.5} : name == "torus" ? Named{torus, 1.8}
                        : name == "ellipsoid" ? Named{ellipsoid, 2.5} : Named{genus3, 2.5};
    std::printf("%.6g\n", distance_to_surface(named, argv[3]));
    return 0;
  }
  if (argc < 7) {
    std::fprintf(stderr, "usage: %s sphere|torus|ellipsoid|genus3 mesh3|surface_mesher ANGLE SIZE DISTANCE OUT.off\n",
                 argv[0]);
    return 2;
  }
  const std::string name = argv[1], peer = argv[2];
  const Named named = name == "sphere"      ? Named{sphere, 1.5}
                      : name == "torus"     ? Named{torus, 1.8}
                      : name == "ellipsoid" ? Named{ellipsoid, 2.5}
                      : name == "genus3"    ? Named{genus3, 2.5}
                                            : Named{nullptr, 0};
  if (!named.f) {
    std::fprintf(stderr, "unknown surface %s\n", name.c_str());
    return 2;
  }
  const double angle = std::stod(argv[3]), size = std::stod(argv[4]), distance = std::stod(argv[5]);
  CGAL::Polyhedron_3<K> surface;
  const auto t0 = std::chrono::steady_clock::now();
  if (peer == "mesh3") {
    using Domain = CGAL::Labeled_mesh_domain_3<K>;
    using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
    using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
    namespace params = CGAL::parameters;
    Domain domain = Domain::create_implicit_mesh_domain(
        [&](const Point& p) { return named.f(p); }, K::Sphere_3(CGAL::ORIGIN, named.radius * named.radius),
        params::relative_error_bound = 1e-12);
    CGAL::Mesh_criteria_3<Tr> criteria(params::facet_angle = angle, params::facet_size = size,
                                       params::facet_distance = distance);
    C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, params::no_perturb(), params::no_exude(), params::manifold());
    const auto t1 = std::chrono::steady_clock::now();
    CGAL::facets_in_complex_3_to_triangle_mesh(c3t3, surface);
    std::printf("{\"peer\": \"CGAL Mesh_3 implicit\", \"seconds\": %.3f, ",
                std::chrono::duration<double>(t1 - t0).count());
  } else {
    using Tr = CGAL::Surface_mesh_default_triangulation_3;
    using C2t3 = CGAL::Complex_2_in_triangulation_3<Tr>;
    using GT = Tr::Geom_traits;
    using Function = std::function<GT::FT(GT::Point_3)>;
    Tr tr;
    C2t3 c2t3(tr);
    Function f = [&](GT::Point_3 p) { return named.f(Point(p.x(), p.y(), p.z())); };
    CGAL::Implicit_surface_3<GT, Function> implicit(f, GT::Sphere_3(CGAL::ORIGIN, named.radius * named.radius),
                                                   1e-12);
    CGAL::Surface_mesh_default_criteria_3<Tr> criteria(angle, size, distance);
    CGAL::make_surface_mesh(c2t3, implicit, criteria, CGAL::Manifold_tag());
    const auto t1 = std::chrono::steady_clock::now();
    CGAL::facets_in_complex_2_to_triangle_mesh(c2t3, surface);
    std::printf("{\"peer\": \"CGAL Surface_mesher\", \"seconds\": %.3f, ",
                std::chrono::duration<double>(t1 - t0).count());
  }
  CGAL::IO::write_polygon_mesh(argv[6], surface, CGAL::parameters::stream_precision(17));
  std::printf("\"vertices\": %zu, \"triangles\": %zu}\n", surface.size_of_vertices(), surface.size_of_facets());
  return 0;
}
