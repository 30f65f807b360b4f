// Writes a mesh split 1-to-4 `levels` times: the large inputs of the remesh benchmark.
// Usage: delone_bench_split IN OUT LEVELS
#include "midpoint_split.hpp"

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s IN OUT LEVELS\n", argv[0]);
    return 2;
  }
  try {
    const delone::Mesh m = delone::bench::subdivide(delone::Mesh::read(argv[1]), std::stoi(argv[3]));
    m.write(argv[2]);
    std::printf("%zu vertices, %zu triangles\n", m.vertex_count(), m.triangle_count());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
