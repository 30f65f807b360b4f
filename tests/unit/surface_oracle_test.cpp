// The Embree oracle against brute force over every triangle, on random queries.
#include "analytic_shapes.hpp"
#include "test_paths.hpp"

#include <surface_oracle.hpp>

#include <delone_formats/error.hpp>
#include <delone_formats/mesh_io.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace delone;

namespace {

using V = std::array<double, 3>;
V sub(V a, V b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
double dot(V a, V b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
V cross(V a, V b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

struct Brute {
  const MeshData& m;
  V vtx(uint32_t i) const { return {m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]}; }

  // Smallest t in [0, 1] where segment a-b crosses a triangle (Moller-Trumbore in double).
  double first_hit(V a, V b) const {
    double best = INFINITY;
    const V d = sub(b, a);
    for (size_t f = 0; f < m.triangle_count(); ++f) {
      const V p0 = vtx(m.triangles[3 * f]), p1 = vtx(m.triangles[3 * f + 1]),
              p2 = vtx(m.triangles[3 * f + 2]);
      const V e1 = sub(p1, p0), e2 = sub(p2, p0), h = cross(d, e2);
      const double det = dot(e1, h);
      if (std::abs(det) < 1e-300) continue;
      const V s = sub(a, p0);
      const double u = dot(s, h) / det;
      if (u < 0 || u > 1) continue;
      const V q = cross(s, e1);
      const double v = dot(d, q) / det;
      if (v < 0 || u + v > 1) continue;
      const double t = dot(e2, q) / det;
      if (t >= 0 && t <= 1) best = std::min(best, t);
    }
    return best;
  }

  // Distance to the closest point: the minimum over triangles of the distance to the plane
  // projection when it falls inside, else to the three edges.
  double distance(V p) const {
    double best = INFINITY;
    auto seg = [&](V a, V b) {
      const V ab = sub(b, a);
      const double t = std::clamp(dot(sub(p, a), ab) / dot(ab, ab), 0.0, 1.0);
      const V c = {a[0] + t * ab[0], a[1] + t * ab[1], a[2] + t * ab[2]};
      return std::sqrt(dot(sub(p, c), sub(p, c)));
    };
    for (size_t f = 0; f < m.triangle_count(); ++f) {
      const V a = vtx(m.triangles[3 * f]), b = vtx(m.triangles[3 * f + 1]), c = vtx(m.triangles[3 * f + 2]);
      const V n = cross(sub(b, a), sub(c, a));
      const double nn = dot(n, n);
      const double dist = dot(sub(p, a), n) / nn;
      const V q = {p[0] - dist * n[0], p[1] - dist * n[1], p[2] - dist * n[2]};
      const bool inside = dot(cross(sub(b, a), sub(q, a)), n) >= 0 &&
                          dot(cross(sub(c, b), sub(q, b)), n) >= 0 &&
                          dot(cross(sub(a, c), sub(q, c)), n) >= 0;
      best = std::min(best,
                      inside ? std::abs(dist) * std::sqrt(nn) : std::min({seg(a, b), seg(b, c), seg(c, a)}));
    }
    return best;
  }
};

class Oracle : public ::testing::Test {
protected:
  void SetUp() override { device = rtcNewDevice(nullptr); }
  void TearDown() override { rtcReleaseDevice(device); }
  RTCDevice device = nullptr;

  static MeshData load(const test::Shape& s) {
    MeshData m;
    m.positions = s.positions;
    m.triangles = s.triangles;
    return m;
  }
};

TEST_F(Oracle, SegmentsMatchBruteForceOnArmadillo) {
  const MeshData m = read_mesh(test::mesh_path("armadillo.off"), {});
  SurfaceOracle oracle(device, m);
  Brute brute{m};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-70, 100);
  const int n = 300;
  std::vector<double> segs(6 * n);
  for (double& x : segs)
    x = u(rng);
  std::vector<delone_hit> hits(n);
  oracle.segments(segs.data(), n, hits.data());
  int hit_count = 0, agree = 0;
  for (int i = 0; i < n; ++i) {
    const V a = {segs[6 * i], segs[6 * i + 1], segs[6 * i + 2]},
            b = {segs[6 * i + 3], segs[6 * i + 4], segs[6 * i + 5]};
    const double t = brute.first_hit(a, b);
    const bool brute_hit = std::isfinite(t);
    hit_count += brute_hit;
    if (brute_hit == (hits[i].triangle != UINT32_MAX) && (!brute_hit || std::abs(hits[i].t - t) < 1e-6))
      ++agree;
    if (brute_hit && hits[i].triangle != UINT32_MAX) {
      // The refined point lies on the segment at the reported parameter.
      for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(hits[i].point[k], a[k] + hits[i].t * (b[k] - a[k]), 1e-9);
    }
  }
  EXPECT_GT(hit_count, 100);
  // Float traversal can flip a grazing hit at an edge; allow one in a hundred.
  EXPECT_GE(agree, n - 3);
}

TEST_F(Oracle, ClosestPointsMatchBruteForce) {
  const MeshData m = read_mesh(test::mesh_path("elephant.off"), {});
  SurfaceOracle oracle(device, m);
  Brute brute{m};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  const int n = 300;
  std::vector<double> pts(3 * n);
  for (double& x : pts)
    x = u(rng);
  std::vector<delone_closest> out(n);
  oracle.closest(pts.data(), n, out.data());
  for (int i = 0; i < n; ++i) {
    const V p = {pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]};
    EXPECT_NEAR(out[i].distance, brute.distance(p), 1e-12) << i;
    // The returned point is at the returned distance.
    const V c = {out[i].point[0], out[i].point[1], out[i].point[2]};
    EXPECT_NEAR(std::sqrt(dot(sub(p, c), sub(p, c))), out[i].distance, 1e-12);
  }
}

// Points on the mesh's own vertices and a float's resolution beside them (an output vertex
// moved by next to nothing): the distance is found, not infinite (a zero search radius let Embree's float
// bounds miss every triangle).
TEST_F(Oracle, ClosestPointOfAVertexIsTheVertex) {
  const MeshData m = read_mesh(test::mesh_path("armadillo.off"), {});
  SurfaceOracle oracle(device, m);
  const size_t n = m.positions.size() / 3;
  std::vector<double> pts(m.positions);
  for (size_t i = 0; i < n; i += 2)
    pts[3 * i] += 1e-6 * double(i % 7); // below a float's resolution at these coordinates
  std::vector<delone_closest> out(n);
  oracle.closest(pts.data(), n, out.data());
  size_t lost = 0;
  for (size_t i = 0; i < n; ++i) {
    lost += !std::isfinite(out[i].distance);
    EXPECT_LE(out[i].distance, 1e-5) << i;
  }
  EXPECT_EQ(lost, 0u);
}

// Points just off a unit sphere's vertices along the normal (an output vertex moved outward
// by a thousandth): found at that distance (a search radius padded relative to the distance
// alone fell below float rounding at |p| = 1, and no triangle was found).
TEST_F(Oracle, ClosestPointJustOffTheSurface) {
  const MeshData m = load(test::icosphere(1, 5));
  SurfaceOracle oracle(device, m);
  const size_t n = m.positions.size() / 3;
  std::vector<double> pts(m.positions);
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      pts[3 * i + size_t(k)] *= 1 + 1e-3 * double(1 + i % 3);
  std::vector<delone_closest> out(n);
  oracle.closest(pts.data(), n, out.data());
  size_t lost = 0;
  for (size_t i = 0; i < n; ++i) {
    lost += !std::isfinite(out[i].distance);
    EXPECT_LE(out[i].distance, 1e-3 * double(1 + i % 3) + 1e-12) << i;
    EXPECT_GT(out[i].distance, 0.5e-3) << i;
  }
  EXPECT_EQ(lost, 0u);
}

TEST_F(Oracle, InsideOutsideOfASphereAndATorus) {
  SurfaceOracle sphere(device, load(test::icosphere(1.0, 4)));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::vector<double> pts;
  while (pts.size() < 3 * 2000) {
    const double x = u(rng), y = u(rng), z = u(rng), r = std::sqrt(x * x + y * y + z * z);
    if (std::abs(r - 1.0) > 0.01) pts.insert(pts.end(), {x, y, z});
  }
  std::vector<uint8_t> in(2000);
  sphere.inside(pts.data(), 2000, in.data());
  for (size_t i = 0; i < 2000; ++i) {
    const double r = std::sqrt(pts[3 * i] * pts[3 * i] + pts[3 * i + 1] * pts[3 * i + 1] +
                               pts[3 * i + 2] * pts[3 * i + 2]);
    EXPECT_EQ(in[i], r < 1.0 ? 1 : 0) << r;
  }
  SurfaceOracle torus(device, load(test::torus(2, 0.5, 96, 48)));
  const double probes[] = {2, 0, 0, 0, 0, 0, 0, 2, 0.2, 3, 0, 0, 1.4, 1.4, 0};
  uint8_t t[5];
  torus.inside(probes, 5, t);
  EXPECT_EQ(std::vector<int>(t, t + 5), (std::vector<int>{1, 0, 1, 0, 1}));
}

TEST_F(Oracle, RaysWithinTheirRange) {
  SurfaceOracle sphere(device, load(test::icosphere(1.0, 5)));
  const double rays[] = {0, 0, 0, 1, 0, 0, -3, 0, 0, 1, 0, 0, -3, 0, 0, -1, 0, 0};
  delone_hit h[3];
  sphere.rays(rays, 3, 10.0, h);
  EXPECT_NEAR(h[0].t, 1.0, 1e-3);
  EXPECT_NEAR(h[1].t, 2.0, 1e-3);
  EXPECT_EQ(h[2].triangle, UINT32_MAX);
  const MeshData points{{0, 0, 0}, {}, {}, {}};
  EXPECT_THROW(SurfaceOracle(device, points), delone::Error);
}

} // namespace

namespace {

// CGAL's tet-shuffled: a tetrahedron with the face x = y, which holds the inside test's first
// ray direction (1, 1, 1) and the edge x = y = 0 of a 45-degree wedge.
TEST_F(Oracle, InsideOfATetrahedronWithAFaceAlongTheFirstRay) {
  const MeshData m{{0, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 1}, {0, 1, 2, 0, 3, 1, 0, 2, 3, 1, 3, 2}, {}, {}};
  SurfaceOracle oracle(device, m);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.2, 1.2);
  // Inside: x > 0, z > 0, y > x, y + z < 1.
  auto margin = [](double x, double y, double z) {
    return std::min({x, z, (y - x) / std::sqrt(2.0), (1 - y - z) / std::sqrt(2.0)});
  };
  size_t wrong = 0, n = 0;
  for (int i = 0; i < 20000; ++i) {
    const double p[3] = {u(rng), u(rng), u(rng)};
    const double s = margin(p[0], p[1], p[2]);
    if (std::abs(s) < 1e-6) continue;
    ++n;
    wrong += oracle.is_inside(p) != (s > 0);
  }
  EXPECT_EQ(wrong, 0u) << n;
  Brute brute{m};
  size_t missed = 0;
  std::vector<double> segs;
  for (int i = 0; i < 20000; ++i)
    for (int k = 0; k < 6; ++k)
      segs.push_back(u(rng));
  std::vector<delone_hit> hits(20000);
  oracle.segments(segs.data(), 20000, hits.data());
  for (int i = 0; i < 20000; ++i) {
    const double* a = &segs[6 * size_t(i)];
    missed += std::isfinite(brute.first_hit({a[0], a[1], a[2]}, {a[3], a[4], a[5]})) !=
              (hits[size_t(i)].triangle != UINT32_MAX);
  }
  EXPECT_LE(missed, 2u);
}

} // namespace
