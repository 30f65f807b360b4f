#include "angle_repair.hpp"

#include <delone_common/triangle_fans.hpp>
#include <delone_common/triangle_quality.hpp>
#include <delone_geometry/closest_point.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

namespace delone::remesh {
namespace {

constexpr uint32_t none = 0xffffffffu;
constexpr double gain = 0.5; // degrees an operation must add to the smallest angle it changes

Vec3 normal_of(const Vec3& a, const Vec3& b, const Vec3& c) {
  return cross(sub(b, a), sub(c, a));
}

// Not turned over: within 60 degrees of the triangle it replaces (and not degenerate).
bool keeps_facing(const Vec3& before, const Vec3& after) {
  const double la = norm(after);
  return la > 0 && dot(before, after) > 0.5 * norm(before) * la;
}

class AngleRepair {
public:
  AngleRepair(SurfaceMesh& out, std::vector<uint32_t>& sites, std::vector<uint32_t>& owner,
              const SurfaceMesh& fine, const MetricGraph& graph, const std::vector<uint8_t>& fixed,
              const AngleRepairOptions& o)
      : out_(out), fans_(out.triangles, sites.size()), sites_(sites), owner_(owner), fine_(fine),
        graph_(graph), fixed_(fixed), o_(o) {
    const size_t ns = sites_.size();
    cell_.resize(ns);
    for (uint32_t v = 0; v < fine_.vertex_count(); ++v) {
      if (owner_[v] < ns) cell_[owner_[v]].push_back(v);
      tick(o_.poll, v, 0);
    }
    is_site_.assign(fine_.vertex_count(), 0);
    for (uint32_t v : sites_)
      is_site_[v] = 1;
    vertex_alive_.assign(ns, 1);
    alive_vertices_ = ns;
    max_collapses_ = size_t(o_.collapse_share * double(ns));
    double worst = 0;
    for (uint32_t lo = 0; lo < ns; lo += 2048) { // a poll between blocks of cells
      worst = std::max(
          worst, tbb::parallel_reduce(
                     tbb::blocked_range<uint32_t>(lo, uint32_t(std::min<size_t>(ns, lo + 2048)), 256), 0.0,
                     [&](const tbb::blocked_range<uint32_t>& r, double e) {
                       for (uint32_t s = r.begin(); s != r.end(); ++s)
                         e = std::max(e, cell_error(s));
                       return e;
                     },
                     [](double x, double y) { return std::max(x, y); }));
      if (o_.poll) o_.poll(0);
    }
    tolerance_ = o_.error_share * worst;
  }

  AngleRepairStats run() {
    const size_t count = sites_.size();
    repair_rounds();
    // Splits restore the count the collapses took; then the triangles they changed are
    // worked on once more.
    restore_count(count);
    repair_rounds();
    restore_count(count);
    for (uint32_t t = 0; t < out_.triangle_count(); ++t)
      if (fans_.alive(t) && angle(t) < o_.min_angle)
        ++(at_input_corner(t) ? stats_.corner_exempt : stats_.remaining);
    compact();
    return stats_;
  }

private:
  void repair_rounds() {
    for (int round = 0; round < o_.rounds; ++round) {
      std::vector<std::pair<double, uint32_t>> bad;
      for (uint32_t t = 0; t < out_.triangle_count(); ++t)
        if (fans_.alive(t) && angle(t) < o_.min_angle && !at_input_corner(t)) bad.push_back({angle(t), t});
      std::sort(bad.begin(), bad.end());
      size_t changed = 0;
      for (size_t i = 0; i < bad.size(); ++i) {
        const uint32_t t = bad[i].second;
        if ((i & 63) == 63 && o_.poll) o_.poll(0);
        if (!fans_.alive(t) || angle(t) >= o_.min_angle) continue;
        if (flip_one(t) || move_one(t) || collapse_an_edge(t) || split_an_edge(t)) ++changed;
      }
      if (changed == 0) break;
    }
  }

  Vec3 position(uint32_t s) const { return fine_.vertex(sites_[s]); }
  std::array<uint32_t, 3> corners(uint32_t t) const { return fans_.corners(t); }
  double angle(uint32_t t) const {
    const auto v = corners(t);
    return smallest_angle(position(v[0]), position(v[1]), position(v[2]));
  }
  Vec3 normal(uint32_t t) const {
    const auto v = corners(t);
    return normal_of(position(v[0]), position(v[1]), position(v[2]));
  }
  bool constrained(uint32_t s) const { return graph_.vertex_constrained[sites_[s]] != 0; }
  // Both ends on one kept curve, joined along it within their two cells.
  bool curve_edge(uint32_t a, uint32_t b) const {
    if (!constrained(a) || !constrained(b)) return false;
    const std::vector<uint32_t> reached = along_curve(sites_[a], {a, b});
    return std::find(reached.begin(), reached.end(), sites_[b]) != reached.end();
  }
  // The smallest angle is the one two kept curves make at a corner: set by the input (as
  // Delaunay refinement exempts small input angles), no operation can open it.
  bool at_input_corner(uint32_t t) const {
    const auto v = corners(t);
    const auto a = triangle_angles(position(v[0]), position(v[1]), position(v[2]));
    const int j = int(std::min_element(a.begin(), a.end()) - a.begin());
    const uint32_t c = v[size_t(j)], p = v[size_t(j + 1) % 3], q = v[size_t(j + 2) % 3];
    return fixed_[c] && curve_edge(c, p) && curve_edge(c, q);
  }

  std::vector<uint32_t> ring(uint32_t s) const { return fans_.ring(s); }

  // The farthest of the cell's fine vertices from the output near its site (the triangles
  // around it and around its neighbours: a cell wrapped around a thin part has vertices whose
  // nearest triangle is not its site's).
  double cell_error(uint32_t s) const {
    if (fans_.fan(s).empty()) return 0;
    auto distance = [&](const Vec3& p, const std::vector<uint32_t>& fan, double d) {
      for (uint32_t t : fan) {
        const auto c = corners(t);
        d = std::min(d, point_triangle_distance(p, position(c[0]), position(c[1]), position(c[2])));
      }
      return d;
    };
    std::vector<uint32_t> near;
    double e = 0;
    for (uint32_t v : cell_[s]) {
      const Vec3 p = fine_.vertex(v);
      double d = distance(p, fans_.fan(s), std::numeric_limits<double>::infinity());
      if (d <= e) continue; // cannot raise the maximum
      if (near.empty()) near = ring(s);
      for (uint32_t q : near)
        d = distance(p, fans_.fan(q), d);
      e = std::max(e, d);
    }
    return e;
  }
  // Per cell, not the region's maximum: one badly approximated cell nearby must not let
  // another's error grow to its level.
  std::vector<double> region_error(const std::vector<uint32_t>& region) const {
    std::vector<double> e;
    for (uint32_t s : region)
      e.push_back(cell_error(s));
    return e;
  }
  bool error_allowed(const std::vector<double>& before, const std::vector<double>& after) const {
    for (size_t i = 0; i < before.size(); ++i)
      if (after[i] > std::max(before[i], tolerance_)) return false;
    return true;
  }

  // Where vertex s may go: the free fine vertices of its own and its neighbours' cells, or,
  // on a kept curve, the curve's fine vertices reached along it within those cells.
  std::vector<uint32_t> candidates(uint32_t s, const std::vector<uint32_t>& cells) const {
    std::vector<uint32_t> c;
    if (!constrained(s)) {
      for (uint32_t q : cells)
        for (uint32_t v : cell_[q])
          if (!graph_.vertex_constrained[v] && !is_site_[v]) c.push_back(v);
      return c;
    }
    for (uint32_t v : along_curve(sites_[s], cells))
      if (!is_site_[v]) c.push_back(v);
    return c;
  }
  std::vector<uint32_t> along_curve(uint32_t start, const std::vector<uint32_t>& cells) const {
    std::vector<uint32_t> seen{start};
    for (size_t i = 0; i < seen.size(); ++i) {
      const uint32_t u = seen[i];
      if (i > 0 && is_site_[u]) continue; // another site ends the walk
      for (uint32_t e = graph_.offset[u]; e < graph_.offset[u + 1]; ++e) {
        const uint32_t w = graph_.target[e];
        if (!graph_.edge_constrained[e] || std::find(cells.begin(), cells.end(), owner_[w]) == cells.end() ||
            std::find(seen.begin(), seen.end(), w) != seen.end())
          continue;
        seen.push_back(w);
      }
    }
    seen.erase(seen.begin());
    return seen;
  }

  // The best move of one of t's vertices (the smallest angle around it raised most).
  bool move_one(uint32_t t) {
    struct Option {
      double score;
      uint32_t vertex, target;
    };
    std::vector<Option> options;
    std::vector<double> base(3, 0);
    for (int j = 0; j < 3; ++j) {
      const uint32_t s = corners(t)[size_t(j)];
      if (fixed_[s]) continue;
      std::vector<uint32_t> cells = ring(s);
      cells.push_back(s);
      std::vector<Vec3> before;
      double worst = 180;
      const std::vector<uint32_t>& fan = fans_.fan(s);
      for (uint32_t f : fan) {
        before.push_back(normal(f));
        worst = std::min(worst, angle(f));
      }
      const uint32_t home = sites_[s];
      for (uint32_t v : candidates(s, cells)) {
        sites_[s] = v;
        double score = 180;
        for (size_t k = 0; k < fan.size() && score > worst + gain; ++k) {
          if (!keeps_facing(before[k], normal(fan[k])))
            score = -1;
          else
            score = std::min(score, angle(fan[k]));
        }
        if (score > worst + gain) options.push_back({score, s, v});
      }
      sites_[s] = home;
    }
    std::sort(options.begin(), options.end(), [](const Option& x, const Option& y) {
      return x.score > y.score || (x.score == y.score && x.target < y.target);
    });
    for (size_t i = 0; i < std::min<size_t>(options.size(), 32); ++i) {
      const uint32_t s = options[i].vertex, home = sites_[s];
      std::vector<uint32_t> region = ring(s);
      region.push_back(s);
      const std::vector<double> before = region_error(region);
      sites_[s] = options[i].target;
      if (error_allowed(before, region_error(region))) {
        is_site_[home] = 0;
        is_site_[sites_[s]] = 1;
        ++stats_.moves;
        return true;
      }
      sites_[s] = home;
    }
    return false;
  }

  // The flip of one of t's edges that raises the pair's smallest angle most.
  bool flip_one(uint32_t t) {
    double best = -1;
    std::optional<TriangleFans::Diamond> chosen;
    for (int j = 0; j < 3; ++j) {
      const auto q = fans_.diamond(t, j);
      if (!q || curve_edge(q->a, q->b) || !fans_.can_flip(*q)) continue; // a curve's edge stays
      const Vec3 pa = position(q->a), pb = position(q->b), pc = position(q->c), pd = position(q->d);
      const Vec3 n1 = normal_of(pa, pd, pc), n2 = normal_of(pd, pb, pc);
      const double cos_max = std::cos(o_.max_normal_angle * M_PI / 180);
      if (!keeps_facing(normal(t), n1) || !keeps_facing(normal(q->u), n2) ||
          dot(n1, n2) < cos_max * norm(n1) * norm(n2))
        continue;
      const double old_min = std::min(angle(t), angle(q->u));
      const double new_min = std::min(smallest_angle(pa, pd, pc), smallest_angle(pd, pb, pc));
      if (new_min > old_min + gain && new_min > best) best = new_min, chosen = q;
    }
    if (!chosen) return false;
    const std::vector<uint32_t> region{chosen->a, chosen->b, chosen->c, chosen->d};
    const std::vector<double> before = region_error(region);
    fans_.begin();
    fans_.flip(*chosen);
    if (error_allowed(before, region_error(region))) {
      fans_.commit();
      ++stats_.flips;
      return true;
    }
    fans_.undo();
    return false;
  }

  // Merges the ends of one of t's edges, the shortest first, into one vertex placed where the
  // merged fan's smallest angle is largest (a needle's short edge disappears).
  bool collapse_an_edge(uint32_t t) {
    if (stats_.collapses >= max_collapses_) return false;
    const auto v = corners(t);
    std::array<std::pair<double, int>, 3> edges;
    for (int k = 0; k < 3; ++k)
      edges[size_t(k)] = {norm(sub(position(v[size_t(k)]), position(v[size_t(k + 1) % 3]))), k};
    std::sort(edges.begin(), edges.end());
    for (const auto& [l, k] : edges)
      if (collapse(v[size_t(k)], v[size_t(k + 1) % 3])) return true;
    return false;
  }

  bool collapse(uint32_t keep, uint32_t gone) {
    if (fixed_[keep] && fixed_[gone]) return false;
    if (fixed_[gone] || (constrained(gone) && !constrained(keep))) std::swap(keep, gone);
    const auto q = fans_.collapse_candidate(keep, gone);
    // A boundary edge (one apex) merges only along the curve it lies on.
    if (!q || (q->apexes.size() == 1 && !(constrained(keep) && constrained(gone)))) return false;
    const std::vector<uint32_t> targets = collapse_targets(keep, gone);
    if (targets.empty()) return false;
    const uint32_t best = best_collapse_target(*q, targets);
    if (best == none) return false;

    // Applied, measured, and undone if the error grows too much.
    const std::vector<uint32_t>& region = q->region;
    const std::vector<double> before_error = region_error(region);
    const uint32_t saved_site = sites_[keep];
    const size_t keep_cell_size = cell_[keep].size();
    fans_.begin();
    fans_.collapse(*q);
    cell_[keep].insert(cell_[keep].end(), cell_[gone].begin(), cell_[gone].end());
    sites_[keep] = best;
    // The merged cell may have the larger of its two cells' errors.
    std::vector<double> after_error = region_error(region), allowed = before_error;
    for (size_t i = 0; i < region.size(); ++i)
      if (region[i] == gone)
        after_error[i] = 0;
      else if (region[i] == keep)
        allowed[i] =
            std::max(before_error[i],
                     before_error[size_t(std::find(region.begin(), region.end(), gone) - region.begin())]);
    if (error_allowed(allowed, after_error)) {
      fans_.commit();
      for (uint32_t fv : cell_[gone])
        owner_[fv] = keep;
      cell_[gone].clear();
      is_site_[saved_site] = 0;
      is_site_[sites_[gone]] = 0;
      is_site_[best] = 1;
      vertex_alive_[gone] = 0;
      --alive_vertices_;
      ++stats_.collapses;
      return true;
    }
    sites_[keep] = saved_site;
    cell_[keep].resize(keep_cell_size);
    fans_.undo();
    return false;
  }

  // Where the merged vertex may go: keep's place if it is fixed, along its curve if it is on
  // one (only the curve joining the two when both are), else any free vertex of both cells.
  std::vector<uint32_t> collapse_targets(uint32_t keep, uint32_t gone) const {
    std::vector<uint32_t> targets;
    if (fixed_[keep]) {
      targets.push_back(sites_[keep]);
    } else if (constrained(keep)) {
      const std::vector<uint32_t> cells{keep, gone};
      targets = along_curve(sites_[keep], cells);
      targets.push_back(sites_[keep]);
      if (constrained(gone) && std::find(targets.begin(), targets.end(), sites_[gone]) == targets.end())
        return {};
    } else {
      targets = candidates(keep, {keep, gone});
      targets.push_back(sites_[keep]);
      targets.push_back(sites_[gone]);
    }
    return targets;
  }

  // The target where the merged fan's smallest angle is largest and above the smallest angle
  // the two fans had (by the gain), none turned over; `none` if no target is.
  uint32_t best_collapse_target(const TriangleFans::Collapse& q, const std::vector<uint32_t>& targets) const {
    std::vector<Vec3> before;
    double worst = 180;
    for (uint32_t s : {q.keep, q.gone})
      for (uint32_t f : fans_.fan(s))
        worst = std::min(worst, angle(f));
    for (uint32_t f : q.merged)
      before.push_back(normal(f));
    auto merged_score = [&](uint32_t target) {
      double score = 180;
      for (size_t k = 0; k < q.merged.size(); ++k) {
        std::array<Vec3, 3> p;
        const auto c = corners(q.merged[k]);
        for (int i = 0; i < 3; ++i)
          p[size_t(i)] = c[size_t(i)] == q.keep || c[size_t(i)] == q.gone ? fine_.vertex(target)
                                                                          : position(c[size_t(i)]);
        if (!keeps_facing(before[k], normal_of(p[0], p[1], p[2]))) return -1.0;
        score = std::min(score, smallest_angle(p[0], p[1], p[2]));
      }
      return score;
    };
    uint32_t best = none;
    double best_score = worst + gain;
    for (uint32_t target : targets) {
      const double s = merged_score(target);
      if (s > best_score) best_score = s, best = target;
    }
    return best;
  }

  // Splits edges of the worst-approximated cells until `count` vertices are alive again
  // (collapses took some): error-driven insertion that keeps the angle bound.
  void restore_count(size_t count) {
    while (alive_vertices_ < count) {
      std::vector<std::pair<double, uint32_t>> order;
      for (uint32_t s = 0; s < sites_.size(); ++s)
        if (vertex_alive_[s]) order.push_back({-cell_error(s), s});
      std::sort(order.begin(), order.end());
      size_t added = 0;
      for (const auto& [e, s] : order) {
        if (alive_vertices_ >= count) break;
        if (split_longest_edge(s)) ++added;
      }
      if (added == 0) break;
    }
  }

  // Splits the longest edge at s that can be split: the new vertex goes to the fine vertex of
  // the two cells (or, on a curve, of the curve) where the four new triangles' smallest angle
  // is largest, and only where that angle is at least min_angle.
  bool split_longest_edge(uint32_t s) {
    std::vector<std::pair<double, uint32_t>> edges;
    for (uint32_t q : ring(s))
      edges.push_back({-norm(sub(position(q), position(s))), q});
    std::sort(edges.begin(), edges.end());
    for (const auto& [l, q] : edges) {
      // The triangle with s -> q in its winding (the other side is split with it).
      for (uint32_t t : fans_.fan(s)) {
        const auto v = corners(t);
        const int j = int(std::find(v.begin(), v.end(), s) - v.begin());
        if (v[size_t(j + 1) % 3] == q) {
          if (split(t, j)) return true;
          break;
        }
      }
    }
    return false;
  }

  // A triangle no flip, move or collapse helps is split on one of its edges (the longest
  // first) where the four new triangles meet the bound; these few extra vertices (at most
  // half a percent) are not given back.
  bool split_an_edge(uint32_t t) {
    if (repair_splits_ >= max_collapses_ / 6) return false;
    const auto v = corners(t);
    std::array<std::pair<double, int>, 3> edges;
    for (int k = 0; k < 3; ++k)
      edges[size_t(k)] = {-norm(sub(position(v[size_t(k)]), position(v[size_t(k + 1) % 3]))), k};
    std::sort(edges.begin(), edges.end());
    for (const auto& [l, k] : edges)
      if (split(t, k)) {
        ++repair_splits_;
        return true;
      }
    return false;
  }

  bool split(uint32_t t, int j) {
    const auto q = fans_.diamond(t, j);
    if (!q) return false;
    const uint32_t a = q->a, b = q->b, c = q->c, d = q->d;
    std::vector<uint32_t> targets;
    if (curve_edge(a, b)) {
      for (uint32_t w : along_curve(sites_[a], {a, b}))
        if (!is_site_[w]) targets.push_back(w);
    } else {
      for (uint32_t x : {a, b})
        for (uint32_t w : cell_[x])
          if (!graph_.vertex_constrained[w] && !is_site_[w]) targets.push_back(w);
    }
    const Vec3 pa = position(a), pb = position(b), pc = position(c), pd = position(d);
    const Vec3 nt = normal(t), nu = normal(q->u);
    uint32_t best = none;
    double best_score = o_.min_angle;
    for (uint32_t w : targets) {
      const Vec3 pm = fine_.vertex(w);
      const Vec3 n[4] = {normal_of(pa, pm, pc), normal_of(pm, pb, pc), normal_of(pb, pm, pd),
                         normal_of(pm, pa, pd)};
      if (!keeps_facing(nt, n[0]) || !keeps_facing(nt, n[1]) || !keeps_facing(nu, n[2]) ||
          !keeps_facing(nu, n[3]))
        continue;
      const double score = std::min({smallest_angle(pa, pm, pc), smallest_angle(pm, pb, pc),
                                     smallest_angle(pb, pm, pd), smallest_angle(pm, pa, pd)});
      if (score > best_score) best_score = score, best = w;
    }
    return best != none && try_split(*q, best);
  }

  // The split of q's edge at fine vertex w, kept if the error allows it.
  bool try_split(const TriangleFans::Diamond& q, uint32_t w) {
    const uint32_t a = q.a, b = q.b;
    const std::vector<uint32_t> region{a, b, q.c, q.d};
    std::vector<double> before = region_error(region);
    const std::vector<std::vector<uint32_t>> saved_cells{cell_[a], cell_[b]};
    fans_.begin();
    const uint32_t m = fans_.split(q);
    sites_.push_back(w);
    fixed_.push_back(0);
    vertex_alive_.push_back(1);
    // The new cell: the fine vertices of a's and b's cells nearer to it than to their site.
    cell_.emplace_back();
    const Vec3 pm = fine_.vertex(w);
    for (uint32_t x : {a, b}) {
      std::vector<uint32_t> kept;
      for (uint32_t v : cell_[x]) {
        const Vec3 p = fine_.vertex(v);
        (norm(sub(p, pm)) < norm(sub(p, position(x))) ? cell_[m] : kept).push_back(v);
      }
      cell_[x] = std::move(kept);
    }
    std::vector<uint32_t> after_region = region;
    after_region.push_back(m);
    before.push_back(std::max(before[0], before[1]));
    if (error_allowed(before, region_error(after_region))) {
      fans_.commit();
      for (uint32_t v : cell_[m])
        owner_[v] = m;
      is_site_[w] = 1;
      ++alive_vertices_;
      ++stats_.splits;
      return true;
    }
    cell_[a] = saved_cells[0], cell_[b] = saved_cells[1];
    cell_.pop_back(), sites_.pop_back(), fixed_.pop_back(), vertex_alive_.pop_back();
    fans_.undo();
    return false;
  }

  void compact() {
    std::vector<uint32_t> index(sites_.size(), none);
    std::vector<uint32_t> sites;
    for (uint32_t s = 0; s < sites_.size(); ++s)
      if (vertex_alive_[s]) index[s] = uint32_t(sites.size()), sites.push_back(sites_[s]);
    std::vector<uint32_t> triangles;
    for (uint32_t t = 0; t < out_.triangle_count(); ++t)
      if (fans_.alive(t))
        for (uint32_t s : corners(t))
          triangles.push_back(index[s]);
    for (uint32_t& s : owner_)
      if (s < index.size()) s = index[s];
    sites_ = std::move(sites);
    out_.triangles = std::move(triangles);
    out_.positions.clear();
    for (uint32_t v : sites_) {
      const Vec3 p = fine_.vertex(v);
      out_.positions.insert(out_.positions.end(), p.begin(), p.end());
    }
  }

  SurfaceMesh& out_;
  TriangleFans fans_; // over out_'s triangles
  std::vector<uint32_t>& sites_;
  std::vector<uint32_t>& owner_;
  const SurfaceMesh& fine_;
  const MetricGraph& graph_;
  std::vector<uint8_t> fixed_; // grows with splits
  const AngleRepairOptions o_;
  std::vector<std::vector<uint32_t>> cell_;
  std::vector<uint8_t> is_site_, vertex_alive_;
  size_t alive_vertices_ = 0, max_collapses_ = 0, repair_splits_ = 0;
  double tolerance_ = 0;
  AngleRepairStats stats_;
};

} // namespace

AngleRepairStats repair_small_angles(SurfaceMesh& out, std::vector<uint32_t>& sites,
                                     std::vector<uint32_t>& owner, const SurfaceMesh& fine,
                                     const MetricGraph& graph, const std::vector<uint8_t>& fixed,
                                     const AngleRepairOptions& options) {
  return AngleRepair(out, sites, owner, fine, graph, fixed, options).run();
}

} // namespace delone::remesh
