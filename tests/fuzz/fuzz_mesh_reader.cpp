// libFuzzer target for one mesh reader (the format is FUZZ_FORMAT, set per target): the
// input is written to a file of that extension and read through read_mesh, as the engine
// reads files. A reader may refuse the input with delone::Error; anything else (another
// exception, a crash, a sanitizer report, a leak, a hang) is a finding.
#include <delone_formats/error.hpp>
#include <delone_formats/mesh_io.hpp>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <unistd.h>

namespace {

std::string scratch_path() {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir && *dir ? dir : "/tmp") + "/delone-fuzz-" + std::to_string(::getpid()) + "." FUZZ_FORMAT;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = scratch_path();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  try {
    std::vector<std::string> warnings;
    const delone::MeshData m = delone::read_mesh(path, delone::ReadOptions{}, &warnings);
    // What was read is a valid mesh: read_mesh validated it; check the counts agree.
    if (m.positions.size() != 3 * m.vertex_count() || m.triangles.size() != 3 * m.triangle_count()) std::abort();
    for (uint32_t i : m.triangles)
      if (i >= m.vertex_count()) std::abort();
  } catch (const delone::Error&) {
  }
  return 0;
}
