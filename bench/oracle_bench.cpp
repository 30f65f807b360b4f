// Surface oracle throughput: Delone's Embree oracle against CGAL's AABB tree on the same mesh
// and the same queries (first hit along rays of bounded length, closest points), both on all
// cores through TBB, reported as queries per second and a ratio.
#include <surface_oracle.hpp>

#include <delone_formats/mesh_io.hpp>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cstdio>
#include <random>

namespace {

using K = CGAL::Simple_cartesian<double>;
using Triangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

} // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MESH [QUERIES] [THREADS]\n", argv[0]);
    return 2;
  }
  const size_t n = argc > 2 ? std::stoul(argv[2]) : 1000000;
  const int threads = argc > 3 ? std::stoi(argv[3]) : int(std::thread::hardware_concurrency());
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const delone::MeshData mesh = delone::read_mesh(argv[1], {});

  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (size_t i = 0; i < mesh.positions.size(); ++i)
    lo[i % 3] = std::min(lo[i % 3], mesh.positions[i]), hi[i % 3] = std::max(hi[i % 3], mesh.positions[i]);
  const double diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                (hi[2] - lo[2]) * (hi[2] - lo[2]));
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  // Rays: origins in the bounding box, random unit directions, length a fifth of the diagonal.
  std::vector<double> rays(6 * n), points(3 * n);
  for (size_t i = 0; i < n; ++i) {
    double d[3] = {g(rng), g(rng), g(rng)};
    const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int k = 0; k < 3; ++k) {
      rays[6 * i + k] = lo[k] + u(rng) * (hi[k] - lo[k]);
      rays[6 * i + 3 + k] = d[k] / l;
      points[3 * i + k] = lo[k] + u(rng) * (hi[k] - lo[k]);
    }
  }
  const double t_max = 0.2 * diag;
  // Near-surface points, as Hausdorff measurement and remeshing ask: vertices moved by up to
  // 1% of the diagonal.
  std::vector<double> near(3 * n);
  for (size_t i = 0; i < n; ++i) {
    const size_t v = mesh.triangles[(i * 7919) % mesh.triangles.size()];
    for (int k = 0; k < 3; ++k)
      near[3 * i + k] = mesh.positions[3 * v + k] + 0.01 * diag * (u(rng) - 0.5);
  }

  // Delone / Embree.
  RTCDevice device = rtcNewDevice(nullptr);
  auto t0 = std::chrono::steady_clock::now();
  delone::SurfaceOracle oracle(device, mesh);
  const double build_embree = seconds_since(t0);
  std::vector<delone_hit> hits(n);
  t0 = std::chrono::steady_clock::now();
  oracle.rays(rays.data(), n, t_max, hits.data());
  const double rays_embree = seconds_since(t0);
  std::vector<delone_closest> closest(n);
  t0 = std::chrono::steady_clock::now();
  oracle.closest(points.data(), n, closest.data());
  const double closest_embree = seconds_since(t0);
  std::vector<delone_closest> closest_near(n);
  t0 = std::chrono::steady_clock::now();
  oracle.closest(near.data(), n, closest_near.data());
  const double near_embree = seconds_since(t0);

  // CGAL AABB tree.
  Triangles tris;
  for (size_t f = 0; f < mesh.triangle_count(); ++f) {
    auto p = [&](int k) {
      const uint32_t v = mesh.triangles[3 * f + k];
      return K::Point_3(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]);
    };
    tris.emplace_back(p(0), p(1), p(2));
  }
  t0 = std::chrono::steady_clock::now();
  Tree tree(tris.begin(), tris.end());
  tree.accelerate_distance_queries();
  const double build_cgal = seconds_since(t0);
  std::vector<char> cgal_hit(n);
  t0 = std::chrono::steady_clock::now();
  tbb::parallel_for(size_t(0), n, [&](size_t i) {
    const K::Point_3 o(rays[6 * i], rays[6 * i + 1], rays[6 * i + 2]);
    const K::Vector_3 d(rays[6 * i + 3], rays[6 * i + 4], rays[6 * i + 5]);
    const auto hit = tree.first_intersection(K::Ray_3(o, d));
    bool within = false;
    if (hit)
      if (const K::Point_3* p = boost::get<K::Point_3>(&hit->first))
        within = CGAL::squared_distance(o, *p) <= t_max * t_max;
    cgal_hit[i] = within;
  });
  const double rays_cgal = seconds_since(t0);
  std::vector<double> cgal_dist(n);
  t0 = std::chrono::steady_clock::now();
  tbb::parallel_for(size_t(0), n, [&](size_t i) {
    const K::Point_3 q(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
    cgal_dist[i] = std::sqrt(CGAL::squared_distance(q, tree.closest_point(q)));
  });
  const double closest_cgal = seconds_since(t0);
  std::vector<double> cgal_near(n);
  t0 = std::chrono::steady_clock::now();
  tbb::parallel_for(size_t(0), n, [&](size_t i) {
    const K::Point_3 q(near[3 * i], near[3 * i + 1], near[3 * i + 2]);
    cgal_near[i] = std::sqrt(CGAL::squared_distance(q, tree.closest_point(q)));
  });
  const double near_cgal = seconds_since(t0);

  // Agreement: hit/miss decisions and distances.
  size_t hit_disagree = 0, embree_hits = 0;
  double worst = 0;
  for (size_t i = 0; i < n; ++i) {
    const bool e = hits[i].triangle != UINT32_MAX;
    embree_hits += e;
    hit_disagree += e != bool(cgal_hit[i]);
    worst = std::max(worst, std::abs(closest[i].distance - cgal_dist[i]));
    worst = std::max(worst, std::abs(closest_near[i].distance - cgal_near[i]));
  }
  rtcReleaseDevice(device);

  std::printf("mesh %s: %zu triangles, %zu queries, %d threads\n", argv[1], mesh.triangle_count(), n,
              threads);
  std::printf("| query | Delone (Embree) | CGAL AABB tree | ratio |\n|---|---|---|---|\n");
  std::printf("| build | %.3f s | %.3f s | %.1fx |\n", build_embree, build_cgal, build_cgal / build_embree);
  std::printf("| ray first hit | %.2f M/s | %.2f M/s | %.1fx |\n", n / rays_embree / 1e6, n / rays_cgal / 1e6,
              rays_cgal / rays_embree);
  std::printf("| closest point, points in the bounding box | %.2f M/s | %.2f M/s | %.1fx |\n",
              n / closest_embree / 1e6, n / closest_cgal / 1e6, closest_cgal / closest_embree);
  std::printf("| closest point, points near the surface | %.2f M/s | %.2f M/s | %.1fx |\n",
              n / near_embree / 1e6, n / near_cgal / 1e6, near_cgal / near_embree);
  std::printf(
      "agreement: %zu of %zu hit/miss decisions differ (%zu hits); max closest-distance difference %.3g "
      "(%.3g of the diagonal)\n",
      hit_disagree, n, embree_hits, worst, worst / diag);
  return 0;
}
