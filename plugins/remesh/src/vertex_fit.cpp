#include "vertex_fit.hpp"

#include <delone_common/index_groups.hpp>
#include <delone_common/progress.hpp>
#include <delone_common/triangle_quality.hpp>
#include <delone_geometry/closest_point.hpp>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace delone::remesh {
namespace {

constexpr uint32_t none = 0xffffffffu;

std::array<double, 3> barycentric(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 v0 = sub(b, a), v1 = sub(c, a), v2 = sub(q, a);
  const double d00 = dot(v0, v0), d01 = dot(v0, v1), d11 = dot(v1, v1);
  const double d20 = dot(v2, v0), d21 = dot(v2, v1);
  const double denom = d00 * d11 - d01 * d01;
  if (!(denom > 0)) return {1, 0, 0};
  const double v = std::clamp((d11 * d20 - d01 * d21) / denom, 0.0, 1.0);
  const double w = std::clamp((d00 * d21 - d01 * d20) / denom, 0.0, 1.0 - v);
  return {1 - v - w, v, w};
}

void sort_unique(std::vector<uint32_t>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

Vec3 unit(const Vec3& v) {
  const double l = norm(v);
  return l > 0 ? scale(1 / l, v) : Vec3{0, 0, 0};
}

// A triangle (a, b, d) that replaces one with normal `was` and smallest angle `angle`: not
// turned over, and no angle closed below the bound (or below its own, if lower).
bool keeps_shape(const Vec3& a, const Vec3& b, const Vec3& d, const Vec3& was, double angle, double bound) {
  const Vec3 n = cross(sub(b, a), sub(d, a));
  return norm(n) > 0 && dot(n, was) > 0.5 * norm(n) * norm(was) &&
         smallest_angle(a, b, d) >= std::min(bound, angle);
}

// Points of each output triangle whose distance to the input is measured the other way (the
// output's side of the Hausdorff distance): the 15 points of its barycentric grid of step 1/4
// (ten points, corners, centroid and midpoints, missed the largest distance over long
// triangles: elephant at 5k, 0.23 against 0.19 percent measured).
constexpr int grid = 4;
constexpr auto make_samples() {
  std::array<std::array<float, 3>, (grid + 1) * (grid + 2) / 2> r{};
  size_t k = 0;
  for (int i = 0; i <= grid; ++i)
    for (int j = 0; i + j <= grid; ++j)
      r[k++] = {float(i) / grid, float(j) / grid, float(grid - i - j) / grid};
  return r;
}
constexpr auto samples = make_samples();

// Where a fine vertex meets the output: its nearest triangle (kept through the sweeps), and
// there its signed distance, the direction it is measured in and the triangle's weights.
struct Contact {
  double distance = 0; // signed: positive on the side the triangle's normal points to
  Vec3 direction{0, 0, 0};
  std::array<float, 3> weight{0, 0, 0};
};

class VertexFit {
public:
  VertexFit(SurfaceMesh& out, const std::vector<uint32_t>& owner, const SurfaceMesh& fine,
            const std::vector<uint8_t>& fixed, const VertexFitOptions& o)
      : out_(out), owner_(owner), fine_(fine), fixed_(fixed), o_(o) {
    const size_t ns = out_.vertex_count(), nt = out_.triangle_count();
    fan_ = group_indices(out_.triangles, ns, 3);
    origin_ = out_.positions;
    offset_.assign(ns, 0);
    normal_.resize(ns);
    reach_.assign(ns, 0);
    for (size_t s = 0; s < ns; ++s) {
      Vec3 n{0, 0, 0};
      double shortest = std::numeric_limits<double>::infinity();
      for (uint32_t e = fan_.begin(s); e < fan_.end(s); ++e) {
        const auto c = out_.triangle(fan_.items[e]);
        n = add(n,
                cross(sub(out_.vertex(c[1]), out_.vertex(c[0])), sub(out_.vertex(c[2]), out_.vertex(c[0]))));
        for (uint32_t q : c)
          if (q != s) shortest = std::min(shortest, norm(sub(out_.vertex(q), out_.vertex(s))));
      }
      normal_[s] = unit(n);
      if (std::isfinite(shortest)) reach_[s] = o_.max_offset * shortest;
    }
    triangle_error_.assign(nt, 0);
    cell_ = group_indices(owner_, ns);
    fine_fan_ = group_indices(fine_.triangles, fine_.vertex_count(), 3);
  }

  VertexFitStats run() {
    VertexFitStats stats;
    const size_t ns = out_.vertex_count(), nt = out_.triangle_count();
    const auto report = [&](double f) {
      if (o_.progress) o_.progress(f);
    };
    assign();
    report(0.1);
    slot_.assign(nt, none);
    in_region_.assign(nt, 0);
    measure_edge_midpoints();
    report(0.3);
    // Only the vertices whose triangles hold a large error take part: the Hausdorff distance
    // is set there, and the sweeps then cost a fraction of the whole mesh.
    const double worst = *std::max_element(triangle_error_.begin(), triangle_error_.end());
    std::vector<uint32_t> chosen;
    for (uint32_t s = 0; s < ns; ++s) {
      double e = 0;
      for (uint32_t i = fan_.begin(s); i < fan_.end(s); ++i)
        e = std::max(e, triangle_error_[fan_.items[i]]);
      if (e >= o_.active_share * worst) chosen.push_back(s);
    }
    std::vector<uint32_t> active, region;
    std::vector<uint8_t> is_active(ns, 0);
    activate(chosen, active, region, is_active);
    stats.error_before = *std::max_element(triangle_error_.begin(), triangle_error_.end());
    for (int i = 0; i < o_.sweeps && !active.empty(); ++i) {
      sweep(active, region);
      report(0.3 + 0.3 * double(i + 1) / double(o_.sweeps));
    }
    // Then the worst spot, again and again: its vertices tried elsewhere in their cells, their
    // neighbours settling around them, until the largest error stops falling.
    for (int round = 0, stalled = 0; round < o_.spot_rounds && stalled < 2; ++round) {
      const double before = *std::max_element(triangle_error_.begin(), triangle_error_.end());
      report(0.6 + 0.4 * double(round) / double(o_.spot_rounds));
      const std::vector<uint32_t> moved = relocate(active, region, is_active);
      if (moved.empty()) break;
      stats.relocated += moved.size();
      std::vector<uint32_t> around;
      for (uint32_t q : moved)
        for (uint32_t e = fan_.begin(q); e < fan_.end(q); ++e)
          for (uint32_t u : out_.triangle(fan_.items[e]))
            if (is_active[u]) around.push_back(u);
      sort_unique(around);
      const std::vector<uint32_t> tris = triangles_around(around);
      for (int i = 0; i < 2; ++i)
        sweep(around, tris);
      const double after = *std::max_element(triangle_error_.begin(), triangle_error_.end());
      stalled = after < (1 - 1e-3) * before ? 0 : stalled + 1;
    }
    stats.error_after = *std::max_element(triangle_error_.begin(), triangle_error_.end());
    double sum = 0;
    for (double d : offset_)
      if (d != 0) {
        ++stats.moved;
        sum += std::abs(d);
        stats.max_offset = std::max(stats.max_offset, std::abs(d));
      }
    stats.mean_offset = stats.moved ? sum / double(stats.moved) : 0;
    return stats;
  }

private:
  Vec3 position(uint32_t s) const { return out_.vertex(s); }

  // One damped Jacobi sweep of the vertices vs, whose triangles are tris. Steps taken together
  // can raise the error where neighbours moved at once: those of a triangle that went above the
  // largest error before the sweep are halved, four times, then taken back, so no sweep raises
  // the largest error.
  void sweep(const std::vector<uint32_t>& vs, const std::vector<uint32_t>& tris) {
    step_.assign(out_.vertex_count(), 0);
    parallel_for_polled(
        vs.size(), 64, o_.progress, 0,
        [&](const tbb::blocked_range<size_t>& r) {
          auto& l = lines_.local();
          for (size_t i = r.begin(); i != r.end(); ++i)
            step_[vs[i]] = o_.damping * best_step(vs[i], l);
        },
        1024);
    const double ceiling = *std::max_element(triangle_error_.begin(), triangle_error_.end());
    apply(step_, tris);
    evaluate(tris);
    for (int h = 0; h < 5; ++h) {
      std::vector<uint32_t> back;
      for (uint32_t t : tris)
        if (triangle_error_[t] > ceiling)
          for (uint32_t q : out_.triangle(t))
            if (step_[q] != 0) back.push_back(q);
      if (back.empty()) break;
      sort_unique(back);
      for (uint32_t q : back) {
        const double b = h < 4 ? 0.5 * step_[q] : step_[q];
        offset_[q] -= b, step_[q] -= b, place(q);
      }
      evaluate(triangles_around(back));
    }
  }

  // The output triangles around the vertices vs, sorted, each once.
  std::vector<uint32_t> triangles_around(const std::vector<uint32_t>& vs) const {
    std::vector<uint32_t> tris;
    for (uint32_t q : vs)
      for (uint32_t e = fan_.begin(q); e < fan_.end(q); ++e)
        tris.push_back(fan_.items[e]);
    sort_unique(tris);
    return tris;
  }

  // The output's side at the midpoint of every edge, for choosing where the fit works: an edge
  // over a pit or past a bump of the input lies off it between fine vertices close to its
  // triangles, which the input's side does not see (armadillo at 20k, seed 4: 0.113 percent
  // chosen by the input's side alone, 0.102 with the midpoints).
  void measure_edge_midpoints() {
    const size_t nt = out_.triangle_count();
    std::vector<double> at(3 * nt, 0); // each edge measured once, from the triangle holding it ascending
    std::vector<uint32_t> from(3 * nt, none); // for the other side: where its twin's value is
    auto twin = [&](uint32_t t, uint32_t a, uint32_t b) {
      for (uint32_t e = fan_.begin(a); e < fan_.end(a); ++e)
        if (const uint32_t u = fan_.items[e]; u != t) {
          const auto c = out_.triangle(u);
          if (c[0] == b || c[1] == b || c[2] == b) return u;
        }
      return none;
    };
    parallel_for_polled(
        nt, 256, o_.progress, 0.1,
        [&](const tbb::blocked_range<size_t>& r) {
          for (uint32_t t = uint32_t(r.begin()); t != uint32_t(r.end()); ++t) {
            const auto c = out_.triangle(t);
            for (size_t j = 0; j < 3; ++j) {
              const uint32_t a = c[j], b = c[(j + 1) % 3];
              if (a > b)
                if (const uint32_t u = twin(t, a, b); u != none) {
                  const auto d = out_.triangle(u);
                  from[3 * t + j] = 3 * u + (d[0] == b ? 0 : d[1] == b ? 1 : 2);
                  continue;
                }
              Contact k;
              uint32_t hint = none;
              at[3 * t + j] = std::abs(measure_sample(scale(0.5, add(position(a), position(b))), c, k, hint));
            }
          }
        },
        4096);
    for (size_t i = 0; i < 3 * nt; ++i)
      triangle_error_[i / 3] = std::max(triangle_error_[i / 3], from[i] == none ? at[i] : at[from[i]]);
  }

  // The chosen vertices join the fit; their triangles join the region, measured both ways.
  void activate(const std::vector<uint32_t>& chosen, std::vector<uint32_t>& active,
                std::vector<uint32_t>& region, std::vector<uint8_t>& is_active) {
    std::vector<uint32_t> fresh;
    for (uint32_t s : chosen) {
      if (fixed_[s] || is_active[s]) continue;
      active.push_back(s), is_active[s] = 1;
      for (uint32_t i = fan_.begin(s); i < fan_.end(s); ++i)
        if (const uint32_t t = fan_.items[i]; !in_region_[t]) fresh.push_back(t), in_region_[t] = 1;
    }
    std::sort(fresh.begin(), fresh.end());
    region.insert(region.end(), fresh.begin(), fresh.end());
    for (uint32_t t : fresh)
      slot_[t] = uint32_t(slot_count_++);
    sample_contact_.resize(samples.size() * slot_count_);
    sample_triangle_.resize(samples.size() * slot_count_, none);
    evaluate(fresh);
  }

  // The vertices of the worst triangles, each tried at the fine vertices of its own Voronoi
  // cell with the best offset along its normal there: a vertex beside a ridge of scan detail
  // has errors of both signs around it that no offset balances, and moving it onto the ridge
  // removes them (armadillo at 20k, seed 2: 0.30 to 0.24 from three vertices). Returns those
  // moved.
  std::vector<uint32_t> relocate(std::vector<uint32_t>& active, std::vector<uint32_t>& region,
                                 std::vector<uint8_t>& is_active) {
    const std::vector<uint32_t> vertices = worst_triangles_vertices();
    activate(vertices, active, region, is_active);
    std::vector<uint32_t> moved;
    for (uint32_t s : vertices) {
      double current = 0;
      const Fan fan = fan_of(s, current);
      const Spot best = best_spot(s, fan, current);
      if (best.v == none || best.value > 0.98 * current) continue;
      const double was_offset = offset_[s];
      const Vec3 was_origin{origin_[3 * s], origin_[3 * s + 1], origin_[3 * s + 2]};
      auto move_to = [&](const Vec3& origin, double offset) {
        for (size_t k = 0; k < 3; ++k)
          origin_[3 * s + k] = origin[k];
        offset_[s] = offset;
        place(s);
        evaluate(fan.triangles);
      };
      move_to(fine_.vertex(best.v), best.offset);
      double after = 0;
      for (uint32_t t : fan.triangles)
        after = std::max(after, triangle_error_[t]);
      if (after < current && fan_keeps(s, position(s), fan))
        moved.push_back(s);
      else
        move_to(was_origin, was_offset); // measured worse than its estimate
    }
    return moved;
  }

  struct Fan {
    std::vector<uint32_t> triangles;
    std::vector<Vec3> facing;
    double angle = 180; // smallest
  };

  // The free vertices of the worst triangles (within spot_share of the worst, at most
  // spot_triangles of them, worst first).
  std::vector<uint32_t> worst_triangles_vertices() const {
    const double worst = *std::max_element(triangle_error_.begin(), triangle_error_.end());
    std::vector<uint32_t> order;
    for (uint32_t t = 0; t < out_.triangle_count(); ++t)
      if (triangle_error_[t] >= o_.spot_share * worst) order.push_back(t);
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
      return triangle_error_[a] > triangle_error_[b] || (triangle_error_[a] == triangle_error_[b] && a < b);
    });
    if (order.size() > o_.spot_triangles) order.resize(o_.spot_triangles);
    std::vector<uint32_t> vertices;
    std::vector<uint8_t> seen(out_.vertex_count(), 0);
    for (uint32_t t : order)
      for (uint32_t q : out_.triangle(t))
        if (!fixed_[q] && !seen[q]) seen[q] = 1, vertices.push_back(q);
    return vertices;
  }

  // The triangles around s, their facing and smallest angle; `current` their largest error.
  Fan fan_of(uint32_t s, double& current) const {
    Fan fan;
    for (uint32_t e = fan_.begin(s); e < fan_.end(s); ++e) {
      const uint32_t t = fan_.items[e];
      const auto c = out_.triangle(t);
      fan.triangles.push_back(t);
      fan.facing.push_back(cross(sub(position(c[1]), position(c[0])), sub(position(c[2]), position(c[0]))));
      fan.angle = std::min(fan.angle, smallest_angle(position(c[0]), position(c[1]), position(c[2])));
      current = std::max(current, triangle_error_[t]);
    }
    return fan;
  }

  struct Spot {
    double value;
    uint32_t v;
    double offset;
  };

  // The best place for s among its cell's fine vertices: ranked by the input's side alone
  // (cheap), then the best few measured both ways; v = none if none beats `current`.
  Spot best_spot(uint32_t s, const Fan& fan, double current) {
    const uint32_t first = cell_.begin(s), count = cell_.end(s) - first;
    std::vector<double> rough(count);
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, count, 8), [&](const tbb::blocked_range<uint32_t>& r) {
      auto& l = lines_.local();
      double offset = 0;
      for (uint32_t i = r.begin(); i != r.end(); ++i)
        rough[i] = value_at(s, fine_.vertex(cell_.items[first + i]), fan, l, offset, false);
    });
    std::vector<uint32_t> ranked(count);
    for (uint32_t i = 0; i < count; ++i)
      ranked[i] = i;
    const size_t keep = std::min<size_t>(count, o_.spot_candidates);
    std::partial_sort(ranked.begin(), ranked.begin() + long(keep), ranked.end(), [&](uint32_t a, uint32_t b) {
      return rough[a] < rough[b] || (rough[a] == rough[b] && a < b);
    });
    std::vector<Spot> full(keep);
    tbb::parallel_for(size_t(0), keep, [&](size_t i) {
      const uint32_t v = cell_.items[first + ranked[i]];
      full[i].v = v;
      full[i].value = rough[ranked[i]] < current
                          ? value_at(s, fine_.vertex(v), fan, lines_.local(), full[i].offset, true)
                          : std::numeric_limits<double>::infinity();
    });
    Spot best{current, none, 0};
    for (const Spot& b : full)
      if (b.value < best.value) best = b;
    return best;
  }

  // With s at x: no triangle of its fan turned over or closing an angle below the bound (or
  // below the fan's smallest, if lower).
  bool fan_keeps(uint32_t s, const Vec3& x, const Fan& fan) const {
    for (size_t f = 0; f < fan.triangles.size(); ++f) {
      const auto c = out_.triangle(fan.triangles[f]);
      const Vec3 a = c[0] == s ? x : position(c[0]), b = c[1] == s ? x : position(c[1]),
                 d = c[2] == s ? x : position(c[2]);
      if (!keeps_shape(a, b, d, fan.facing[f], fan.angle, o_.min_angle)) return false;
    }
    return true;
  }

  // The largest error around s with s at the fine vertex p and then moved along its normal by
  // the best offset (returned in offset) for the sweeps' linear model. With both_sides, that of
  // the fine vertices and of the output's grid points measured there (infinite where the fan
  // would not keep its angles); else the model's, of the fine vertices alone (a cheap ranking).
  double value_at(uint32_t s, const Vec3& p, const Fan& fan, std::vector<std::pair<double, double>>& lines,
                  double& offset, bool both_sides) const {
    distances_at(s, p, fan, both_sides, lines);
    offset = reach_[s] > 0 ? minimax_step(lines, -reach_[s], reach_[s]) : 0;
    double value = 0;
    if (!both_sides) {
      for (const auto& [d, a] : lines)
        value = std::max(value, std::abs(d - a * offset));
      return value;
    }
    const Vec3 x = add(p, scale(offset, normal_[s]));
    if (!fan_keeps(s, x, fan)) return std::numeric_limits<double>::infinity();
    distances_at(s, x, fan, true, lines);
    for (const auto& [d, a] : lines)
      value = std::max(value, std::abs(d));
    return value;
  }

  // With s at x: the signed distances around it (its fan's fine vertices, and with
  // both_sides its fan's grid points) and how each changes as s moves along its normal.
  void distances_at(uint32_t s, const Vec3& x, const Fan& fan, bool both_sides,
                    std::vector<std::pair<double, double>>& lines) const {
    lines.clear();
    for (uint32_t t : fan.triangles) {
      const auto c = out_.triangle(t);
      const size_t j = c[0] == s ? 0 : c[1] == s ? 1 : 2;
      const Vec3 a = c[0] == s ? x : position(c[0]), b = c[1] == s ? x : position(c[1]),
                 d = c[2] == s ? x : position(c[2]);
      const Vec3 nt = cross(sub(b, a), sub(d, a));
      for (uint32_t m = by_triangle_.begin(t); m < by_triangle_.end(t); ++m) {
        const Vec3 q = fine_.vertex(by_triangle_.items[m]);
        const Vec3 y = closest_point_on_triangle(q, a, b, d);
        const Vec3 e = sub(q, y);
        const double l = norm(e), side = dot(e, nt) < 0 ? -1 : 1;
        const Vec3 direction = l > 0 ? scale(side / l, e) : unit(nt);
        lines.push_back({side * l, barycentric(y, a, b, d)[j] * dot(normal_[s], direction)});
      }
      for (size_t k = 0; k < samples.size() && both_sides; ++k) {
        const auto& w = samples[k];
        const Vec3 y = add(add(scale(w[0], a), scale(w[1], b)), scale(w[2], d));
        Contact contact;
        uint32_t hint = sample_triangle_[samples.size() * slot_[t] + k];
        const double distance = measure_sample(y, c, contact, hint);
        lines.push_back({distance, -double(w[j]) * dot(normal_[s], contact.direction)});
      }
    }
  }

  // The nearest triangle of each fine vertex: among its site's, or, where the nearest point
  // there is on the fan's rim or far off, among the neighbours' too (cells around thin parts)
  // and on around the nearest found.
  void assign() {
    const size_t n = fine_.vertex_count(), ns = out_.vertex_count();
    triangle_.assign(n, none);
    contact_.resize(n);
    parallel_for_polled(n, 4096, o_.progress, 0, [&](const tbb::blocked_range<size_t>& r) {
      std::vector<uint32_t> ring;
      for (size_t v = r.begin(); v != r.end(); ++v) {
        const uint32_t s = owner_[v];
        if (s >= ns || fan_.begin(s) == fan_.end(s)) continue;
        const Vec3 p = fine_.vertex(v);
        double best = std::numeric_limits<double>::infinity();
        uint32_t best_t = none;
        bool rim = false;
        auto search = [&](uint32_t q) {
          for (uint32_t e = fan_.begin(q); e < fan_.end(q); ++e) {
            const auto c = out_.triangle(fan_.items[e]);
            const Vec3 x = closest_point_on_triangle(p, position(c[0]), position(c[1]), position(c[2]));
            const double d = norm(sub(p, x));
            if (d < best) {
              best = d, best_t = fan_.items[e];
              if (q == s) {
                const auto w = barycentric(x, position(c[0]), position(c[1]), position(c[2]));
                const int j = c[0] == s ? 0 : c[1] == s ? 1 : 2;
                rim = w[size_t(j)] <= 1e-9;
              }
            }
          }
        };
        search(s);
        if (rim || best > reach_[s]) {
          ring.clear();
          for (uint32_t e = fan_.begin(s); e < fan_.end(s); ++e)
            for (uint32_t q : out_.triangle(fan_.items[e]))
              if (q != s) ring.push_back(q);
          std::sort(ring.begin(), ring.end());
          ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
          for (uint32_t q : ring)
            search(q);
          // On from there while it gets nearer: after the angle repair's collapses and
          // splits a cell can lie two rings from its vertex's nearest triangle (an ellipsoid at
          // 32k: 0.00113 measured there against 0.00021, and the fit chased it alone).
          for (int step = 0; step < 8 && best_t != none; ++step) {
            const uint32_t from = best_t;
            for (uint32_t q : out_.triangle(from))
              search(q);
            if (best_t == from) break;
          }
        }
        triangle_[v] = best_t;
        if (best_t != none) measure_contact(v, best_t);
      }
    });
    by_triangle_ = group_indices(triangle_, out_.triangle_count()); // for the sweeps
    for (uint32_t v = 0; v < n; ++v)
      if (const uint32_t t = triangle_[v]; t != none)
        triangle_error_[t] = std::max(triangle_error_[t], std::abs(contact_[v].distance));
  }

  void measure_contact(uint32_t v, uint32_t t) {
    const auto c = out_.triangle(t);
    const Vec3 a = position(c[0]), b = position(c[1]), d = position(c[2]), p = fine_.vertex(v);
    const Vec3 x = closest_point_on_triangle(p, a, b, d);
    const Vec3 e = sub(p, x), nt = cross(sub(b, a), sub(d, a));
    const double length = norm(e);
    const double side = dot(e, nt) < 0 ? -1 : 1;
    Contact& k = contact_[v];
    k.distance = side * length;
    k.direction = length > 1e-12 * (norm(sub(b, a)) + norm(sub(d, a))) ? scale(side / length, e) : unit(nt);
    const auto bc = barycentric(x, a, b, d);
    k.weight = {float(bc[0]), float(bc[1]), float(bc[2])};
  }

  // Contacts of the region's triangles (those with a slot_), on the current positions, and
  // their largest distance either way.
  void evaluate(const std::vector<uint32_t>& region) {
    parallel_for_polled(
        region.size(), 64, o_.progress, 0,
        [&](const tbb::blocked_range<size_t>& r) {
          for (size_t i = r.begin(); i != r.end(); ++i) {
            const uint32_t t = region[i];
            const auto c = out_.triangle(t);
            const Vec3 a = position(c[0]), b = position(c[1]), d = position(c[2]);
            double worst = 0;
            for (size_t k = 0; k < samples.size(); ++k) {
              const auto& w = samples[k];
              const Vec3 x = add(add(scale(w[0], a), scale(w[1], b)), scale(w[2], d));
              const size_t j = samples.size() * slot_[t] + k;
              worst =
                  std::max(worst, std::abs(measure_sample(x, c, sample_contact_[j], sample_triangle_[j])));
            }
            for (uint32_t j = by_triangle_.begin(t); j < by_triangle_.end(t); ++j) {
              measure_contact(by_triangle_.items[j], t);
              worst = std::max(worst, std::abs(contact_[by_triangle_.items[j]].distance));
            }
            triangle_error_[t] = worst;
          }
        },
        2048);
  }

  // The output point x of a triangle with corners c against the input: the distance to the
  // nearest point of the fine triangles, found from the fan of the nearest fine vertex among
  // the corners' cells the first time, then from the last nearest triangle as the output moves,
  // walking across the edge, or around the corner, the nearest point lies on while that gets
  // nearer (the nearest vertex's fan need not hold it where triangles are long). A fine
  // vertex's tangent plane alone overestimates the distance over scan detail, and the minimax
  // then trades real error for it.
  double measure_sample(const Vec3& x, const std::array<uint32_t, 3>& c, Contact& k,
                        uint32_t& triangle) const {
    double closest = std::numeric_limits<double>::infinity();
    Vec3 along{0, 0, 0}, facing{0, 0, 0};
    auto consider = [&](uint32_t t) {
      const auto f = fine_.triangle(t);
      const Vec3 a = fine_.vertex(f[0]), b = fine_.vertex(f[1]), d = fine_.vertex(f[2]);
      const Vec3 q = sub(x, closest_point_on_triangle(x, a, b, d));
      const double l = norm(q);
      if (l >= closest) return false;
      closest = l, along = q, facing = cross(sub(b, a), sub(d, a)), triangle = t;
      return true;
    };
    auto scan = [&](uint32_t u) {
      bool nearer = false;
      for (uint32_t i = fine_fan_.begin(u); i < fine_fan_.end(u); ++i)
        nearer |= consider(fine_fan_.items[i]);
      return nearer;
    };
    if (triangle == none) {
      uint32_t nearest = none;
      double best = std::numeric_limits<double>::infinity();
      for (uint32_t q : c)
        for (uint32_t i = cell_.begin(q); i < cell_.end(q); ++i) {
          const Vec3 e = sub(x, fine_.vertex(cell_.items[i]));
          if (const double d = dot(e, e); d < best) best = d, nearest = cell_.items[i];
        }
      if (nearest == none) return k.distance = 0;
      scan(nearest);
    } else {
      consider(triangle);
    }
    if (triangle == none) return k.distance = 0;
    // On to the triangle across the edge the nearest point lies on, or around its corner.
    for (int walk = 0; walk < 16; ++walk) {
      const uint32_t from = triangle;
      const auto f = fine_.triangle(from);
      const auto w = barycentric(sub(x, along), fine_.vertex(f[0]), fine_.vertex(f[1]), fine_.vertex(f[2]));
      std::array<uint32_t, 3> on;
      size_t count = 0;
      for (size_t j = 0; j < 3; ++j)
        if (w[j] > 1e-9) on[count++] = f[j];
      if (count == 3) break;
      if (count == 1) {
        scan(on[0]);
      } else {
        for (uint32_t i = fine_fan_.begin(on[0]); i < fine_fan_.end(on[0]); ++i)
          if (const uint32_t t = fine_fan_.items[i]; t != from) {
            const auto g = fine_.triangle(t);
            if (g[0] == on[1] || g[1] == on[1] || g[2] == on[1]) consider(t);
          }
      }
      if (triangle == from) break;
    }
    const double side = dot(along, facing) < 0 ? -1 : 1;
    k.direction = closest > 0 ? scale(side / closest, along) : unit(facing);
    return k.distance = side * closest;
  }

  // The offset change of s that minimises max |distance - a t| over the fine vertices on its
  // triangles, where a t is how far the surface at each moves when s moves by t along its
  // normal (its barycentric weight there): convex in t, solved exactly by minimax_step.
  double best_step(uint32_t s, std::vector<std::pair<double, double>>& lines) const {
    lines.clear();
    for (uint32_t e = fan_.begin(s); e < fan_.end(s); ++e) {
      const uint32_t t = fan_.items[e];
      const auto c = out_.triangle(t);
      const int j = c[0] == s ? 0 : c[1] == s ? 1 : 2;
      for (uint32_t i = by_triangle_.begin(t); i < by_triangle_.end(t); ++i) {
        const Contact& k = contact_[by_triangle_.items[i]];
        lines.push_back({k.distance, double(k.weight[size_t(j)]) * dot(normal_[s], k.direction)});
      }
    }
    for (uint32_t e = fan_.begin(s); e < fan_.end(s); ++e) {
      const uint32_t t = fan_.items[e];
      const auto c = out_.triangle(t);
      const size_t j = c[0] == s ? 0 : c[1] == s ? 1 : 2;
      for (size_t k = 0; k < samples.size(); ++k) {
        const Contact& x = sample_contact_[samples.size() * slot_[t] + k];
        lines.push_back({x.distance, -double(samples[k][j]) * dot(normal_[s], x.direction)});
      }
    }
    if (lines.empty() || reach_[s] <= 0) return 0;
    return minimax_step(lines, -reach_[s] - offset_[s], reach_[s] - offset_[s]);
  }

  // min over t in [lo, hi] of max |d - a t| over lines (d, a): convex, so a bisection on the
  // sign of the active line's slope (16 halvings: 1.5e-5 of the range).
  static double minimax_step(const std::vector<std::pair<double, double>>& lines, double lo, double hi) {
    auto worst = [&](double t, double* slope) {
      double best = -1, g = 0;
      for (const auto& [d, a] : lines) {
        const double x = d - a * t;
        if (std::abs(x) > best) best = std::abs(x), g = x > 0 ? -a : a;
      }
      if (slope) *slope = g;
      return best;
    };
    for (int it = 0; it < 16; ++it) {
      const double mid = 0.5 * (lo + hi);
      double g = 0;
      worst(mid, &g);
      (g > 0 ? hi : lo) = mid;
    }
    const double t = 0.5 * (lo + hi);
    return worst(t, nullptr) < worst(0, nullptr) ? t : 0;
  }

  void place(uint32_t s) {
    for (int c = 0; c < 3; ++c)
      out_.positions[3 * s + size_t(c)] = origin_[3 * s + size_t(c)] + offset_[s] * normal_[s][size_t(c)];
  }

  // Moves every vertex by its step; steps that together turn a triangle over or close one of
  // its angles below the bound are shortened, until none does.
  void apply(std::vector<double>& step, const std::vector<uint32_t>& region) {
    std::vector<double> before(slot_count_); // by slot_
    std::vector<Vec3> facing(slot_count_);
    for (uint32_t t : region) {
      const auto c = out_.triangle(t);
      before[slot_[t]] = smallest_angle(position(c[0]), position(c[1]), position(c[2]));
      facing[slot_[t]] = cross(sub(position(c[1]), position(c[0])), sub(position(c[2]), position(c[0])));
    }
    for (size_t s = 0; s < step.size(); ++s)
      if (step[s] != 0) offset_[s] += step[s], place(uint32_t(s));
    std::vector<uint8_t> halvings(step.size(), 0);
    for (bool changed = true; changed;) {
      changed = false;
      for (uint32_t t : region) {
        const auto c = out_.triangle(t);
        if (step[c[0]] == 0 && step[c[1]] == 0 && step[c[2]] == 0) continue;
        if (keeps_shape(position(c[0]), position(c[1]), position(c[2]), facing[slot_[t]], before[slot_[t]],
                        o_.min_angle))
          continue;
        // Half of the step back, four times, then all of it: a triangle at the bound beside a
        // vertex would otherwise pin it where the error is largest.
        for (uint32_t q : c)
          if (step[q] != 0) {
            const double back = halvings[q] < 4 ? 0.5 * step[q] : step[q];
            ++halvings[q];
            offset_[q] -= back, step[q] -= back, place(q);
          }
        changed = true;
      }
    }
  }

  SurfaceMesh& out_;
  const std::vector<uint32_t>& owner_;
  const SurfaceMesh& fine_;
  const std::vector<uint8_t>& fixed_;
  VertexFitOptions o_;
  IndexGroups fan_;  // output triangles around each output vertex
  IndexGroups cell_; // fine vertices of each output vertex's cell
  std::vector<double> origin_, offset_, reach_;
  std::vector<Vec3> normal_;
  std::vector<double> triangle_error_;
  std::vector<uint32_t> triangle_; // nearest output triangle of each fine vertex
  IndexGroups by_triangle_;
  std::vector<Contact> contact_, sample_contact_;
  std::vector<uint32_t> slot_;            // each region triangle's place in the sample arrays
  std::vector<uint32_t> sample_triangle_; // each sample's nearest fine triangle, kept between sweeps
  IndexGroups fine_fan_;                  // fine triangles around each fine vertex
  size_t slot_count_ = 0;
  std::vector<uint8_t> in_region_; // triangles around the vertices that move
  std::vector<double> step_;
  tbb::enumerable_thread_specific<std::vector<std::pair<double, double>>> lines_;
};

} // namespace

VertexFitStats fit_vertices(SurfaceMesh& out, const std::vector<uint32_t>& owner, const SurfaceMesh& fine,
                            const std::vector<uint8_t>& fixed, const VertexFitOptions& options) {
  if (out.triangle_count() == 0 || options.sweeps <= 0) return {};
  return VertexFit(out, owner, fine, fixed, options).run();
}

} // namespace delone::remesh
