// Cancellation latency and progress cadence of every operation (issue 21, item 6): each
// operation runs once to completion, recording the longest wall-clock gap between progress
// callbacks, then three times cancelled from its progress callback at 10, 50 and 90 percent,
// measuring the time from the cancelling answer to the run's return. Targets: every gap and
// every latency at most 200 ms. Prints a table; exits 1 if a target is missed.
//
//   delone_bench_cancellation MESHES_DIR [target_ms]
#include <delone/delone.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
double ms(Clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

struct Case {
  std::string op, params;
  std::vector<std::string> inputs;
};

struct Cadence {
  double total_ms = 0, max_gap_ms = 0;
  std::string gap_stage;
  delone_status status = DELONE_OK;
};

Cadence run_whole(const delone::Engine& e, const Case& c, const std::vector<const delone::Mesh*>& in) {
  Cadence out;
  const auto start = Clock::now();
  auto last = start;
  std::string last_stage = "(start)";
  const auto r = e.run(c.op, c.params, in, [&](double, const char* stage) {
    const auto now = Clock::now();
    if (ms(now - last) > out.max_gap_ms) {
      out.max_gap_ms = ms(now - last);
      out.gap_stage = last_stage + " -> " + stage;
    }
    last = now;
    last_stage = stage;
    return false;
  });
  const auto end = Clock::now();
  if (ms(end - last) > out.max_gap_ms) {
    out.max_gap_ms = ms(end - last);
    out.gap_stage = last_stage + " -> (return)";
  }
  out.total_ms = ms(end - start);
  out.status = r.status;
  return out;
}

// Latency from an asynchronous cancel (delone_job_cancel, as a host's Cancel button or the
// CLI's Ctrl-C) to the return of run(): the cancel is sent when progress reaches `at`, and
// the operation must notice it by itself. -1 if the run ended before reaching `at`.
double cancel_latency(const delone::Engine& e, const Case& c, const std::vector<const delone::Mesh*>& in,
                      double at, std::string& stage_out) {
  Clock::time_point asked{};
  bool cancelled = false;
  delone::Job job;
  const auto r = e.run(
      c.op, c.params, in,
      [&](double f, const char* stage) {
        if (!cancelled && f >= at) {
          cancelled = true;
          stage_out = stage;
          asked = Clock::now();
          job.cancel();
        }
        return false;
      },
      {}, &job);
  const auto end = Clock::now();
  if (!cancelled) return -1;
  if (r.status != DELONE_ERROR_CANCELLED)
    stage_out += " (status " + std::string(delone_status_name(r.status)) + ")";
  return ms(end - asked);
}

// A distance graph of the square (1000 edges between near neighbours, lengths those of a
// surface in R^5), as bench/voronoi_bench.sh fits.
std::string square_graph_params() {
  uint64_t state = 3;
  const auto uniform = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) / double(1ull << 53);
  };
  std::vector<std::array<double, 2>> pts(400);
  for (auto& p : pts)
    p = {uniform(), uniform()};
  const auto lift = [](const std::array<double, 2>& p) {
    const double pi = 3.14159265358979323846;
    return std::array<double, 5>{p[0], p[1], 0.25 * std::sin(2 * pi * p[0]), 0.25 * std::sin(2 * pi * p[1]),
                                 0.2 * std::cos(pi * (p[0] + p[1]))};
  };
  std::vector<std::tuple<double, size_t, size_t>> pairs;
  for (size_t a = 0; a < pts.size(); ++a)
    for (size_t b = a + 1; b < pts.size(); ++b)
      pairs.emplace_back(std::hypot(pts[a][0] - pts[b][0], pts[a][1] - pts[b][1]), a, b);
  std::sort(pairs.begin(), pairs.end());
  std::string edges, points;
  for (size_t i = 0; i < 1000; ++i) {
    const auto [d, a, b] = pairs[i];
    const auto pa = lift(pts[a]), pb = lift(pts[b]);
    double l2 = 0;
    for (int k = 0; k < 5; ++k)
      l2 += (pa[k] - pb[k]) * (pa[k] - pb[k]);
    edges += (i ? "," : "") + std::string("[") + std::to_string(a) + "," + std::to_string(b) + "," +
             std::to_string(std::sqrt(l2)) + "]";
  }
  for (size_t i = 0; i < pts.size(); ++i)
    points +=
        (i ? "," : "") + std::string("[") + std::to_string(pts[i][0]) + "," + std::to_string(pts[i][1]) + "]";
  return R"({"graph": [)" + edges + R"(], "graph_points": [)" + points + "]}";
}

} // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MESHES_DIR [target_ms]\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const double target = argc > 2 ? std::atof(argv[2]) : 200.0;
  const delone::Engine engine;
  const std::string arm = dir + "/armadillo.off", eleph = dir + "/refined_elephant.off";
  const std::vector<Case> cases = {
      {"measure.hausdorff", R"({"samples": 3000000})", {arm, eleph}},
      {"measure.quality", "{}", {eleph}},
      {"mesh.repair", R"({"fill_holes": 100})", {eleph}},
      {"normals.estimate", "{}", {eleph}},
      {"remesh.enet", R"({"vertices": 20000})", {arm}},
      {"surface.mesh", R"({"size": 0.004, "distance": 0.0005})", {arm}},
      {"voronoi.diagram", R"({"site_count": 2000, "metric": "seg"})", {arm}},
      {"voronoi.fit_embedding", square_graph_params(), {}},
  };
  bool ok = true;
  std::printf("%-22s %9s %10s  %-44s %8s %8s %8s\n", "operation", "run (ms)", "max gap", "where", "cancel10",
              "cancel50", "cancel90");
  for (const Case& c : cases) {
    std::vector<delone::Mesh> meshes;
    for (const auto& p : c.inputs)
      meshes.push_back(delone::Mesh::read(p));
    std::vector<const delone::Mesh*> in;
    for (const auto& m : meshes)
      in.push_back(&m);
    const Cadence whole = run_whole(engine, c, in);
    double lat[3];
    std::string stages[3];
    const double at[3] = {0.1, 0.5, 0.9};
    for (int i = 0; i < 3; ++i)
      lat[i] = cancel_latency(engine, c, in, at[i], stages[i]);
    std::printf("%-22s %9.0f %10.0f  %-44.44s %8.0f %8.0f %8.0f%s\n", c.op.c_str(), whole.total_ms,
                whole.max_gap_ms, whole.gap_stage.c_str(), lat[0], lat[1], lat[2],
                whole.status == DELONE_OK
                    ? ""
                    : (" (" + std::string(delone_status_name(whole.status)) + ")").c_str());
    const double worst = std::max({lat[0], lat[1], lat[2]});
    if (whole.max_gap_ms > target || worst > target || std::min({lat[0], lat[1], lat[2]}) < 0) {
      ok = false;
      for (int i = 0; i < 3; ++i)
        if (lat[i] > target || lat[i] < 0)
          std::printf("    cancel at %.0f%%: %.0f ms, in stage '%s'\n", at[i] * 100, lat[i],
                      stages[i].c_str());
    }
  }
  std::printf(ok ? "every gap and latency within %.0f ms\n" : "targets (%.0f ms) missed\n", target);
  return ok ? 0 : 1;
}
