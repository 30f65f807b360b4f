// Writes a point set sampled from a mesh with its true normals (x y z nx ny nz), with
// Gaussian noise and outliers: the common input of the normal estimation benchmarks.
// Usage: delone_bench_make_points MESH COUNT NOISE OUTLIERS OUT.xyz [SEED]
#include "noisy_samples.hpp"

#include <delone/delone.hpp>

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  if (argc < 6) {
    std::fprintf(stderr, "usage: %s MESH COUNT NOISE OUTLIERS OUT.xyz [SEED]\n", argv[0]);
    return 2;
  }
  const delone::Mesh mesh = delone::Mesh::read(argv[1]);
  const auto s =
      delone::test::sample_points(mesh.positions(), mesh.triangles(), {}, std::stoul(argv[2]),
                                  std::stod(argv[3]), std::stod(argv[4]), argc > 6 ? std::stoul(argv[6]) : 7);
  delone::Mesh out;
  out.set_positions(s.xyz);
  out.set_attribute("NORMAL", DELONE_DOMAIN_VERTEX, 3, s.normals);
  out.write(argv[5]);
  std::printf("%s: %zu points\n", argv[5], out.vertex_count());
  return 0;
}
