// How a MeshLab document's mesh should reach the engine: direct buffers through the C ABI
// (what hosts/meshlab does) against a glTF 2.0 .glb round trip (encode, bytes, decode; written to
// and read from /dev/shm, so the file system adds only a memory copy). Both start and end at a
// MeshLab CMeshO; the glTF route is the direct one plus the encoding and decoding.
//
//   delone_bench_meshlab_exchange MESH [repeats]     prints one JSON line (best of repeats, ms)
#include "../hosts/meshlab/src/mesh_exchange.hpp"

#include <common/meshmodel.h>

#include <QCoreApplication>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <unistd.h>

namespace {

double best_ms(int repeats, const std::function<void()>& f) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

} // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MESH [repeats]\n", argv[0]);
    return 2;
  }
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  QCoreApplication app(argc, argv);
  MeshDocument md;
  MeshModel* source = md.addNewMesh("", "source", false);
  MeshModel* target = md.addNewMesh("", "target", false);
  try {
    delone_meshlab::from_delone(delone::Mesh::read(argv[1]), *source);
    const std::string glb = "/dev/shm/delone_exchange_" + std::to_string(::getpid()) + ".glb";

    const double direct_in = best_ms(repeats, [&] { delone_meshlab::to_delone(*source); });
    const delone::Mesh result = delone_meshlab::to_delone(*source);
    const double direct_out = best_ms(repeats, [&] { delone_meshlab::from_delone(result, *target); });
    const double gltf_in = best_ms(repeats, [&] {
      delone_meshlab::to_delone(*source).write(glb);
      delone::Mesh::read(glb);
    });
    const double gltf_out = best_ms(repeats, [&] {
      result.write(glb);
      delone_meshlab::from_delone(delone::Mesh::read(glb), *target);
    });
    std::remove(glb.c_str());
    std::printf("{\"mesh\": \"%s\", \"vertices\": %d, \"triangles\": %d, \"direct_in_ms\": %.1f, "
                "\"direct_out_ms\": %.1f, \"gltf_in_ms\": %.1f, \"gltf_out_ms\": %.1f, "
                "\"gltf_over_direct\": %.2f}\n",
                argv[1], source->cm.vn, source->cm.fn, direct_in, direct_out, gltf_in, gltf_out,
                (gltf_in + gltf_out) / (direct_in + direct_out));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  return 0;
}
