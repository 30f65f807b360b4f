// glTF read and write throughput through the public ABI on a large mesh: the input mesh is
// split 1-to-4 `levels` times (each triangle into four by its edge midpoints), written as
// .glb and .gltf, and read back. Prints seconds and million triangles per second.
#include <delone/delone.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>

namespace {

delone::Mesh subdivide(const delone::Mesh& in, int levels) {
  std::vector<double> p = in.positions();
  std::vector<uint32_t> t = in.triangles();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const uint32_t i = uint32_t(p.size() / 3);
      for (int k = 0; k < 3; ++k)
        p.push_back(0.5 * (p[3 * a + k] + p[3 * b + k]));
      mid.emplace(key, i);
      return i;
    };
    std::vector<uint32_t> s;
    s.reserve(t.size() * 4);
    for (size_t f = 0; f < t.size(); f += 3) {
      const uint32_t a = t[f], b = t[f + 1], c = t[f + 2];
      const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      s.insert(s.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
    }
    t.swap(s);
  }
  delone::Mesh m;
  m.set_positions(p);
  m.set_triangles(t);
  return m;
}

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
  const delone::Mesh big = subdivide(delone::Mesh::read(argv[1]), levels);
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
