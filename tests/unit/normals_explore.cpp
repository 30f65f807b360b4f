#include "noisy_samples.hpp"
#include "shape_mesh.hpp"
#include "test_paths.hpp"
#include <nlohmann/json.hpp>
#include <cstdio>
using namespace delone;
int main() {
  Engine engine(test::plugin_dir().c_str(), DELONE_ENGINE_NO_DEFAULT_PLUGINS);
  const auto sphere = test::icosphere(1, 5);
  const auto torus = test::torus(2, 0.5, 200, 100);
  const Mesh arm = Mesh::read(test::mesh_path("armadillo.off"));
  struct Src { const char* name; std::vector<double> p; std::vector<uint32_t> t; std::vector<float> n; size_t count; };
  std::vector<Src> srcs = {{"sphere", sphere.positions, sphere.triangles, sphere.normals, 20000},
                           {"torus", torus.positions, torus.triangles, torus.normals, 40000},
                           {"armadillo", arm.positions(), arm.triangles(), {}, 100000}};
  for (auto& s : srcs)
    for (double noise : {0.0, 0.001, 0.005})
      for (double out : {0.0, 0.05}) {
        if (out > 0 && noise != 0.001) continue;
        auto ps = test::sample_points(s.p, s.t, s.n, s.count, noise, out, 7);
        Mesh m; m.set_positions(ps.xyz); m.set_attribute("NORMAL", DELONE_DOMAIN_VERTEX, 3, ps.normals);
        for (const char* method : {"pca", "jet", "robust", "poles"}) {
          RunResult r = engine.run("normals.estimate", std::string("{\"method\":\"") + method + "\"}", {&m});
          if (r.status != DELONE_OK) { std::printf("%s\n", r.message.c_str()); continue; }
          auto j = nlohmann::json::parse(r.report_json);
          auto ref = j["normals"]["reference"];
          std::printf("%-9s noise %.3f out %.2f %-6s mean %6.2f p90 %6.2f oriented %.4f unoriented %d time %.2f\n", s.name, noise, out, method,
                      ref["mean_error_degrees"].get<double>(), ref["p90_error_degrees"].get<double>(), ref["oriented_like_reference"].get<double>(),
                      j["normals"]["unoriented"].get<int>(), j["timings"]["total"].get<double>());
        }
      }
}
