#include "enet_remesher.hpp"

#include <delone_common/edge_flips.hpp>
#include <delone_common/feature_edges.hpp>
#include <delone_common/index_groups.hpp>
#include <delone_common/morton_order.hpp>
#include <delone_common/triangle_quality.hpp>
#include <delone_common/vertex_normals.hpp>
#include <delone_geometry/closest_point.hpp>

#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace delone::remesh {
namespace {

uint64_t splitmix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

} // namespace

namespace {

// Signed distance of every fine vertex to the nearest output triangle around its site (positive
// on the side the triangle's normal points to): the local approximation error (the nearest
// output triangle is almost always one of them). Only the fine vertices of sites with
// dirty[s] != 0 are measured again (all where dirty is empty); the others keep their error.
void local_errors(const SurfaceMesh& fine, const SurfaceMesh& out, const std::vector<uint32_t>& owner,
                  const std::vector<uint8_t>& dirty, std::vector<double>& error, const ProgressFn& poll) {
  const size_t ns = out.vertex_count();
  const IndexGroups fan = group_indices(out.triangles, ns, 3);
  const SurfaceMesh& m = fine;
  error.resize(m.vertex_count(), 0);
  parallel_for_polled(m.vertex_count(), 4096, poll, 0, [&](const tbb::blocked_range<size_t>& range) {
    for (size_t v = range.begin(); v != range.end(); ++v) {
      const uint32_t s = owner[v];
      if (s >= ns) {
        error[v] = 0;
        continue;
      }
      if (!dirty.empty() && !dirty[s]) continue;
      double best = std::numeric_limits<double>::infinity(), side = 0;
      const Vec3 p = m.vertex(v);
      for (uint32_t e = fan.begin(s); e < fan.end(s); ++e) {
        const auto t = out.triangle(fan.items[e]);
        const Vec3 a = out.vertex(t[0]), b = out.vertex(t[1]), c = out.vertex(t[2]);
        const Vec3 d = sub(p, closest_point_on_triangle(p, a, b, c));
        const double l = norm(d);
        if (l < best) best = l, side = dot(d, cross(sub(b, a), sub(c, a)));
      }
      error[v] = std::isfinite(best) ? (side < 0 ? -best : best) : 0;
    }
  });
}

// One Lloyd step on the fine surface: the new site of each cell (constrained sites stay).
std::vector<uint32_t> lloyd_step(const SurfaceMesh& m, const std::vector<MetricTensor>& metric,
                                 const MetricGraph& g, const FarthestPointSampler& sampler,
                                 const ProgressFn& poll) {
  const size_t n = m.vertex_count(), ns = sampler.sites().size();
  std::vector<double> weight(n, 0);
  for (size_t t = 0; t < m.triangle_count(); ++t) {
    const auto v = m.triangle(t);
    const Vec3 nrm = cross(sub(m.vertex(v[1]), m.vertex(v[0])), sub(m.vertex(v[2]), m.vertex(v[0])));
    const double area = 0.5 * norm(nrm) / 3;
    for (uint32_t i : v)
      weight[i] += area * metric_area_density(metric[i], nrm);
    tick(poll, t, 0);
  }
  std::vector<std::array<double, 4>> centroid(ns, {0, 0, 0, 0});
  for (size_t v = 0; v < n; ++v) {
    const uint32_t s = sampler.owner()[v];
    if (s >= ns) continue;
    const Vec3 p = m.vertex(v);
    for (int c = 0; c < 3; ++c)
      centroid[s][size_t(c)] += weight[v] * p[size_t(c)];
    centroid[s][3] += weight[v];
    tick(poll, v, 0);
  }
  std::vector<uint32_t> best(sampler.sites());
  std::vector<double> best_d(ns, std::numeric_limits<double>::infinity());
  for (uint32_t v = 0; v < n; ++v) {
    tick(poll, v, 0);
    const uint32_t s = sampler.owner()[v];
    if (s >= ns || g.vertex_constrained[sampler.sites()[s]] || g.vertex_constrained[v] || centroid[s][3] <= 0)
      continue;
    const Vec3 c = {centroid[s][0] / centroid[s][3], centroid[s][1] / centroid[s][3],
                    centroid[s][2] / centroid[s][3]};
    const double d = norm(sub(m.vertex(v), c));
    if (d < best_d[s]) best_d[s] = d, best[s] = v;
  }
  return best;
}

// The cells ranked for error-driven insertion, each with its worst fine vertex.
struct ErrorRanking {
  std::vector<uint32_t> order; // sites, most to gain first
  std::vector<uint32_t> worst; // per site: the fine vertex farthest from the output
};

// Cells ranked by what the vertex fit (which moves vertices along their normals) is expected
// to leave: an error all on one side of a curved part it halves, one with both signs (scan
// detail) it cannot lower below half the spread. Halfway between that estimate and the error
// itself, since the fit is held back in places (angles, curves, its reach): armadillo at 20k,
// 0.107 against 0.113 percent (seeds 1-4) for the error alone, armadillo x16 0.075 against
// 0.081 percent; the spread alone was worse on dense inputs (0.094). A candidate keeps
// `keep_off` from every site.
ErrorRanking rank_cells_by_error(const std::vector<double>& error, const FarthestPointSampler& sampler,
                                 const MetricGraph& graph, double keep_off, const ProgressFn& poll) {
  const size_t ns = sampler.sites().size();
  std::vector<double> hi(ns, 0), lo(ns, 0);
  ErrorRanking k;
  k.worst.assign(ns, 0xffffffffu);
  for (uint32_t v = 0; v < error.size(); ++v) {
    tick(poll, v, 0);
    const uint32_t s = sampler.owner()[v];
    // Curve vertices are left to the curve sampling (a site beside curve sites on a straight
    // crease would make a flat triangle).
    if (s >= ns || error[v] == 0 || sampler.distance()[v] < keep_off || graph.vertex_constrained[v]) continue;
    hi[s] = std::max(hi[s], error[v]), lo[s] = std::min(lo[s], error[v]);
    if (k.worst[s] == 0xffffffffu || std::abs(error[v]) > std::abs(error[k.worst[s]])) k.worst[s] = v;
  }
  for (uint32_t s = 0; s < ns; ++s)
    if (k.worst[s] != 0xffffffffu) k.order.push_back(s);
  auto expected = [&](uint32_t s) { return 0.25 * (hi[s] - lo[s]) + 0.5 * std::max(hi[s], -lo[s]); };
  std::sort(k.order.begin(), k.order.end(), [&](uint32_t a, uint32_t b) {
    return expected(a) > expected(b) || (expected(a) == expected(b) && a < b);
  });
  return k;
}

// One greedy net on the fine surface and its repaired dual, into r: the metric graph, the
// seeds, the greedy insertion (curves first), the dual's repair, Lloyd smoothing and
// error-driven insertion, each a stage of its own.
class NetBuilder {
public:
  NetBuilder(EnetResult& r, const EnetOptions& o, const StageFn& report_stage)
      : r_(r), o_(o), m_(r.fine.mesh), report_stage_(report_stage) {
    // The sampler's insertions can sweep the whole graph: it re-reports the current stage.
    stage_ = [this](const char* name, double f) {
      current_ = name;
      report_stage_(name, f);
    };
    // A cancellation poll for the serial loops here (the stage's fraction unchanged).
    poll_ = [this](double) { report_stage_(current_, 0); };
  }
  NetBuilder(const NetBuilder&) = delete; // stage_ and poll_ point at this

  void run() {
    build_graph();
    const size_t n = m_.vertex_count();
    r_.seed_sites = r_.greedy_sites = r_.repair_sites = r_.repair_rounds = r_.error_sites = 0;
    r_.orphans_repaired = r_.non_disk_repaired = r_.non_manifold_repaired = 0;
    r_.greedy_radius = 0;
    is_site_.assign(n, 0);
    const size_t target = o_.epsilon > 0 ? n : std::min(o_.vertices, n);
    // With adapt, part of the count is kept for the places the net approximates worst.
    const size_t reserve = o_.adapt && o_.epsilon <= 0 ? size_t(o_.error_share * double(target)) : 0;
    sample(target, reserve);
    // The dual, repaired until it is a 2-manifold (paper 002 section 5: added sites remove orphans).
    stage_("dual", 0);
    dual_ = dual();
    repair();
    smooth();
    adapt(reserve);
    finish();
  }

private:
  void build_graph() {
    stage_("graph", 0);
    r_.metric_area = metric_area(m_, r_.fine.metric);
    stage_("graph", 0.2);
    r_.graph = build_metric_graph(m_, r_.fine.metric, r_.fine.constrained,
                                  [&](double f) { stage_("graph", 0.2 + 0.4 * f); });
    stage_("graph", 0.6);
    sampler_ = std::make_unique<FarthestPointSampler>(r_.graph);
    sampler_->set_poll([this] { poll_(0); });
    stage_("graph", 1);
  }

  bool insert(uint32_t v) {
    if (is_site_[v]) return false;
    is_site_[v] = 1;
    sampler_->insert(v);
    return true;
  }

  // Corners of the constraint curves are sites from the start, then one seeded vertex; the
  // farthest vertex then reaches every component and constraint curve left (infinite first).
  size_t seed() {
    std::vector<uint32_t> corners;
    for (uint32_t c : r_.fine.corners)
      if (!is_site_[c]) is_site_[c] = 1, corners.push_back(c);
    // One Dijkstra from them all (armadillo x16's 16 corners: 0.35 s inserted one by one).
    if (!corners.empty())
      sampler_->reset(corners);
    else if (r_.fine.constrained.empty() && coarse_seeding())
      return sites_from_coarse(o_.epsilon > 0 ? m_.vertex_count() : std::max<size_t>(1, o_.vertices / 4));
    else if (m_.vertex_count() > 0)
      insert(uint32_t(splitmix(o_.seed) % m_.vertex_count()));
    return sampler_->sites().size();
  }

  // The greedy net's sites down to four times the net's radius, found on the coarse stage of
  // the fine sampling (the refinement's last stage with at most six vertices per site) and then
  // taken on by one Dijkstra from them all: the first insertions each sweep a large part of the
  // surface, and on the fine graph the first sixteenth of the sites cost as much as the rest
  // (armadillo at 20k: 8.2M vertices settled for 907k fine vertices). Their spacing is measured
  // on the coarse graph, longer than the fine one's and far above the net's radius, so the
  // net's packing radius is still set by the fine greedy sites that follow (and it is
  // measured, not assumed). Returns the sites inserted at infinite distance (one per
  // component). Not where curves are kept: started from the curves' sites, with the coarse
  // graph's paths across them, the nets came out worse (elephant at 5k: 0.32 against 0.19
  // percent; at 20k a triangle under the angle bound the repair could not mend).
  size_t sites_from_coarse(size_t limit) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    const CoarseSurface& c = r_.fine.coarse;
    const size_t nc = c.fine_vertex.size();
    const MetricGraph graph = build_metric_graph(c.mesh, c.metric, {});
    FarthestPointSampler coarse(graph);
    coarse.set_poll([this] { poll_(0); });
    coarse.insert(uint32_t(splitmix(o_.seed) % nc));
    size_t seeds = 1;
    std::vector<uint32_t> sites;
    while (coarse.sites().size() < limit) {
      const uint32_t v = coarse.farthest();
      const double d = coarse.distance()[v];
      if (d <= 4 * r_.estimated_epsilon) break;
      if (d == inf)
        ++seeds;
      else
        ++r_.greedy_sites, r_.greedy_radius = d;
      coarse.insert(v);
    }
    for (uint32_t v : coarse.sites()) {
      sites.push_back(c.fine_vertex[v]);
      is_site_[sites.back()] = 1;
    }
    sampler_->reset(sites);
    r_.fine.coarse = CoarseSurface{}; // not needed again
    return seeds;
  }

  bool coarse_seeding() const { return r_.fine.coarse.mesh.vertex_count() > 0; }

  // Greedy insertion until `target` sites or the farthest candidate is within `radius`.
  void greedy(size_t target, double radius) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    FarthestPointSampler& s = *sampler_;
    while (s.sites().size() < target) {
      const uint32_t v = s.farthest();
      const double d = s.distance()[v];
      if (d <= radius || !insert(v)) break;
      if (d == inf) {
        ++r_.seed_sites;
      } else {
        ++r_.greedy_sites;
        r_.greedy_radius = d;
      }
      // The first insertions sweep much of the graph each (tens of milliseconds).
      if ((s.sites().size() & 7) == 0) stage_("farthest point", double(s.sites().size()) / double(target));
    }
  }

  void sample(size_t target, size_t reserve) {
    stage_("farthest point", 0);
    double radius = o_.epsilon;
    const bool constrained = !r_.fine.constrained.empty();
    if (constrained && o_.epsilon <= 0) {
      // The constraint curves are sampled first, to the epsilon the count will reach (otherwise
      // a site just off a curve and a later one on it make slivers): estimated from the area.
      radius = net_epsilon(r_.metric_area, target);
    }
    r_.seed_sites = seed();
    if (constrained) {
      // The curves first, to half the epsilon (as Delaunay refinement protects boundaries: a
      // point beside a curve is then never the farthest), then only the rest of the surface, so
      // no curve vertex becomes a site just beside an interior one.
      sampler_->set_candidates(&r_.graph.vertex_constrained);
      greedy(target, 0.5 * radius);
      interior_.resize(m_.vertex_count());
      for (size_t v = 0; v < interior_.size(); ++v)
        interior_[v] = !r_.graph.vertex_constrained[v];
      sampler_->set_candidates(&interior_);
    }
    greedy(target - reserve, o_.epsilon);
  }

  VoronoiDual dual() const {
    return voronoi_dual(m_, r_.graph, sampler_->owner(), sampler_->distance(), sampler_->sites(), poll_);
  }

  void repair() {
    for (size_t round = 0; !dual_.manifold() && round < o_.repair_rounds; ++round, ++r_.repair_rounds) {
      r_.orphans_repaired += dual_.orphan_pieces;
      r_.non_disk_repaired += dual_.non_disk_cells;
      r_.non_manifold_repaired += dual_.non_manifold_edges + dual_.non_manifold_vertices +
                                  dual_.lonely_sites + dual_.missing_dual_edges + dual_.thin_boundary_loops;
      for (uint32_t v : dual_.repairs)
        if (insert(v)) ++r_.repair_sites;
      stage_("repair", double(round + 1) / double(o_.repair_rounds));
      dual_ = dual();
    }
  }

  // Lloyd relaxation of the greedy sites (not the corners and curve sites): each moves to the
  // fine vertex of its cell nearest the cell's centroid in the metric's area measure; cells
  // become rounder, so the dual's angles open up, and the covering radius changes little.
  void smooth() {
    for (size_t it = 0; it < o_.smoothing && dual_.manifold(); ++it) {
      stage_("smoothing", double(it) / double(o_.smoothing));
      std::vector<uint32_t> moved = lloyd_step(m_, r_.fine.metric, r_.graph, *sampler_, poll_);
      stage_("smoothing", (double(it) + 0.4) / double(o_.smoothing));
      // Two sites may move onto one vertex: keep the first.
      std::fill(is_site_.begin(), is_site_.end(), 0);
      std::vector<uint32_t> unique;
      for (uint32_t v : moved)
        if (!is_site_[v]) is_site_[v] = 1, unique.push_back(v);
      sampler_->reset(unique);
      stage_("smoothing", (double(it) + 0.7) / double(o_.smoothing));
      dual_ = dual();
      repair();
    }
  }

  SurfaceMesh output_positions() const {
    SurfaceMesh out;
    out.positions.reserve(3 * sampler_->sites().size());
    for (uint32_t v : sampler_->sites()) {
      const Vec3 p = m_.vertex(v);
      out.positions.insert(out.positions.end(), p.begin(), p.end());
    }
    return out;
  }

  // The sites whose cells changed since `measured` sites were measured: the new ones and their
  // neighbours in the dual (empty: all).
  std::vector<uint8_t> changed_cells(const std::vector<uint32_t>& triangles, size_t measured) const {
    std::vector<uint8_t> dirty;
    if (measured == 0) return dirty;
    const size_t ns = sampler_->sites().size();
    dirty.assign(ns, 0);
    for (size_t s = measured; s < ns; ++s)
      dirty[s] = 1;
    for (size_t t = 0; t < triangles.size(); t += 3) {
      const uint32_t* c = &triangles[t];
      if (c[0] >= measured || c[1] >= measured || c[2] >= measured)
        dirty[c[0]] = dirty[c[1]] = dirty[c[2]] = 1;
    }
    return dirty;
  }

  // Error-driven insertion: the fine vertex farthest from the output in each of the worst
  // cells becomes a site, in rounds, until the reserve is spent. Each round measures again
  // only the cells of the sites added since the last (the error-driven ones and repairs) and
  // of their neighbours: the dual changes only there.
  void adapt(size_t reserve) {
    std::vector<double> error;
    size_t measured = 0; // sites when the errors were last measured
    for (size_t round = 0; r_.error_sites < reserve && dual_.manifold() && round < (o_.adapt ? 8u : 0u);
         ++round) {
      stage_("adapt", double(r_.error_sites) / double(reserve));
      SurfaceMesh out = output_positions();
      out.triangles = dual_.triangles;
      const size_t ns = sampler_->sites().size();
      local_errors(m_, out, sampler_->owner(), changed_cells(out.triangles, measured), error, poll_);
      measured = ns;
      const ErrorRanking k = rank_cells_by_error(error, *sampler_, r_.graph, 0.5 * r_.greedy_radius, poll_);
      // No two are taken in neighbouring cells in one round (one detail seen from both sides
      // would give two sites).
      std::vector<std::vector<uint32_t>> neighbours(ns);
      for (size_t t = 0; t < dual_.triangles.size(); t += 3)
        for (int j = 0; j < 3; ++j)
          neighbours[dual_.triangles[t + size_t(j)]].push_back(dual_.triangles[t + size_t(j + 1) % 3]);
      std::vector<uint8_t> blocked(ns, 0);
      const size_t take = std::max<size_t>(1, std::min(reserve - r_.error_sites, reserve / 3 + 1));
      size_t taken = 0;
      for (size_t i = 0; i < k.order.size() && taken < take; ++i) {
        const uint32_t s = k.order[i];
        if (blocked[s]) continue;
        if (insert(k.worst[s])) ++r_.error_sites, ++taken;
        blocked[s] = 1;
        for (uint32_t t : neighbours[s])
          blocked[t] = 1;
      }
      if (taken == 0) break;
      dual_ = dual();
      repair();
    }
  }

  void finish() {
    r_.repaired = dual_.manifold();
    r_.sites = sampler_->sites();
    r_.owner = sampler_->owner();
    r_.distance = sampler_->distance();
    r_.mesh.positions = output_positions().positions;
    r_.mesh.triangles = std::move(dual_.triangles);
  }

  EnetResult& r_;
  const EnetOptions& o_;
  const SurfaceMesh& m_;
  const StageFn& report_stage_;
  const char* current_ = "graph";
  StageFn stage_;
  ProgressFn poll_;
  std::unique_ptr<FarthestPointSampler> sampler_;
  std::vector<uint8_t> is_site_, interior_;
  VoronoiDual dual_;
};

// The repair's local moves are checked one by one; its result is checked whole as well: on
// parts thinner than a cell (CAD assemblies) its collapses could pinch or join parts, and a
// smaller angle is a better answer than a surface of another topology.
void repair_angles_keeping_topology(EnetResult& r, const EnetOptions& o, const std::vector<uint8_t>& fixed,
                                    const StageFn& stage) {
  stage("angles", 0);
  AngleRepairOptions ao;
  ao.min_angle = o.min_angle;
  ao.poll = [&](double) { stage("angles", 0); };
  const SurfaceMesh mesh_before = r.mesh;
  const std::vector<uint32_t> sites_before = r.sites, owner_before = r.owner;
  const Topology before = compute_topology(r.mesh);
  r.angle_repair = repair_small_angles(r.mesh, r.sites, r.owner, r.fine.mesh, r.graph, fixed, ao);
  const Topology after = compute_topology(r.mesh);
  if (after.manifold() == before.manifold() && after.components == before.components &&
      after.boundary_loops == before.boundary_loops && after.euler == before.euler)
    return;
  r.mesh = mesh_before, r.sites = sites_before, r.owner = owner_before;
  r.angle_repair = AngleRepairStats{};
  r.angle_repair.reverted = true;
  for (size_t t = 0; t < r.mesh.triangle_count(); ++t) {
    const auto v = r.mesh.triangle(t);
    const auto a = triangle_angles(r.mesh.vertex(v[0]), r.mesh.vertex(v[1]), r.mesh.vertex(v[2]));
    r.angle_repair.remaining += *std::min_element(a.begin(), a.end()) < o.min_angle;
  }
}

// The exact cells again after the angle repair, for the radii reported: only those of sites
// that moved, are new (splits) or took in a collapsed site's cell are computed afresh.
void update_changed_cells(EnetResult& r, const std::vector<uint32_t>& net_sites,
                          const std::vector<uint32_t>& net_owner) {
  constexpr uint32_t none = 0xffffffffu;
  std::vector<uint32_t> net_index(r.fine.mesh.vertex_count(), none);
  for (uint32_t s = 0; s < net_sites.size(); ++s)
    net_index[net_sites[s]] = s;
  std::vector<uint32_t> was(r.sites.size());
  std::vector<uint8_t> dirty(r.sites.size(), 0);
  for (size_t s = 0; s < r.sites.size(); ++s) {
    was[s] = net_index[r.sites[s]];
    dirty[s] = was[s] == none;
  }
  for (size_t v = 0; v < r.owner.size(); ++v)
    if (const uint32_t s = r.owner[v]; s < r.sites.size() && net_owner[v] != was[s]) dirty[s] = 1;
  update_cells(r.graph, r.sites, dirty, r.owner, r.distance);
}

// The covering radius (and each cell's circumradius) and the packing radius of the net.
void measure_radii(EnetResult& r, const StageFn& stage) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  r.covering_radius = 0;
  r.epsilon.assign(r.sites.size(), 0.f);
  stage("packing", 0);
  for (size_t v = 0; v < r.fine.mesh.vertex_count(); ++v) {
    tick([&](double) { stage("packing", 0); }, v, 0);
    if (r.owner[v] >= r.sites.size() || r.distance[v] == inf) continue;
    r.covering_radius = std::max(r.covering_radius, r.distance[v]);
    float& e = r.epsilon[r.owner[v]];
    e = std::max(e, float(r.distance[v]));
  }
  stage("packing", 0);
  const double packing =
      packing_distance(r.graph, r.sites, r.owner, r.distance, [&](double) { stage("packing", 0); });
  r.packing_radius = r.sites.empty() ? 0 : packing;
}

// Per output vertex: whether it lies on a kept curve (corners, creases, boundaries).
std::vector<uint8_t> on_curves(const EnetResult& r) {
  std::vector<uint8_t> keep(r.sites.size());
  for (size_t s = 0; s < r.sites.size(); ++s)
    keep[s] = r.graph.vertex_constrained[r.sites[s]];
  return keep;
}

} // namespace

EnetResult build_enet(FineSurface fine, const EnetOptions& o, double estimated_epsilon,
                      const StageFn& stage) {
  EnetResult r;
  r.estimated_epsilon = estimated_epsilon;
  r.fine = std::move(fine);
  NetBuilder(r, o, stage).run();
  // Moves first, then the flips: in the other order, or with flips on both sides, the worst
  // triangles of the Hausdorff distance grew (armadillo x16 at 20k: +25 percent).
  std::vector<uint8_t> fixed(r.sites.size(), 0); // corners stay
  for (uint32_t c : r.fine.corners)
    if (auto it = std::find(r.sites.begin(), r.sites.end(), c); it != r.sites.end())
      fixed[size_t(it - r.sites.begin())] = 1;
  if (o.flip_angle > 0) {
    stage("flips", 0);
    FlipOptions fo;
    fo.max_normal_angle = o.flip_angle;
    r.flips = improve_by_flips(r.mesh, on_curves(r), fo); // edges between two curve sites stay
  }
  const std::vector<uint32_t> net_sites = r.sites, net_owner = r.owner; // the repair changes both
  if (o.min_angle > 0) repair_angles_keeping_topology(r, o, fixed, stage);
  // The exact cells again (splits too: their cells were given by euclidean distance), which
  // the covering and packing radii are read from.
  if (r.angle_repair.moves > 0 || r.angle_repair.collapses > 0 || r.angle_repair.splits > 0)
    update_changed_cells(r, net_sites, net_owner);
  if (o.fit) {
    stage("fit", 0);
    VertexFitOptions fo;
    fo.min_angle = o.min_angle;
    fo.progress = [&](double f) { stage("fit", f); };
    r.fit = fit_vertices(r.mesh, r.owner, r.fine.mesh, on_curves(r), fo); // curve vertices stay
  }
  measure_radii(r, stage);
  return r;
}

} // namespace delone::remesh
