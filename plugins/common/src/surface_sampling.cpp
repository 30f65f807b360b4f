#include <delone_common/surface_sampling.hpp>
#include <delone_common/triangle_quality.hpp>

#include <algorithm>
#include <array>
#include <random>

namespace delone {

std::vector<double> sample_surface(const SurfaceMesh& mesh, size_t random_samples, uint64_t seed,
                                   const std::function<void()>& poll) {
  const size_t nf = mesh.triangle_count();
  std::vector<double> out;
  if (nf == 0) {
    out = mesh.positions; // a point set: its points
  } else {
    // The vertices of the triangles only: an isolated vertex is not on the surface (one in
    // CGAL's cube-ouvert, 1.0 away, was that remesh's "Hausdorff distance").
    std::vector<uint8_t> used(mesh.vertex_count(), 0);
    for (uint32_t v : mesh.triangles)
      used[v] = 1;
    out.reserve(mesh.positions.size());
    for (size_t v = 0; v < used.size(); ++v)
      if (used[v]) out.insert(out.end(), mesh.positions.begin() + 3 * v, mesh.positions.begin() + 3 * v + 3);
  }
  if (nf == 0 || random_samples == 0) return out;
  std::vector<double> cumulative(nf);
  double total = 0;
  for (size_t f = 0; f < nf; ++f) {
    const auto t = mesh.triangle(f);
    total += triangle_area(mesh.vertex(t[0]), mesh.vertex(t[1]), mesh.vertex(t[2]));
    cumulative[f] = total;
  }
  if (total <= 0) return out;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  out.reserve(out.size() + 3 * random_samples);
  // Drawn, then put in the order of their triangles (the same points): queries for nearby
  // points in turn reuse each other's answers (the surface oracle's hint) and caches.
  std::vector<std::array<double, 3>> draws(random_samples);
  for (size_t i = 0; i < random_samples; ++i) {
    if (poll && (i & 0xFFFF) == 0xFFFF) poll();
    const double r = uni(rng) * total;
    const double u = uni(rng), v = uni(rng);
    draws[i] = {r, u, v};
  }
  std::sort(draws.begin(), draws.end());
  for (size_t i = 0; i < random_samples; ++i) {
    if (poll && (i & 0xFFFF) == 0xFFFF) poll();
    const double r = draws[i][0];
    const size_t f = std::min<size_t>(nf - 1, std::lower_bound(cumulative.begin(), cumulative.end(), r) -
                                                  cumulative.begin());
    double u = draws[i][1], v = draws[i][2];
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const auto t = mesh.triangle(f);
    const Vec3 a = mesh.vertex(t[0]), b = mesh.vertex(t[1]), c = mesh.vertex(t[2]);
    for (int k = 0; k < 3; ++k)
      out.push_back(a[k] + u * (b[k] - a[k]) + v * (c[k] - a[k]));
  }
  return out;
}

} // namespace delone
