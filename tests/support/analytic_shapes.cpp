#include "analytic_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace delone::test {

Shape icosphere(double r, int level) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<double> p = {-1, t,  0,  1, t, 0,  -1, -t, 0,  1, -t, 0, 0,  -1, t,  0,  1, t,
                           0,  -1, -t, 0, 1, -t, t,  0,  -1, t, 0,  1, -t, 0,  -1, -t, 0, 1};
  std::vector<uint32_t> f = {0, 11, 5,  0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                             4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3,  9,  4, 3,  4,  2, 3, 2, 6, 3,
                             6, 8,  3,  8, 9,  4, 9, 5, 2, 4, 11, 6,  2, 10, 8,  6, 7, 9, 8, 1};
  auto normalize = [&](size_t i) {
    const double l =
        std::sqrt(p[3 * i] * p[3 * i] + p[3 * i + 1] * p[3 * i + 1] + p[3 * i + 2] * p[3 * i + 2]);
    for (int k = 0; k < 3; ++k)
      p[3 * i + k] /= l;
  };
  for (size_t i = 0; i < p.size() / 3; ++i)
    normalize(i);
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const uint32_t i = static_cast<uint32_t>(p.size() / 3);
      for (int k = 0; k < 3; ++k)
        p.push_back((p[3 * a + k] + p[3 * b + k]) / 2);
      normalize(i);
      mid[key] = i;
      return i;
    };
    std::vector<uint32_t> g;
    for (size_t i = 0; i < f.size(); i += 3) {
      const uint32_t a = f[i], b = f[i + 1], c = f[i + 2];
      const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      g.insert(g.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    f.swap(g);
  }
  Shape s;
  s.triangles = f;
  for (double x : p) {
    s.normals.push_back(static_cast<float>(x));
    s.positions.push_back(r * x);
  }
  return s;
}

Shape torus(double R, double r, int n, int m) {
  Shape s;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      s.positions.insert(s.positions.end(), {(R + r * std::cos(v)) * std::cos(u),
                                             (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
      s.normals.insert(s.normals.end(), {float(std::cos(v) * std::cos(u)), float(std::cos(v) * std::sin(u)),
                                         float(std::sin(v))});
    }
  auto id = [&](int i, int j) { return static_cast<uint32_t>(((i + n) % n) * m + (j + m) % m); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      s.triangles.insert(s.triangles.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.triangles.insert(s.triangles.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return s;
}

Shape cylinder(double r, double h, int n, int m) {
  Shape s;
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = 2 * M_PI * (i + 0.5 * (j % 2)) / n;
      s.positions.insert(s.positions.end(), {r * std::cos(u), r * std::sin(u), h * j / m});
      s.normals.insert(s.normals.end(), {float(std::cos(u)), float(std::sin(u)), 0.f});
    }
  auto id = [&](int i, int j) { return static_cast<uint32_t>(j * n + (i + n) % n); };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      // Rows are staggered by half a step: alternate the split so triangles stay near equilateral.
      if (j % 2 == 0) {
        s.triangles.insert(s.triangles.end(), {id(i, j), id(i + 1, j), id(i, j + 1)});
        s.triangles.insert(s.triangles.end(), {id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        s.triangles.insert(s.triangles.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        s.triangles.insert(s.triangles.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      }
    }
  return s;
}

Shape ellipsoid(double a, double b, double c, int level) {
  Shape s = icosphere(1.0, level);
  for (size_t i = 0; i < s.positions.size() / 3; ++i) {
    s.positions[3 * i] *= a, s.positions[3 * i + 1] *= b, s.positions[3 * i + 2] *= c;
    double nx = s.positions[3 * i] / (a * a), ny = s.positions[3 * i + 1] / (b * b),
           nz = s.positions[3 * i + 2] / (c * c);
    const double l = std::sqrt(nx * nx + ny * ny + nz * nz);
    s.normals[3 * i] = float(nx / l), s.normals[3 * i + 1] = float(ny / l),
                  s.normals[3 * i + 2] = float(nz / l);
  }
  return s;
}

Shape grid(int n) {
  Shape s;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      s.positions.insert(s.positions.end(), {double(i) / n, double(j) / n, 0.0});
      s.normals.insert(s.normals.end(), {0.f, 0.f, 1.f});
    }
  auto id = [&](int i, int j) { return static_cast<uint32_t>(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      s.triangles.insert(s.triangles.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.triangles.insert(s.triangles.end(), {id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return s;
}

} // namespace delone::test
