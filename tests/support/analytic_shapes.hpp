// Meshes of shapes whose answers are known: sphere, torus, ellipsoid, an open grid.
#pragma once

#include <cstdint>
#include <vector>

namespace delone::test {

struct Shape {
  std::vector<double> positions;
  std::vector<uint32_t> triangles;
  std::vector<float> normals; // exact unit normals at the vertices
};

// Icosphere of radius r: 20 * 4^level triangles, closed, genus 0.
Shape icosphere(double r, int level);
// Torus with major radius R and minor r, n x m quads split in two; closed, genus 1.
Shape torus(double R, double r, int n, int m);
// Open cylinder of radius r around z, from z = 0 to h, n around and m along: two boundary loops.
Shape cylinder(double r, double h, int n, int m);
// Axis-aligned ellipsoid: the icosphere scaled by (a, b, c).
Shape ellipsoid(double a, double b, double c, int level);
// A flat n x n grid in z = 0 over [0, 1]^2: an open disk, one boundary loop.
Shape grid(int n);

} // namespace delone::test
