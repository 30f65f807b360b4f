#include "angle_repair.hpp"

#include <delone_common/triangle_quality.hpp>
#include <delone_geometry/closest_point.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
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
      : out_(out), sites_(sites), owner_(owner), fine_(fine), graph_(graph), fixed_(fixed), o_(o) {
    const size_t ns = sites_.size();
    fan_.resize(ns);
    for (uint32_t t = 0; t < out_.triangle_count(); ++t)
      for (int j = 0; j < 3; ++j)
        fan_[out_.triangles[3 * t + j]].push_back(t);
    cell_.resize(ns);
    for (uint32_t v = 0; v < fine_.vertex_count(); ++v) {
      if (owner_[v] < ns) cell_[owner_[v]].push_back(v);
      tick(o_.poll, v, 0);
    }
    is_site_.assign(fine_.vertex_count(), 0);
    for (uint32_t v : sites_)
      is_site_[v] = 1;
    triangle_alive_.assign(out_.triangle_count(), 1);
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
      if (triangle_alive_[t] && angle(t) < o_.min_angle)
        ++(at_input_corner(t) ? stats_.corner_exempt : stats_.remaining);
    compact();
    return stats_;
  }

private:
  void repair_rounds() {
    for (int round = 0; round < o_.rounds; ++round) {
      std::vector<std::pair<double, uint32_t>> bad;
      for (uint32_t t = 0; t < out_.triangle_count(); ++t)
        if (triangle_alive_[t] && angle(t) < o_.min_angle && !at_input_corner(t))
          bad.push_back({angle(t), t});
      std::sort(bad.begin(), bad.end());
      size_t changed = 0;
      for (size_t i = 0; i < bad.size(); ++i) {
        const uint32_t t = bad[i].second;
        if ((i & 63) == 63 && o_.poll) o_.poll(0);
        if (!triangle_alive_[t] || angle(t) >= o_.min_angle) continue;
        if (flip_one(t) || move_one(t) || collapse_an_edge(t) || split_an_edge(t)) ++changed;
      }
      if (changed == 0) break;
    }
  }

  Vec3 position(uint32_t s) const { return fine_.vertex(sites_[s]); }
  std::array<uint32_t, 3> corners(uint32_t t) const {
    return {out_.triangles[3 * t], out_.triangles[3 * t + 1], out_.triangles[3 * t + 2]};
  }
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

  std::vector<uint32_t> ring(uint32_t s) const {
    std::vector<uint32_t> r;
    for (uint32_t t : fan_[s])
      for (uint32_t q : corners(t))
        if (q != s) r.push_back(q);
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
    return r;
  }

  // The farthest of the cell's fine vertices from the output near its site (the triangles
  // around it and around its neighbours: a cell wrapped around a thin part has vertices whose
  // nearest triangle is not its site's).
  double cell_error(uint32_t s) const {
    if (fan_[s].empty()) return 0;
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
      double d = distance(p, fan_[s], std::numeric_limits<double>::infinity());
      if (d <= e) continue; // cannot raise the maximum
      if (near.empty()) near = ring(s);
      for (uint32_t q : near)
        d = distance(p, fan_[q], d);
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
      for (uint32_t f : fan_[s]) {
        before.push_back(normal(f));
        worst = std::min(worst, angle(f));
      }
      const uint32_t home = sites_[s];
      for (uint32_t v : candidates(s, cells)) {
        sites_[s] = v;
        double score = 180;
        for (size_t k = 0; k < fan_[s].size() && score > worst + gain; ++k) {
          if (!keeps_facing(before[k], normal(fan_[s][k])))
            score = -1;
          else
            score = std::min(score, angle(fan_[s][k]));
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

  uint32_t across(uint32_t t, uint32_t a, uint32_t b) const { // the other triangle on edge ab
    for (uint32_t f : fan_[a])
      if (f != t) {
        const auto c = corners(f);
        if (std::find(c.begin(), c.end(), b) != c.end()) return f;
      }
    return none;
  }

  // The flip of one of t's edges that raises the pair's smallest angle most.
  bool flip_one(uint32_t t) {
    double best = -1;
    int best_j = -1;
    for (int j = 0; j < 3; ++j) {
      const auto v = corners(t);
      const uint32_t a = v[size_t(j)], b = v[size_t(j + 1) % 3], c = v[size_t(j + 2) % 3];
      if (curve_edge(a, b)) continue; // a curve's edge stays
      const uint32_t u = across(t, a, b);
      if (u == none) continue;
      uint32_t d = none;
      for (uint32_t q : corners(u))
        if (q != a && q != b) d = q;
      if (d == none || d == c || across(none, c, d) != none) continue;
      const Vec3 pa = position(a), pb = position(b), pc = position(c), pd = position(d);
      const Vec3 n1 = normal_of(pa, pd, pc), n2 = normal_of(pd, pb, pc);
      const double cos_max = std::cos(o_.max_normal_angle * M_PI / 180);
      if (!keeps_facing(normal(t), n1) || !keeps_facing(normal(u), n2) ||
          dot(n1, n2) < cos_max * norm(n1) * norm(n2))
        continue;
      const double old_min = std::min(angle(t), angle(u));
      const double new_min = std::min(smallest_angle(pa, pd, pc), smallest_angle(pd, pb, pc));
      if (new_min > old_min + gain && new_min > best) best = new_min, best_j = j;
    }
    if (best_j < 0) return false;
    const auto v = corners(t);
    const uint32_t a = v[size_t(best_j)], b = v[size_t(best_j + 1) % 3], c = v[size_t(best_j + 2) % 3];
    const uint32_t u = across(t, a, b);
    uint32_t d = none;
    for (uint32_t q : corners(u))
      if (q != a && q != b) d = q;
    const std::vector<uint32_t> region{a, b, c, d};
    const std::vector<double> before = region_error(region);
    auto set = [&](uint32_t f, uint32_t x, uint32_t y, uint32_t z) {
      out_.triangles[3 * f] = x, out_.triangles[3 * f + 1] = y, out_.triangles[3 * f + 2] = z;
    };
    auto unfan = [&](uint32_t s, uint32_t f) { fan_[s].erase(std::find(fan_[s].begin(), fan_[s].end(), f)); };
    set(t, a, d, c);
    set(u, d, b, c);
    unfan(a, u), unfan(b, t), fan_[c].push_back(u), fan_[d].push_back(t);
    if (error_allowed(before, region_error(region))) {
      ++stats_.flips;
      return true;
    }
    unfan(c, u), unfan(d, t), fan_[a].push_back(u), fan_[b].push_back(t);
    set(t, a, b, c);
    set(u, b, a, d);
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
    // Link condition: the two ends share exactly the neighbours of the edge's triangles.
    std::vector<uint32_t> shared, apexes;
    for (uint32_t f : fan_[keep]) {
      const auto c = corners(f);
      if (std::find(c.begin(), c.end(), gone) == c.end()) continue;
      shared.push_back(f);
      for (uint32_t q : c)
        if (q != keep && q != gone) apexes.push_back(q);
    }
    const std::vector<uint32_t> rk = ring(keep), rg = ring(gone);
    std::vector<uint32_t> common;
    std::set_intersection(rk.begin(), rk.end(), rg.begin(), rg.end(), std::back_inserter(common));
    std::sort(apexes.begin(), apexes.end());
    if (common != apexes || apexes.empty() || apexes.size() > 2) return false;
    if (apexes.size() == 1 && !(constrained(keep) && constrained(gone))) return false;
    if (fan_[keep].size() + fan_[gone].size() < 2 * shared.size() + 3) return false;

    std::vector<uint32_t> targets;
    if (fixed_[keep]) {
      targets.push_back(sites_[keep]);
    } else if (constrained(keep)) {
      const std::vector<uint32_t> cells{keep, gone};
      targets = along_curve(sites_[keep], cells);
      targets.push_back(sites_[keep]);
      if (constrained(gone)) { // both on curves: only along the one curve joining them
        if (std::find(targets.begin(), targets.end(), sites_[gone]) == targets.end()) return false;
      }
    } else {
      targets = candidates(keep, {keep, gone});
      targets.push_back(sites_[keep]);
      targets.push_back(sites_[gone]);
    }
    // The merged fan, its old normals, and the smallest angle it had.
    std::vector<uint32_t> merged;
    std::vector<Vec3> before;
    double worst = 180;
    for (uint32_t s : {keep, gone})
      for (uint32_t f : fan_[s]) {
        worst = std::min(worst, angle(f));
        if (std::find(shared.begin(), shared.end(), f) != shared.end() ||
            std::find(merged.begin(), merged.end(), f) != merged.end())
          continue;
        merged.push_back(f);
        before.push_back(normal(f));
      }
    auto merged_score = [&](uint32_t target) {
      double score = 180;
      for (size_t k = 0; k < merged.size(); ++k) {
        std::array<Vec3, 3> p;
        const auto c = corners(merged[k]);
        for (int i = 0; i < 3; ++i)
          p[size_t(i)] =
              c[size_t(i)] == keep || c[size_t(i)] == gone ? fine_.vertex(target) : position(c[size_t(i)]);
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
    if (best == none) return false;

    std::vector<uint32_t> region = rk;
    region.insert(region.end(), rg.begin(), rg.end());
    std::sort(region.begin(), region.end());
    region.erase(std::unique(region.begin(), region.end()), region.end());
    const std::vector<double> before_error = region_error(region);
    // Applied, measured, and undone if the error grows too much.
    const auto saved_fans = [&] {
      std::vector<std::vector<uint32_t>> f;
      for (uint32_t s : region)
        f.push_back(fan_[s]);
      return f;
    }();
    std::vector<std::array<uint32_t, 3>> saved_triangles;
    for (uint32_t f : merged)
      saved_triangles.push_back(corners(f));
    const uint32_t saved_site = sites_[keep];
    const size_t keep_cell_size = cell_[keep].size();
    for (uint32_t f : merged)
      for (int i = 0; i < 3; ++i)
        if (out_.triangles[3 * f + i] == gone) out_.triangles[3 * f + i] = keep;
    for (uint32_t f : shared)
      triangle_alive_[f] = 0;
    for (uint32_t a : apexes)
      for (uint32_t f : shared)
        if (auto it = std::find(fan_[a].begin(), fan_[a].end(), f); it != fan_[a].end()) fan_[a].erase(it);
    fan_[keep] = merged;
    fan_[gone].clear();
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
    for (size_t i = 0; i < region.size(); ++i)
      fan_[region[i]] = saved_fans[i];
    for (size_t k = 0; k < merged.size(); ++k)
      std::copy(saved_triangles[k].begin(), saved_triangles[k].end(), out_.triangles.begin() + 3 * merged[k]);
    for (uint32_t f : shared)
      triangle_alive_[f] = 1;
    return false;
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
      for (uint32_t t : fan_[s]) {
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
    const auto v = corners(t);
    const uint32_t a = v[size_t(j)], b = v[size_t(j + 1) % 3], c = v[size_t(j + 2) % 3];
    const uint32_t u = across(t, a, b);
    if (u == none) return false;
    uint32_t d = none;
    for (uint32_t x : corners(u))
      if (x != a && x != b) d = x;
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
    const Vec3 nt = normal(t), nu = normal(u);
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
    if (best == none) return false;
    const std::vector<uint32_t> region{a, b, c, d};
    std::vector<double> before = region_error(region);
    const std::vector<std::vector<uint32_t>> saved_fans{fan_[a], fan_[b], fan_[c], fan_[d]};
    const std::vector<std::vector<uint32_t>> saved_cells{cell_[a], cell_[b]};
    const uint32_t m = uint32_t(sites_.size()), t2 = uint32_t(out_.triangle_count()), u2 = t2 + 1;
    sites_.push_back(best);
    fixed_.push_back(0);
    vertex_alive_.push_back(1);
    triangle_alive_.insert(triangle_alive_.end(), {1, 1});
    auto set = [&](uint32_t f, uint32_t x, uint32_t y, uint32_t z) {
      out_.triangles[3 * f] = x, out_.triangles[3 * f + 1] = y, out_.triangles[3 * f + 2] = z;
    };
    out_.triangles.resize(out_.triangles.size() + 6);
    set(t, a, m, c), set(t2, m, b, c), set(u, b, m, d), set(u2, m, a, d);
    auto replace = [&](uint32_t x, uint32_t from, uint32_t to) {
      *std::find(fan_[x].begin(), fan_[x].end(), from) = to;
    };
    replace(a, u, u2), replace(b, t, t2);
    fan_[c].push_back(t2), fan_[d].push_back(u2);
    fan_.push_back({t, t2, u, u2});
    // The new cell: the fine vertices of a's and b's cells nearer to it than to their site.
    cell_.emplace_back();
    const Vec3 pm = fine_.vertex(best);
    for (uint32_t x : {a, b}) {
      std::vector<uint32_t> kept;
      for (uint32_t w : cell_[x]) {
        const Vec3 p = fine_.vertex(w);
        (norm(sub(p, pm)) < norm(sub(p, position(x))) ? cell_[m] : kept).push_back(w);
      }
      cell_[x] = std::move(kept);
    }
    std::vector<uint32_t> after_region = region;
    after_region.push_back(m);
    before.push_back(std::max(before[0], before[1]));
    if (error_allowed(before, region_error(after_region))) {
      for (uint32_t w : cell_[m])
        owner_[w] = m;
      is_site_[best] = 1;
      ++alive_vertices_;
      ++stats_.splits;
      return true;
    }
    cell_[a] = saved_cells[0], cell_[b] = saved_cells[1];
    fan_[a] = saved_fans[0], fan_[b] = saved_fans[1], fan_[c] = saved_fans[2], fan_[d] = saved_fans[3];
    fan_.pop_back(), cell_.pop_back(), sites_.pop_back(), fixed_.pop_back(), vertex_alive_.pop_back();
    triangle_alive_.resize(triangle_alive_.size() - 2);
    out_.triangles.resize(out_.triangles.size() - 6);
    set(t, a, b, c), set(u, b, a, d);
    return false;
  }

  void compact() {
    std::vector<uint32_t> index(sites_.size(), none);
    std::vector<uint32_t> sites;
    for (uint32_t s = 0; s < sites_.size(); ++s)
      if (vertex_alive_[s]) index[s] = uint32_t(sites.size()), sites.push_back(sites_[s]);
    std::vector<uint32_t> triangles;
    for (uint32_t t = 0; t < out_.triangle_count(); ++t)
      if (triangle_alive_[t])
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
  std::vector<uint32_t>& sites_;
  std::vector<uint32_t>& owner_;
  const SurfaceMesh& fine_;
  const MetricGraph& graph_;
  std::vector<uint8_t> fixed_; // grows with splits
  const AngleRepairOptions o_;
  std::vector<std::vector<uint32_t>> fan_, cell_;
  std::vector<uint8_t> is_site_, triangle_alive_, vertex_alive_;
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
