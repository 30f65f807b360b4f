#include "noisy_samples.hpp"
#include "shape_mesh.hpp"
#include "test_paths.hpp"
#include <nlohmann/json.hpp>
#include <cstdio>
using namespace delone;
int main(int argc, char** argv) {
  Engine engine(test::plugin_dir().c_str(), DELONE_ENGINE_NO_DEFAULT_PLUGINS);
  const Mesh arm = Mesh::read(test::mesh_path("armadillo.off"));
  size_t count = std::stoul(argv[1]);
  double noise = std::stod(argv[2]);
  auto ps = test::sample_points(arm.positions(), arm.triangles(), {}, count, noise, 0, 7);
  Mesh m; m.set_positions(ps.xyz); m.set_attribute("NORMAL", DELONE_DOMAIN_VERTEX, 3, ps.normals);
  for (int i = 3; i < argc; ++i) {
    RunResult r = engine.run("normals.estimate", argv[i], {&m});
    if (r.status != DELONE_OK) { std::printf("%s\n", r.message.c_str()); continue; }
    auto j = nlohmann::json::parse(r.report_json);
    auto ref = j["normals"]["reference"];
    std::printf("%-50s mean %6.2f p90 %6.2f oriented %.4f time %.2f %s\n", argv[i], ref["mean_error_degrees"].get<double>(), ref["p90_error_degrees"].get<double>(), ref["oriented_like_reference"].get<double>(), j["timings"]["total"].get<double>(), j["timings"].dump().c_str());
  }
}
