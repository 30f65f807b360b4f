// voronoi.diagram through the public ABI: each output checked on its own faces (areas, the
// cells' connected pieces counted again from _REGION, each face's nearest site on a sphere),
// sites given or sampled, orphans found and repaired, and the messages of bad parameters.
#include "shape_mesh.hpp"
#include "test_engine.hpp"
#include "test_paths.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

using namespace delone;

namespace {

using test::engine;

struct Diagram {
  Mesh mesh{nullptr};
  nlohmann::json report;
  std::vector<double> xyz;
  std::vector<uint32_t> triangles, region;
};

Diagram diagram(const Mesh& input, const nlohmann::json& params, const Mesh* sites = nullptr) {
  Diagram d;
  std::vector<const Mesh*> inputs = {&input};
  if (sites) inputs.push_back(sites);
  RunResult r = engine().run("voronoi.diagram", params.dump(), inputs);
  EXPECT_EQ(r.status, DELONE_OK) << r.message;
  if (r.status != DELONE_OK) return d;
  d.report = nlohmann::json::parse(r.report_json)["voronoi"];
  d.mesh = std::move(r.output);
  d.xyz = d.mesh.positions();
  d.triangles = d.mesh.triangles();
  d.region = d.mesh.attribute<uint32_t>("_REGION", DELONE_DOMAIN_FACE);
  return d;
}

double triangle_area(const std::vector<double>& x, const uint32_t* t) {
  double e1[3], e2[3];
  for (int k = 0; k < 3; ++k)
    e1[k] = x[3 * t[1] + k] - x[3 * t[0] + k], e2[k] = x[3 * t[2] + k] - x[3 * t[0] + k];
  const double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
  return 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
}

// Connected pieces of each region over the output's faces sharing an edge, counted here from
// the faces alone.
std::map<uint32_t, size_t> pieces_per_region(const Diagram& d) {
  const size_t nt = d.region.size();
  std::vector<uint32_t> parent(nt);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t x) {
    while (parent[x] != x)
      x = parent[x] = parent[parent[x]];
    return x;
  };
  std::map<std::pair<uint32_t, uint32_t>, uint32_t> edge_face;
  for (uint32_t t = 0; t < nt; ++t)
    for (int j = 0; j < 3; ++j) {
      uint32_t a = d.triangles[3 * t + j], b = d.triangles[3 * t + (j + 1) % 3];
      if (a > b) std::swap(a, b);
      const auto [it, fresh] = edge_face.emplace(std::make_pair(a, b), t);
      if (!fresh && d.region[it->second] == d.region[t]) parent[find(t)] = find(it->second);
    }
  std::map<uint32_t, std::set<uint32_t>> roots;
  for (uint32_t t = 0; t < nt; ++t)
    roots[d.region[t]].insert(find(t));
  std::map<uint32_t, size_t> out;
  for (const auto& [r, set] : roots)
    out[r] = set.size();
  return out;
}

// On the unit sphere, geodesic distance is the angle: each face's centroid belongs to the site
// of the largest dot product. The cells match it on all but a sliver of area at the boundaries:
// Dijkstra's paths along the fine sampling's edges are a few percent longer than geodesics in
// some directions (refining does not remove that), which moves a boundary by as much of the
// cell's radius (measured: 2.4 percent of the area at the default resolution, 2.0-2.2 at 8-16).
TEST(VoronoiDiagram, SphereCellsAreTheGeodesicVoronoiCells) {
  const test::Shape s = test::icosphere(1, 4);
  const Mesh sphere = test::to_mesh(s);
  const Diagram d = diagram(sphere, {{"metric", "euclidean"}, {"site_count", 60}, {"seed", 5}});
  ASSERT_EQ(d.report["cells"], 60);
  EXPECT_EQ(d.report["orphan_cells"], 0);
  std::vector<std::array<double, 3>> sites;
  for (const auto& c : d.report["sites"])
    sites.push_back({c["position"][0], c["position"][1], c["position"][2]});
  double total = 0, wrong = 0, input_area = 0;
  for (size_t t = 0; t < s.triangles.size() / 3; ++t)
    input_area += triangle_area(s.positions, s.triangles.data() + 3 * t);
  std::vector<double> area(60, 0);
  for (size_t t = 0; t < d.region.size(); ++t) {
    const uint32_t* v = d.triangles.data() + 3 * t;
    const double a = triangle_area(d.xyz, v);
    double g[3] = {0, 0, 0};
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k)
        g[k] += d.xyz[3 * v[i] + k] / 3;
    size_t best = 0;
    for (size_t i = 1; i < sites.size(); ++i)
      if (g[0] * sites[i][0] + g[1] * sites[i][1] + g[2] * sites[i][2] >
          g[0] * sites[best][0] + g[1] * sites[best][1] + g[2] * sites[best][2])
        best = i;
    wrong += best != d.region[t] ? a : 0;
    total += a;
    area[d.region[t]] += a;
  }
  EXPECT_NEAR(total, input_area, 1e-9 * input_area); // the cut keeps the surface
  EXPECT_LT(wrong / total, 0.03);
  for (size_t i = 0; i < 60; ++i) {
    EXPECT_NEAR(d.report["sites"][i]["area"].get<double>(), area[i], 1e-9);
    EXPECT_GT(area[i], 0.2 * total / 60); // an enet's cells are of like size
  }
  for (const auto& [r, n] : pieces_per_region(d))
    EXPECT_EQ(n, 1u) << "region " << r;
  EXPECT_EQ(pieces_per_region(d).size(), 60u);
}

TEST(VoronoiDiagram, SitesGivenAsVertexIdsOrAsASecondInput) {
  const test::Shape s = test::torus(1, 0.4, 48, 24);
  const Mesh torus = test::to_mesh(s);
  const Diagram by_id = diagram(torus, {{"metric", "curvature"}, {"sites", {0, 300, 700, 1000}}});
  ASSERT_EQ(by_id.report["cells"], 4);
  const std::vector<int> ids = {0, 300, 700, 1000};
  for (size_t i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(by_id.report["sites"][i]["position"][k].get<double>(), s.positions[3 * ids[i] + k], 1e-12);
  for (const auto& [r, n] : pieces_per_region(by_id))
    EXPECT_EQ(n, 1u);

  Mesh points;
  points.set_positions({1.4, 0, 0, -1.4, 0, 0, 0, 0.6, 0.4});
  const Diagram by_points = diagram(torus, {{"metric", "euclidean"}}, &points);
  ASSERT_EQ(by_points.report["cells"], 3);
  EXPECT_NEAR(by_points.report["sites"][0]["position"][0].get<double>(), 1.4, 0.05);
}

// Labelle-Shewchuk diagrams with tensors from fandisk's curvature have orphans; repair adds
// sites until every cell is one piece, as counted again on the output's faces.
TEST(VoronoiDiagram, LabelleShewchukOrphansOnFandiskAreFoundAndRepaired) {
  const Mesh fandisk = Mesh::read(test::mesh_path("fandisk.off"));
  const Diagram found = diagram(fandisk, {{"metric", "labelle_shewchuk"}, {"site_count", 200}});
  const size_t orphans = found.report["orphan_cells"];
  EXPECT_GT(orphans, 0u);
  size_t split = 0;
  for (const auto& [r, n] : pieces_per_region(found))
    split += n > 1;
  EXPECT_EQ(split, orphans); // the report's orphans are the output's split regions
  EXPECT_EQ(found.report["orphans"].size(), orphans);

  const Diagram repaired =
      diagram(fandisk, {{"metric", "labelle_shewchuk"}, {"site_count", 200}, {"repair_orphans", true}});
  EXPECT_EQ(repaired.report["orphan_cells"], 0);
  EXPECT_EQ(repaired.report["orphans_found"]["cells"], orphans);
  EXPECT_GT(repaired.report["repair"]["sites_added"].get<size_t>(), 0u);
  EXPECT_EQ(repaired.report["cells"].get<size_t>(),
            200 + repaired.report["repair"]["sites_added"].get<size_t>());
  for (const auto& [r, n] : pieces_per_region(repaired))
    EXPECT_EQ(n, 1u) << "region " << r;
}

// The SEG diagram of the normal lift (x(p) = (p, w n(p))): cells split at fandisk's creases,
// where the lift jumps, and every output region is one piece when the report says so.
TEST(VoronoiDiagram, SegDiagramOfTheNormalLiftAgreesWithItsOwnOutput) {
  const Mesh fandisk = Mesh::read(test::mesh_path("fandisk.off"));
  const Diagram d = diagram(
      fandisk, {{"metric", "seg"}, {"site_count", 150}, {"seg_weights", {0.1}}, {"repair_orphans", true}});
  EXPECT_EQ(d.report["seg"]["dimension"], 6);
  EXPECT_EQ(d.report["orphan_cells"], 0);
  for (const auto& [r, n] : pieces_per_region(d))
    EXPECT_EQ(n, 1u) << "region " << r;
  const std::vector<float> colour = d.mesh.attribute<float>("COLOR_0", DELONE_DOMAIN_FACE);
  ASSERT_EQ(colour.size(), 4 * d.region.size());
  std::map<uint32_t, std::array<float, 3>> by_region;
  for (size_t t = 0; t < d.region.size(); ++t) {
    const std::array<float, 3> c = {colour[4 * t], colour[4 * t + 1], colour[4 * t + 2]};
    const auto [it, fresh] = by_region.emplace(d.region[t], c);
    EXPECT_EQ(it->second, c); // one colour per cell
  }
}

TEST(VoronoiDiagram, BadParametersAndInputsEndWithTheReason) {
  const test::Shape s = test::icosphere(1, 2);
  const Mesh sphere = test::to_mesh(s);
  auto message = [&](const nlohmann::json& p) {
    return engine().run("voronoi.diagram", p.dump(), {&sphere}).message;
  };
  EXPECT_EQ(message({{"sites", {0, 100000}}}),
            "voronoi.diagram: site vertex 100000 is not a vertex of the input (162 vertices)");
  EXPECT_EQ(
      message({{"metric", "seg"}, {"seg_attributes", {"_MISSING"}}}),
      "voronoi.diagram: seg_attributes names '_MISSING', which the input has not as a vertex attribute");
  EXPECT_EQ(message({{"metric", "seg"}, {"seg_scaling", "table"}, {"seg_table", {{0, 0}, {1, 1}, {2, 4}}}}),
            "voronoi.diagram: the SEG scaling must have d(r) / r non-increasing at sample 2 (r = 2)");
  EXPECT_EQ(
      message({{"metric", "seg"}, {"seg_attributes", {"NORMAL", "NORMAL"}}, {"seg_weights", {1, 2, 3}}}),
      "voronoi.diagram: seg_weights has 3 weights for 2 seg_attributes (give one each, or one for all)");
  Mesh points;
  points.set_positions(s.positions);
  const RunResult r = engine().run("voronoi.diagram", "{}", {&points});
  EXPECT_NE(r.status, DELONE_OK);
  EXPECT_EQ(r.message, "'voronoi.diagram' needs a triangle mesh, but the input is a point set");
}

} // namespace

namespace {

// A 6 x 6 grid graph whose third column of edges is twice as long (the paper's first example
// of section 5.1): the fit stretches the square there, and the SEG diagram of sites spread
// evenly in the plane has slimmer cells in that column.
TEST(VoronoiFitEmbedding, AFittedEmbeddingIsWrittenAndDrivesTheSegDiagram) {
  nlohmann::json points = nlohmann::json::array(), edges = nlohmann::json::array();
  const int n = 6;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      points.push_back({i / double(n - 1), j / double(n - 1)});
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int a = i * n + j;
      if (i + 1 < n) edges.push_back({a, a + n, i == 2 ? 0.4 : 0.2});
      if (j + 1 < n) edges.push_back({a, a + 1, 0.2});
    }
  RunResult fit =
      engine().run("voronoi.fit_embedding",
                   nlohmann::json{{"graph", edges}, {"graph_points", points}, {"dimension", 4}}.dump(), {});
  ASSERT_EQ(fit.status, DELONE_OK) << fit.message;
  const nlohmann::json f = nlohmann::json::parse(fit.report_json)["fit"];
  EXPECT_LT(f["relative_error"].get<double>(), 0.01);
  EXPECT_EQ(f["polygon_inequality"]["violations"], 0);
  EXPECT_EQ(f["lengths"].size(), 60u);
  const std::vector<float> seg = fit.output.attribute<float>("_SEG");
  EXPECT_EQ(seg.size(), 2 * fit.output.vertex_count());
  EXPECT_EQ(fit.output.vertex_count(), 65u * 65u);

  // The SEG diagram of the fitted square: cells in the long column (u in [0.4, 0.6]) are
  // narrower along u than elsewhere, as the fitted lengths ask.
  const Diagram d =
      diagram(fit.output, {{"metric", "seg"}, {"seg_attributes", {"_SEG"}}, {"site_count", 80}});
  ASSERT_EQ(d.report["cells"], 80);
  std::map<uint32_t, std::pair<double, double>> u_range;
  std::map<uint32_t, double> u_sum, count;
  for (size_t t = 0; t < d.region.size(); ++t) {
    const uint32_t r = d.region[t];
    for (int k = 0; k < 3; ++k) {
      const double u = d.xyz[3 * d.triangles[3 * t + k]];
      auto [it, fresh] = u_range.emplace(r, std::make_pair(u, u));
      it->second.first = std::min(it->second.first, u), it->second.second = std::max(it->second.second, u);
      u_sum[r] += u, count[r] += 1;
    }
  }
  double inside = 0, outside = 0, ni = 0, no = 0;
  for (const auto& [r, range] : u_range) {
    const double centre = u_sum[r] / count[r];
    const double width = range.second - range.first;
    if (centre > 0.42 && centre < 0.58) inside += width, ++ni;
    if (centre < 0.3 || centre > 0.7) outside += width, ++no;
  }
  ASSERT_GT(ni, 0);
  ASSERT_GT(no, 0);
  EXPECT_LT(inside / ni, 0.8 * outside / no)
      << "cells in the long column " << inside / ni << " wide, elsewhere " << outside / no;
}

TEST(VoronoiFitEmbedding, BadGraphsAndSurfaceInputsEndWithTheReason) {
  auto message = [](const nlohmann::json& p, const std::vector<const Mesh*>& in = {}) {
    return engine().run("voronoi.fit_embedding", p.dump(), in).message;
  };
  EXPECT_EQ(message({{"graph_points", {{0, 0}, {1.5, 0}}}, {"graph", {{0, 1, 1.0}}}}),
            "voronoi.fit_embedding: the distance graph has point 1 at (1.5, 0), outside [0, 1]^2");
  EXPECT_EQ(message({{"graph_points", {{0, 0}, {1, 0}}}, {"graph", {{0, 5, 1.0}}}}),
            "voronoi.fit_embedding: the distance graph has edge 0 to a missing point (5 of 2)");
  EXPECT_EQ(message({{"graph_file", "/nonexistent/graph.json"}}),
            "voronoi.fit_embedding: cannot open graph_file '/nonexistent/graph.json'");
  const Mesh sphere = test::to_mesh(test::icosphere(1, 1));
  EXPECT_EQ(
      message(nlohmann::json::object(), {&sphere}),
      "voronoi.fit_embedding: a surface needs target lengths: length_attribute (a density on the mesh's "
      "edges), or graph / graph_file over its vertex ids");
  EXPECT_EQ(message({{"length_attribute", "_RHO"}}, {&sphere}),
            "voronoi.fit_embedding: length_attribute '_RHO' is not a float vertex attribute of the input");
}

// On a sphere, target lengths those of a known embedding x(p) = (p, f(p)) with
// f = 0.5 sin 3z + 0.3 xy, given as a graph over the mesh's edges: one fitted field (m = 4)
// brings the error well below that of the position alone, and the fitted _SEG drives an SEG
// diagram. A length density of 1 (the mesh's own lengths) fits the flat lift.
TEST(VoronoiFitEmbedding, ASurfaceEmbeddingFitsTheLengthsOfAKnownLift) {
  const test::Shape s = test::icosphere(1, 3);
  Mesh sphere = test::to_mesh(s);
  auto f = [&](size_t v) {
    const double x = s.positions[3 * v], y = s.positions[3 * v + 1], z = s.positions[3 * v + 2];
    return 0.5 * std::sin(3 * z) + 0.3 * x * y;
  };
  nlohmann::json edges = nlohmann::json::array();
  std::set<std::pair<uint32_t, uint32_t>> seen;
  for (size_t t = 0; t < s.triangles.size() / 3; ++t)
    for (int j = 0; j < 3; ++j) {
      uint32_t a = s.triangles[3 * t + j], b = s.triangles[3 * t + (j + 1) % 3];
      if (a > b) std::swap(a, b);
      if (!seen.insert({a, b}).second) continue;
      double l2 = (f(a) - f(b)) * (f(a) - f(b));
      for (int k = 0; k < 3; ++k)
        l2 += (s.positions[3 * a + k] - s.positions[3 * b + k]) *
              (s.positions[3 * a + k] - s.positions[3 * b + k]);
      edges.push_back({a, b, std::sqrt(l2)});
    }
  RunResult fit = engine().run("voronoi.fit_embedding",
                               nlohmann::json{{"graph", edges}, {"dimension", 4}}.dump(), {&sphere});
  ASSERT_EQ(fit.status, DELONE_OK) << fit.message;
  const nlohmann::json r = nlohmann::json::parse(fit.report_json)["fit"];
  EXPECT_EQ(r["domain"], "surface");
  EXPECT_EQ(r["edges"], edges.size());
  EXPECT_GT(r["initial_error"].get<double>(), 0.05) << r.dump();
  // Lengths fix a field only up to its sign on each side of a fold, so a fit can settle in a
  // folded local minimum; of five smooth starts the best here reaches 0.020 from 0.131.
  EXPECT_LT(r["relative_error"].get<double>(), 0.25 * r["initial_error"].get<double>()) << r.dump();
  EXPECT_EQ(fit.output.attribute<float>("_SEG").size(), s.positions.size() / 3);
  const Diagram d =
      diagram(fit.output, {{"metric", "seg"}, {"seg_attributes", {"_SEG"}}, {"site_count", 40}});
  EXPECT_EQ(d.report["cells"], 40);
  EXPECT_EQ(d.report["seg"]["dimension"], 4);

  sphere.set_attribute("_RHO", DELONE_DOMAIN_VERTEX, 1, std::vector<float>(s.positions.size() / 3, 1.0f));
  RunResult flat =
      engine().run("voronoi.fit_embedding", nlohmann::json{{"length_attribute", "_RHO"}}.dump(), {&sphere});
  ASSERT_EQ(flat.status, DELONE_OK) << flat.message;
  const nlohmann::json rf = nlohmann::json::parse(flat.report_json)["fit"];
  EXPECT_LT(rf["initial_error"].get<double>(), 1e-12);
  EXPECT_LT(rf["relative_error"].get<double>(), 0.01) << rf.dump();
}

} // namespace
