// Uses the installed headers and library only: runs measure.quality on a file.
#include <delone/delone.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  try {
    delone::Engine engine; // finds the installed plugins relative to libdelone.so
    delone::Mesh mesh = delone::Mesh::read(argv[1]);
    delone::RunResult r = engine.run("measure.quality", "{}", {&mesh});
    std::printf("%s\n", r.report_json.c_str());
    return r.status == DELONE_OK ? 0 : 1;
  } catch (const delone::Exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
