// Cancellation latency and progress cadence of every operation (issue 21, item 6): each
// operation runs once to completion, recording the longest wall-clock gap between progress
// callbacks, then three times cancelled from its progress callback at 10, 50 and 90 percent,
// measuring the time from the cancelling answer to the run's return. Targets: every gap and
// every latency at most 200 ms. Prints a table; exits 1 if a target is missed.
//
// Then 19 cancels from another thread at evenly spaced moments: the worst latency of those
// ("timed max") bounds what a user pressing Cancel at any moment waits.
//
//   delone_bench_cancellation MESHES_DIR [target_ms [OP,OP,...]]
#include <delone/delone.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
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
  double last_fraction = 0;
  // DELONE_BENCH_TRACE=ms prints every gap longer than that, with the fractions around it.
  const char* trace = std::getenv("DELONE_BENCH_TRACE");
  const double trace_ms = trace ? std::atof(trace) : -1;
  const auto r = e.run(c.op, c.params, in, [&](double f, const char* stage) {
    const auto now = Clock::now();
    if (trace_ms >= 0 && ms(now - last) > trace_ms)
      std::fprintf(stderr, "  gap %.0f ms: %s %.4f -> %s %.4f\n", ms(now - last), last_stage.c_str(),
                   last_fraction, stage, f);
    last_fraction = f;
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

// The worst latency of `count` cancels sent from another thread at evenly spaced moments of a
// run that takes `total_ms` (the progress-driven cancels above land where an operation
// reports; these land anywhere, between its polls too). -1 if no run was still going.
double worst_timed_cancel(const delone::Engine& e, const Case& c, const std::vector<const delone::Mesh*>& in,
                          double total_ms, int count, double& at_ms) {
  double worst = -1;
  for (int k = 1; k <= count; ++k) {
    const double when = total_ms * k / (count + 1);
    delone::Job job;
    std::atomic<bool> sent{false};
    Clock::time_point asked{};
    std::string stage = "(start)", at_cancel;
    std::thread timer([&] {
      std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(when));
      asked = Clock::now();
      sent = true;
      job.cancel();
    });
    const auto r = e.run(
        c.op, c.params, in,
        [&](double, const char* s) {
          if (sent && at_cancel.empty()) at_cancel = stage;
          stage = s;
          return false;
        },
        {}, &job);
    const auto end = Clock::now();
    timer.join();
    if (r.status != DELONE_ERROR_CANCELLED || !sent) continue;
    const double latency = ms(end - asked);
    if (std::getenv("DELONE_BENCH_TRACE"))
      std::fprintf(stderr, "  timed cancel at %.0f ms (stage %s): %.0f ms\n", when,
                   at_cancel.empty() ? stage.c_str() : at_cancel.c_str(), latency);
    if (latency > worst) worst = latency, at_ms = when;
  }
  return worst;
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
    std::fprintf(stderr, "usage: %s MESHES_DIR [target_ms [OP,OP,...]]\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const double target = argc > 2 ? std::atof(argv[2]) : 200.0;
  const std::string only = argc > 3 ? "," + std::string(argv[3]) + "," : "";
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
  std::printf("%-22s %9s %10s  %-44s %8s %8s %8s %9s\n", "operation", "run (ms)", "max gap", "where",
              "cancel10", "cancel50", "cancel90", "timed max");
  for (const Case& c : cases) {
    if (!only.empty() && only.find("," + c.op + ",") == std::string::npos) continue;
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
    double timed_at = 0;
    const double timed = worst_timed_cancel(engine, c, in, whole.total_ms, 19, timed_at);
    std::printf("%-22s %9.0f %10.0f  %-44.44s %8.0f %8.0f %8.0f %9.0f%s\n", c.op.c_str(), whole.total_ms,
                whole.max_gap_ms, whole.gap_stage.c_str(), lat[0], lat[1], lat[2], timed,
                whole.status == DELONE_OK
                    ? ""
                    : (" (" + std::string(delone_status_name(whole.status)) + ")").c_str());
    const double worst = std::max({lat[0], lat[1], lat[2]});
    if (whole.max_gap_ms > target || worst > target || timed > target ||
        std::min({lat[0], lat[1], lat[2]}) < 0) {
      ok = false;
      if (timed > target) std::printf("    timed cancel at %.0f ms: %.0f ms\n", timed_at, timed);
      for (int i = 0; i < 3; ++i)
        if (lat[i] > target || lat[i] < 0)
          std::printf("    cancel at %.0f%%: %.0f ms, in stage '%s'\n", at[i] * 100, lat[i],
                      stages[i].c_str());
    }
  }
  std::printf(ok ? "every gap and latency within %.0f ms\n" : "targets (%.0f ms) missed\n", target);
  return ok ? 0 : 1;
}
