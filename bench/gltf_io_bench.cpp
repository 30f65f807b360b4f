// glTF read and write throughput through the public ABI on a large mesh: the input mesh is
// split 1-to-4 `levels` times (each triangle into four by its edge midpoints), written as
// .glb and .gltf, and read back. Prints seconds and million triangles per second.
#include "midpoint_split.hpp"

#include <delone/delone.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>

namespace {

template <class F> double timed(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s MESH OUT_DIR [LEVELS]\n", argv[0]);
    return 2;
  }
  const int levels = argc > 3 ? std::atoi(argv[3]) : 2;
  const delone::Mesh big = delone::bench::subdivide(delone::Mesh::read(argv[1]), levels);
  const double mtris = big.triangle_count() / 1e6;
  std::printf("mesh: %s subdivided %d times: %zu vertices, %zu triangles\n", argv[1], levels,
              big.vertex_count(), big.triangle_count());
  std::printf("| step | seconds | M triangles/s |\n|---|---|---|\n");
  for (const char* ext : {"glb", "gltf"}) {
    const std::string path = std::string(argv[2]) + "/bench." + ext;
    const double w = timed([&] { big.write(path); });
    delone::Mesh back{nullptr};
    const double r = timed([&] { back = delone::Mesh::read(path); });
    if (back.triangle_count() != big.triangle_count()) {
      std::fprintf(stderr, "round trip lost triangles\n");
      return 1;
    }
    std::printf("| write .%s | %.3f | %.2f |\n| read .%s | %.3f | %.2f |\n", ext, w, mtris / w, ext, r,
                mtris / r);
  }
  return 0;
}
