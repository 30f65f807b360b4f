// CGAL as the peer for normal estimation: pca/jet/vcm_estimate_normals and
// mst_orient_normals on an XYZ file with reference normals, timed per stage, with the same
// error measures as Delone's report (unoriented angle mean and 90th percentile; fraction
// oriented like the reference; points with a zero reference normal, i.e. outliers, skipped).
// Usage: delone_bench_normals_cgal POINTS.xyz METHOD(pca|jet|vcm) K [VCM_OFFSET_RADIUS
// VCM_CONVOLUTION_RADIUS]
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/read_points.h>
#include <CGAL/compute_average_spacing.h>
#include <CGAL/jet_estimate_normals.h>
#include <CGAL/mst_orient_normals.h>
#include <CGAL/pca_estimate_normals.h>
#include <CGAL/property_map.h>
#include <CGAL/vcm_estimate_normals.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <tuple>

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Item = std::tuple<K::Point_3, K::Vector_3, K::Vector_3>; // point, estimate, reference
using PointMap = CGAL::Nth_of_tuple_property_map<0, Item>;
using NormalMap = CGAL::Nth_of_tuple_property_map<1, Item>;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s POINTS.xyz pca|jet|vcm K [VCM_OFFSET_RADIUS VCM_CONVOLUTION_RADIUS]\n",
                 argv[0]);
    return 2;
  }
  const std::string method = argv[2];
  const unsigned k = unsigned(std::stoul(argv[3]));
  std::vector<Item> points;
  {
    std::ifstream in(argv[1]);
    double x, y, z, a, b, c;
    while (in >> x >> y >> z >> a >> b >> c)
      points.emplace_back(K::Point_3(x, y, z), K::Vector_3(0, 0, 0), K::Vector_3(a, b, c));
  }
  const auto params = CGAL::parameters::point_map(PointMap()).normal_map(NormalMap());
  using clock = std::chrono::steady_clock;
  auto t0 = clock::now();
  if (method == "pca")
    CGAL::pca_estimate_normals<CGAL::Parallel_if_available_tag>(points, k, params);
  else if (method == "jet")
    CGAL::jet_estimate_normals<CGAL::Parallel_if_available_tag>(points, k, params);
  else {
    // The radius overload: CGAL 5.5's overload taking a neighbour count instead of the
    // convolution radius gives random normals. Radii default to 3 and 2 average spacings (of
    // the 6 nearest neighbours), as the issue measured.
    const double spacing = CGAL::compute_average_spacing<CGAL::Parallel_if_available_tag>(points, 6, params);
    const double offset = argc > 4 ? std::stod(argv[4]) : 3 * spacing;
    const double convolution = argc > 5 ? std::stod(argv[5]) : 2 * spacing;
    std::fprintf(stderr, "vcm: average spacing %g, offset radius %g, convolution radius %g\n", spacing,
                 offset, convolution);
    CGAL::vcm_estimate_normals(points, offset, convolution, params);
  }
  const double estimate = std::chrono::duration<double>(clock::now() - t0).count();
  t0 = clock::now();
  const auto unoriented = CGAL::mst_orient_normals(points, k, params);
  const double orient = std::chrono::duration<double>(clock::now() - t0).count();

  std::vector<double> angles;
  size_t same = 0;
  for (const Item& it : points) {
    const K::Vector_3& e = std::get<1>(it);
    const K::Vector_3& r = std::get<2>(it);
    const double le = std::sqrt(e.squared_length()), lr = std::sqrt(r.squared_length());
    if (!(le > 0) || !(lr > 0)) continue;
    const double cs = (e * r) / (le * lr);
    angles.push_back(std::acos(std::min(1.0, std::abs(cs))) * 180.0 / M_PI);
    same += cs > 0;
  }
  const double mean = angles.empty() ? 0 : std::accumulate(angles.begin(), angles.end(), 0.0) / angles.size();
  const size_t p = size_t(0.9 * double(angles.size() - 1));
  std::nth_element(angles.begin(), angles.begin() + p, angles.end());
  std::printf("{\"peer\": \"CGAL %s\", \"points\": %zu, \"k\": %u, \"estimate_s\": %.3f, \"orient_s\": %.3f, "
              "\"unoriented\": %zu, \"mean_error_degrees\": %.2f, \"p90_error_degrees\": %.2f, "
              "\"oriented_like_reference\": %.4f}\n",
              method.c_str(), points.size(), k, estimate, orient, size_t(points.end() - unoriented), mean,
              angles.empty() ? 0.0 : angles[p], angles.empty() ? 0.0 : double(same) / angles.size());
  return 0;
}
