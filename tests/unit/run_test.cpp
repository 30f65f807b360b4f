// delone_run: progress, cancellation (by callback and by another thread), the report, and
// concurrent runs.
#include "shape_mesh.hpp"
#include "test_paths.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>

using namespace delone;

namespace {

class Run : public ::testing::Test {
protected:
  Engine engine{test::test_plugin_dir("misbehaving").c_str(), DELONE_ENGINE_NO_DEFAULT_PLUGINS};
  Mesh mesh = test::to_mesh(test::icosphere(1, 1));
};

TEST_F(Run, ProgressIsMonotoneWithStagesAndTheReportHasTimings) {
  std::vector<double> fractions;
  std::vector<std::string> stages;
  RunResult r = engine.run("test.slow", R"({"seconds": 0.2})", {&mesh}, [&](double f, const char* s) {
    fractions.push_back(f);
    if (stages.empty() || stages.back() != s) stages.push_back(s);
    return false;
  });
  ASSERT_EQ(r.status, DELONE_OK) << r.message;
  ASSERT_GT(fractions.size(), 10u);
  for (size_t i = 1; i < fractions.size(); ++i)
    EXPECT_GE(fractions[i], fractions[i - 1]);
  EXPECT_EQ(stages, (std::vector<std::string>{"first half", "second half"}));
  const auto report = nlohmann::json::parse(r.report_json);
  EXPECT_EQ(report["operation"], "test.slow");
  EXPECT_EQ(report["status"], "ok");
  EXPECT_EQ(report["spun"], true);
  EXPECT_GE(report["timings"]["total"].get<double>(), 0.2);
  EXPECT_EQ(report["inputs"][0]["triangles"], 80);
}

TEST_F(Run, ANonZeroProgressAnswerCancels) {
  int calls = 0;
  const auto start = std::chrono::steady_clock::now();
  RunResult r = engine.run("test.slow", R"({"seconds": 30})", {&mesh},
                           [&](double, const char*) { return ++calls >= 5; });
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  EXPECT_EQ(r.status, DELONE_ERROR_CANCELLED);
  EXPECT_EQ(r.message, "operation 'test.slow' was cancelled");
  EXPECT_EQ(calls, 5);
  EXPECT_EQ(nlohmann::json::parse(r.report_json)["status"], "cancelled");
}

TEST_F(Run, CancelFromAnotherThread) {
  Job job;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    job.cancel();
  });
  const auto start = std::chrono::steady_clock::now();
  RunResult r = engine.run("test.slow", R"({"seconds": 30})", {&mesh}, {}, {}, &job);
  canceller.join();
  EXPECT_EQ(r.status, DELONE_ERROR_CANCELLED);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  EXPECT_TRUE(delone_job_cancelled(job.get()));
}

// The operation runs on a thread of its own; the host's callbacks come on the thread that
// called run, in order, and at least every 100 ms (tolerance for a loaded machine: 300 ms)
// though the plugin says nothing for 0.6 s and reported from a thread of its own.
TEST_F(Run, CallbacksComeOnTheCallingThreadAndKeepComingWhileThePluginIsSilent) {
  using clock = std::chrono::steady_clock;
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<std::string> events;
  bool all_on_caller = true;
  double longest = 0;
  size_t calls = 0;
  auto last = clock::now();
  RunResult r = engine.run(
      "test.silent", R"({"seconds": 0.6})", {&mesh},
      [&](double f, const char* stage) {
        all_on_caller &= std::this_thread::get_id() == caller;
        const auto now = clock::now();
        longest = std::max(longest, std::chrono::duration<double>(now - last).count());
        last = now;
        ++calls;
        if (events.empty() || events.back() != stage) events.push_back(stage);
        EXPECT_DOUBLE_EQ(f, 0.25);
        return false;
      },
      [&](delone_log_level, const char* message) {
        all_on_caller &= std::this_thread::get_id() == caller;
        events.push_back(std::string("log: ") + message);
      });
  ASSERT_EQ(r.status, DELONE_OK) << r.message;
  EXPECT_TRUE(all_on_caller);
  EXPECT_EQ(events,
            (std::vector<std::string>{"from a worker", "log: logged from a worker", "from a worker"}));
  EXPECT_GE(calls, 4u); // 0.6 s of silence: a repeat every 100 ms
  EXPECT_LT(longest, 0.3);
}

TEST_F(Run, NoProgressAfterTheCallbackSaidStop) {
  int calls = 0, after = 0;
  RunResult r = engine.run("test.slow", R"({"seconds": 30})", {&mesh}, [&](double, const char*) {
    if (calls >= 3) ++after;
    return ++calls >= 3;
  });
  EXPECT_EQ(r.status, DELONE_ERROR_CANCELLED);
  EXPECT_EQ(after, 0);
}

TEST_F(Run, LogMessagesReachTheSink) {
  std::vector<std::string> lines;
  RunResult r = engine.run("test.echo", R"({"mode": "fast"})", {&mesh}, {},
                           [&](delone_log_level level, const char* msg) {
                             EXPECT_EQ(level, DELONE_LOG_INFO);
                             lines.push_back(msg);
                           });
  ASSERT_EQ(r.status, DELONE_OK);
  EXPECT_EQ(lines, (std::vector<std::string>{"echo running"}));
  ASSERT_TRUE(r.has_output);
  EXPECT_EQ(r.output.positions(), mesh.positions());
  EXPECT_EQ(nlohmann::json::parse(r.report_json)["output"]["vertices"], mesh.vertex_count());
}

TEST_F(Run, InputCountAndEmptyInputsAreChecked) {
  RunResult r = engine.run("test.echo", R"({"mode": "fast"})", {});
  EXPECT_EQ(r.status, DELONE_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(r.message, "'test.echo' takes 1 input mesh(es), got 0");
  Mesh empty;
  r = engine.run("test.echo", R"({"mode": "fast"})", {&empty});
  EXPECT_EQ(r.status, DELONE_ERROR_BAD_INPUT);
  EXPECT_EQ(r.message, "input 0 is empty (no vertices)");
}

TEST_F(Run, ConcurrentRunsOnDifferentMeshes) {
  Engine measure(test::plugin_dir().c_str(), DELONE_ENGINE_NO_DEFAULT_PLUGINS);
  std::vector<Mesh> meshes;
  for (int i = 0; i < 4; ++i)
    meshes.push_back(test::to_mesh(test::icosphere(1.0 + i, 3)));
  std::vector<RunResult> results(4);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i)
    threads.emplace_back([&, i] { results[i] = measure.run("measure.quality", "{}", {&meshes[i]}); });
  for (auto& t : threads)
    t.join();
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(results[i].status, DELONE_OK) << results[i].message;
    const auto q = nlohmann::json::parse(results[i].report_json)["quality"];
    const double r = 1.0 + i;
    EXPECT_NEAR(q["area"].get<double>(), 4 * M_PI * r * r, 0.02 * 4 * M_PI * r * r);
  }
}

// Eight runs of four operations on eight CGAL meshes, at once in one engine, give the bytes
// the same runs give one after another (positions, triangles, every attribute, the report but
// for its timings).
TEST(RunLoad, EightConcurrentRunsGiveTheSerialBytes) {
  Engine e(test::plugin_dir().c_str(), DELONE_ENGINE_NO_DEFAULT_PLUGINS);
  const char* names[] = {"fandisk", "elephant", "knot1", "cactus", "bunny00", "armadillo", "bull", "camel"};
  const char* ops[][2] = {{"remesh.enet", R"({"vertices": 1500})"},
                          {"surface.mesh", R"({"size": 0.02, "distance": 0.002})"},
                          {"normals.estimate", "{}"},
                          {"voronoi.diagram", R"({"site_count": 200})"}};
  std::vector<Mesh> meshes;
  for (const char* n : names)
    meshes.push_back(Mesh::read(test::mesh_path(std::string(n) + ".off")));
  const auto fingerprint = [](const RunResult& r) {
    std::string bytes = std::string(delone_status_name(r.status)) + r.message;
    if (r.has_output) {
      const auto p = r.output.positions();
      const auto t = r.output.triangles();
      bytes.append(reinterpret_cast<const char*>(p.data()), p.size() * sizeof(double));
      bytes.append(reinterpret_cast<const char*>(t.data()), t.size() * sizeof(uint32_t));
      for (const auto& a : r.output.attributes()) {
        bytes += a.name;
        const auto v = r.output.attribute<uint32_t>(a.name, a.domain); // the raw 4-byte values
        bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(uint32_t));
      }
    }
    nlohmann::json report = nlohmann::json::parse(r.report_json);
    report.erase("timings");
    return bytes + report.dump();
  };
  std::vector<std::string> serial(8), concurrent(8);
  for (int i = 0; i < 8; ++i)
    serial[i] = fingerprint(e.run(ops[i % 4][0], ops[i % 4][1], {&meshes[i]}));
  std::vector<std::thread> threads;
  for (int i = 0; i < 8; ++i)
    threads.emplace_back(
        [&, i] { concurrent[i] = fingerprint(e.run(ops[i % 4][0], ops[i % 4][1], {&meshes[i]})); });
  for (auto& t : threads)
    t.join();
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(serial[i].rfind("ok", 0), 0u)
        << ops[i % 4][0] << " on " << names[i] << ": " << serial[i].substr(0, 200);
    EXPECT_TRUE(serial[i] == concurrent[i])
        << ops[i % 4][0] << " on " << names[i] << " differs when run concurrently";
  }
}

} // namespace
