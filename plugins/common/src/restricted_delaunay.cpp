#include <delone_common/consistent_orientation.hpp>
#include <delone_common/mesh_topology.hpp>
#include <delone_common/restricted_delaunay.hpp>
#include <delone_common/triangle_quality.hpp>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_with_circumcenter_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <queue>
#include <unordered_map>

namespace delone {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
// Cells cache their circumcentre: every facet evaluation needs its two cells' (the ends of
// its dual edge), and a cell is asked from each of its four facets.
using Tds = CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_3<K>,
                                                 CGAL::Delaunay_triangulation_cell_base_with_circumcenter_3<K>>;
using Dt = CGAL::Delaunay_triangulation_3<K, Tds>;
using Point = K::Point_3;
using Vh = Dt::Vertex_handle;
using Ch = Dt::Cell_handle;

Vec3 v3(const Point& p) {
  return {p.x(), p.y(), p.z()};
}
Point pt(const Vec3& v) {
  return Point(v[0], v[1], v[2]);
}

struct FacetEval {
  bool restricted = false;
  Vec3 centre{};           // surface Delaunay ball centre
  double radius = 0;       // its radius
  double min_angle = 0;    // degrees
  double distance = 0;     // centre to the facet's circumcentre
  double size = 0;         // the size bound at the centre
  Vec3 dual_a{}, dual_b{}; // the dual edge's ends (orientation is decided only for the output)
};

class Refiner {
public:
  Refiner(const SurfaceDomain& d, const RefinementCriteria& c) : domain_(d), criteria_(c) {}

  // The facet's dual Voronoi edge, clipped to the domain's ball; false when it misses the ball.
  // `far`: an end was more than a thousand ball radii away (a nearly flat cell), where the
  // computed circumcentre may not be the Voronoi vertex; see empty_ball().
  bool dual_segment(const Dt::Facet& f, Vec3& a, Vec3& b, bool* far = nullptr) const {
    const Ch c = f.first;
    const int i = f.second;
    const Dt::Facet m = dt_.mirror_facet(f);
    const bool c_inf = dt_.is_infinite(c), m_inf = dt_.is_infinite(m.first);
    if (c_inf && m_inf) return false;
    if (!c_inf && !m_inf) {
      a = v3(dt_.dual(c));
      b = v3(dt_.dual(m.first));
    } else {
      // A hull facet: its dual is a ray from the finite cell's circumcentre, away from the
      // cell; clip it at the domain's ball.
      const Ch fin = c_inf ? m.first : c;
      const int fi = c_inf ? m.second : i;
      const Point p0 = fin->vertex((fi + 1) & 3)->point(), p1 = fin->vertex((fi + 2) & 3)->point(),
                  p2 = fin->vertex((fi + 3) & 3)->point();
      Vec3 n = v3(CGAL::ORIGIN + CGAL::cross_product(p1 - p0, p2 - p0));
      const Vec3 opposite = v3(fin->vertex(fi)->point());
      if (dot(n, sub(opposite, v3(p0))) > 0) n = scale(-1, n);
      const double l = norm(n);
      if (!(l > 0)) return false;
      a = v3(dt_.dual(fin));
      const double reach = norm(sub(a, domain_.centre())) + 2 * domain_.radius();
      b = add(a, scale(reach / l, n));
    }
    // The surface lies in the domain's ball: clip the dual edge to it. The edge lies on the
    // line through the facet's circumcentre along its normal; parametrise it from there, not
    // from its ends: the circumcentre of a nearly flat cell (four samples on one flat input
    // triangle, common once the size is below the input's edge length) can be 1e15 away, and
    // a + t (b - a), or a quadratic with 1e24 terms, then keeps no digit near the ball, so
    // neighbouring facets disagreed on crossings and the restricted surface got holes. An
    // end inside the ball is kept exactly, so facets sharing it see the same point.
    {
      const Point q0 = f.first->vertex((i + 1) & 3)->point(), q1 = f.first->vertex((i + 2) & 3)->point(),
                  q2 = f.first->vertex((i + 3) & 3)->point();
      const Vec3 cc = v3(CGAL::circumcenter(q0, q1, q2));
      const Vec3 d = sub(b, a);
      Vec3 n = v3(CGAL::ORIGIN + CGAL::cross_product(q1 - q0, q2 - q0));
      const double ln = norm(n);
      if (!(ln > 0) || !std::isfinite(ln)) return false;
      n = scale((dot(n, d) < 0 ? -1.0 : 1.0) / ln, n); // along a -> b
      const double sa = dot(sub(a, cc), n), sb = dot(sub(b, cc), n);
      if (far) *far = std::abs(sa) > 1e3 * domain_.radius() || std::abs(sb) > 1e3 * domain_.radius();
      const Vec3 c = domain_.centre();
      const double R = domain_.radius();
      const double foot = dot(sub(c, cc), n);
      const Vec3 off = sub(add(cc, scale(foot, n)), c);
      const double disc = R * R - dot(off, off);
      if (!(disc >= 0)) return false;
      const double half = std::sqrt(disc);
      const double s0 = std::max(sa, foot - half), s1 = std::min(sb, foot + half);
      if (!(s0 <= s1)) return false;
      const Vec3 a2 = s0 == sa ? a : add(cc, scale(s0, n)), b2 = s1 == sb ? b : add(cc, scale(s1, n));
      a = a2, b = b2;
    }
    return true;
  }

  // One side of each facet stands for it, so its dual segment always runs the same way and
  // the oracle (a first hit, a bisection) always answers the same centre, wherever the facet
  // is reached from: the side whose opposite vertex is lexicographically smaller (the
  // infinite vertex last). Memory addresses would do within a run but not across runs.
  Dt::Facet canonical(const Dt::Facet& f) const {
    const Dt::Facet m = dt_.mirror_facet(f);
    const Vh p = f.first->vertex(f.second), q = m.first->vertex(m.second);
    if (dt_.is_infinite(p)) return m;
    if (dt_.is_infinite(q)) return f;
    return q->point() < p->point() ? m : f;
  }

  FacetEval evaluate(const Dt::Facet& facet) const {
    const Dt::Facet f = canonical(facet);
    Vec3 a, b, hit;
    bool far = false;
    if (!dual_segment(f, a, b, &far) || !domain_.intersect(a, b, hit)) return FacetEval{};
    if (far && !empty_ball(f, hit)) return FacetEval{};
    return restricted(f, a, b, hit);
  }

  // Whether no vertex is nearer to the ball centre than the facet's own: true on the exact
  // Voronoi edge; a segment between two far, inexact circumcentres can stray off it, and its
  // crossing is then no surface Delaunay ball (knot1 at size 0.005 proposed centres that were
  // vertices already).
  bool empty_ball(const Dt::Facet& f, const Vec3& centre) const {
    const double r = norm(sub(centre, v3(f.first->vertex((f.second + 1) & 3)->point())));
    const Vh nearest = dt_.nearest_vertex(pt(centre), f.first);
    return !(norm(sub(v3(nearest->point()), centre)) < r * (1 - 1e-9));
  }

  // A restricted facet's surface Delaunay ball (centre `hit` on its dual edge a-b) and shape.
  FacetEval restricted(const Dt::Facet& f, const Vec3& a, const Vec3& b, const Vec3& hit) const {
    FacetEval e;
    const Ch c = f.first;
    const int i = f.second;
    e.restricted = true;
    e.centre = hit;
    const Vec3 p0 = v3(c->vertex((i + 1) & 3)->point()), p1 = v3(c->vertex((i + 2) & 3)->point()),
               p2 = v3(c->vertex((i + 3) & 3)->point());
    e.radius = norm(sub(hit, p0));
    const auto ang = triangle_angles(p0, p1, p2);
    e.min_angle = *std::min_element(ang.begin(), ang.end());
    const Point cc = CGAL::circumcenter(pt(p0), pt(p1), pt(p2));
    e.distance = norm(sub(hit, v3(cc)));
    e.size = std::min(criteria_.size, domain_.sizing(hit));
    e.dual_a = a;
    e.dual_b = b;
    return e;
  }

  // How bad a restricted facet is: > 1 means it must be refined.
  double badness(const FacetEval& e) const {
    double b = 0;
    // The angle bound terminates on smooth surfaces (Exercise 7.12); at the creases of a
    // piecewise-linear input it can cascade to ever smaller facets, so it applies only to
    // facets whose ball is larger than angle_exempt_fraction of the local size bound.
    if (e.min_angle < criteria_.angle_degrees && !(e.radius <= criteria_.angle_exempt_fraction * e.size))
      b = std::max(b, criteria_.angle_degrees / std::max(e.min_angle, 1e-3));
    if (e.radius > e.size) b = std::max(b, e.radius / e.size);
    if (e.distance > criteria_.distance) b = std::max(b, e.distance / criteria_.distance);
    return b;
  }

  struct Entry {
    double priority;
    Vh v[3];
    bool operator<(const Entry& o) const { return priority < o.priority; }
  };

  void consider(const Dt::Facet& f) {
    const FacetEval e = evaluate(f);
    if (!e.restricted) return;
    const double b = badness(e);
    if (b <= 1) return;
    Entry entry{b,
                {f.first->vertex((f.second + 1) & 3), f.first->vertex((f.second + 2) & 3),
                 f.first->vertex((f.second + 3) & 3)}};
    queue_.push(entry);
  }

  // Inserts p; returns false if it was already a vertex (then nothing changes).
  // `near` starts the point location (default: the last insertion's cell).
  bool insert(const Vec3& p, Ch near = Ch()) {
    const size_t before = dt_.number_of_vertices();
    const Vh v = dt_.insert(pt(p), near != Ch() ? near : hint_);
    if (dt_.number_of_vertices() == before) return false;
    hint_ = v->cell();
    std::vector<Ch> cells;
    dt_.incident_cells(v, std::back_inserter(cells));
    // The facets of the new cells: the star's boundary facets (opposite v) once each, and
    // those through v, each shared by two new cells, once (evaluation does not depend on the
    // side it is reached from).
    seen_.clear();
    for (const Ch& c : cells) {
      const int opposite = c->index(v);
      for (int i = 0; i < 4; ++i) {
        if (i != opposite) {
          Vh x = c->vertex((i + 1) & 3), y = c->vertex((i + 2) & 3);
          if (x == v) x = c->vertex((i + 3) & 3);
          if (y == v) y = c->vertex((i + 3) & 3);
          const std::pair<const void*, const void*> key =
              &*x < &*y ? std::make_pair<const void*, const void*>(&*x, &*y)
                        : std::make_pair<const void*, const void*>(&*y, &*x);
          if (std::find(seen_.begin(), seen_.end(), key) != seen_.end()) continue;
          seen_.push_back(key);
        }
        consider(Dt::Facet(c, i));
      }
    }
    return true;
  }

  RefinementResult run(const ProgressFn& progress) {
    RefinementResult r;
    for (const Vec3& p : domain_.initial_points())
      dt_.insert(pt(p));
    for (auto f = dt_.finite_facets_begin(); f != dt_.finite_facets_end(); ++f)
      consider(*f);
    size_t since_report = 0;
    auto refine_queue = [&](size_t& counter) {
      while (!queue_.empty()) {
        const Entry e = queue_.top();
        queue_.pop();
        Ch c;
        int i, j, k;
        if (!dt_.is_facet(e.v[0], e.v[1], e.v[2], c, i, j, k)) continue; // no longer a facet
        const Dt::Facet f(c, 6 - i - j - k);
        const FacetEval ev = evaluate(f);
        if (!ev.restricted || badness(ev) <= 1) continue;
        if (dt_.number_of_vertices() >= criteria_.max_points) {
          r.converged = false;
          return;
        }
        // The centre is on the facet's dual edge, in conflict with its cells: locating it from
        // one of them is a short walk, where the last insertion may be across the surface.
        if (insert(ev.centre, dt_.is_infinite(c) ? dt_.mirror_facet(f).first : c)) ++counter;
        if (progress && ++since_report == 1000) {
          since_report = 0;
          progress(std::min(0.95, double(dt_.number_of_vertices()) / double(criteria_.max_points)));
        }
      }
    };
    refine_queue(r.steps);
    // Topological refinement: facets on boundary or non-manifold edges of the restricted
    // triangulation are refined too, until it is a closed 2-manifold (as CGAL's manifold
    // criterion does). Their ball centres are surface points at positive distance, so this
    // only adds points.
    // A safety stop: when this would more than double the sample, something is wrong (a
    // feature below the sampling's resolution, or an oracle that answers inconsistently);
    // stop and report not converged rather than run away.
    const size_t before_manifold = dt_.number_of_vertices();
    std::vector<std::pair<Dt::Facet, FacetEval>> facets;
    bool facets_current = false; // the last round inserted nothing: its facets are the output's
    for (int round = 0; criteria_.manifold && r.converged && round < 50; ++round) {
      if (r.manifold_steps > before_manifold) {
        r.converged = false;
        break;
      }
      facets = restricted_facets();
      // Edges by their vertices' addresses, sorted: an edge is bad unless it occurs twice.
      using Edge = std::pair<const void*, const void*>;
      auto edge = [](const Dt::Facet& f, int k) {
        const void* a = &*f.first->vertex((f.second + 1 + k) & 3);
        const void* b = &*f.first->vertex((f.second + 1 + (k + 1) % 3) & 3);
        return a < b ? Edge{a, b} : Edge{b, a};
      };
      std::vector<Edge> edges;
      edges.reserve(3 * facets.size());
      for (const auto& fe : facets)
        for (int k = 0; k < 3; ++k)
          edges.push_back(edge(fe.first, k));
      std::sort(edges.begin(), edges.end());
      auto count = [&](const Edge& e) {
        const auto range = std::equal_range(edges.begin(), edges.end(), e);
        return range.second - range.first;
      };
      // Per bad edge, only its facet with the largest ball, largest first, and only while that
      // facet still exists: inserting every facet's centre at once crowded points around
      // non-manifold spots and the manifold phase cascaded (armadillo at size 0.0032).
      std::vector<std::pair<Edge, size_t>> largest; // bad edge -> facet index
      for (size_t n = 0; n < facets.size(); ++n)
        for (int k = 0; k < 3; ++k) {
          const Edge e = edge(facets[n].first, k);
          if (count(e) != 2) largest.emplace_back(e, n);
        }
      std::sort(largest.begin(), largest.end(), [&](const auto& x, const auto& y) {
        return x.first != y.first ? x.first < y.first : facets[x.second].second.radius > facets[y.second].second.radius;
      });
      std::vector<size_t> chosen;
      for (size_t n = 0; n < largest.size(); ++n)
        if (n == 0 || largest[n].first != largest[n - 1].first) chosen.push_back(largest[n].second);
      std::sort(chosen.begin(), chosen.end());
      chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
      std::sort(chosen.begin(), chosen.end(), [&](size_t x, size_t y) {
        return facets[x].second.radius != facets[y].second.radius ? facets[x].second.radius > facets[y].second.radius
                                                                  : x < y;
      });
      std::vector<std::array<Vh, 3>> triples;
      for (size_t n : chosen) {
        const Dt::Facet& f = facets[n].first;
        triples.push_back({f.first->vertex((f.second + 1) & 3), f.first->vertex((f.second + 2) & 3),
                           f.first->vertex((f.second + 3) & 3)});
      }
      size_t added = 0;
      for (size_t m = 0; m < chosen.size(); ++m) {
        Ch c;
        int i, j, k;
        if (!dt_.is_facet(triples[m][0], triples[m][1], triples[m][2], c, i, j, k)) continue;
        if (insert(facets[chosen[m]].second.centre)) ++added;
      }
      if (!added) {
        facets_current = true;
        break;
      }
      r.manifold_steps += added;
      refine_queue(r.steps);
    }

    // The output: restricted facets, oriented so the normal points to the outer side.
    std::unordered_map<const void*, uint32_t> index;
    r.min_angle = 180;
    if (!facets_current) facets = restricted_facets();
    // Both ends of the dual edge may lie on the same side of the facet's plane, so orient by
    // the direction in which the edge leaves the inside, not by either end (one batch).
    std::vector<Vec3> starts;
    starts.reserve(facets.size());
    for (const auto& fe : facets)
      starts.push_back(fe.second.dual_a);
    std::vector<uint8_t> starts_inside;
    domain_.inside_all(starts, starts_inside);
    for (size_t n = 0; n < facets.size(); ++n) {
      const auto& [f, e] = facets[n];
      uint32_t ids[3];
      for (int k = 0; k < 3; ++k) {
        const Vh v = f.first->vertex((f.second + 1 + k) & 3);
        auto it = index.find(&*v);
        if (it == index.end()) {
          it = index.emplace(&*v, uint32_t(r.mesh.vertex_count())).first;
          const Vec3 p = v3(v->point());
          r.mesh.positions.insert(r.mesh.positions.end(), p.begin(), p.end());
        }
        ids[k] = it->second;
      }
      const Vec3 a = r.mesh.vertex(ids[0]), b = r.mesh.vertex(ids[1]), c = r.mesh.vertex(ids[2]);
      const Vec3 outward = starts_inside[n] ? sub(e.dual_b, e.dual_a) : sub(e.dual_a, e.dual_b);
      if (dot(cross(sub(b, a), sub(c, a)), outward) < 0) std::swap(ids[1], ids[2]);
      r.mesh.triangles.insert(r.mesh.triangles.end(), {ids[0], ids[1], ids[2]});
      r.min_angle = std::min(r.min_angle, e.min_angle);
      r.max_radius = std::max(r.max_radius, e.radius);
      r.max_distance = std::max(r.max_distance, e.distance);
      r.max_size_ratio = std::max(r.max_size_ratio, e.radius / e.size);
      if (e.radius <= criteria_.angle_exempt_fraction * e.size)
        ++r.angle_exempt_facets;
      else
        r.min_angle_enforced = std::min(r.min_angle_enforced, e.min_angle);
    }
    // The per-facet inside test decides each facet alone and can err where the surface
    // oracle's inside test grazes an edge; propagation makes the winding agree everywhere and
    // the signed volume makes it outward.
    orient_consistently(r.mesh);
    r.points = dt_.number_of_vertices();
    if (progress) progress(1.0);
    return r;
  }

  // Every restricted facet: the dual edges first, then one batch through the oracle (the
  // mesh domain's runs in parallel).
  std::vector<std::pair<Dt::Facet, FacetEval>> restricted_facets() const {
    std::vector<Dt::Facet> candidates;
    std::vector<Vec3> ends;
    std::vector<uint8_t> far_ends;
    for (auto it = dt_.finite_facets_begin(); it != dt_.finite_facets_end(); ++it) {
      const Dt::Facet f = canonical(*it);
      Vec3 a, b;
      bool far = false;
      if (!dual_segment(f, a, b, &far)) continue;
      candidates.push_back(f);
      far_ends.push_back(far);
      ends.push_back(a);
      ends.push_back(b);
    }
    std::vector<uint8_t> crosses;
    std::vector<Vec3> hits;
    domain_.intersect_all(ends, crosses, hits);
    std::vector<std::pair<Dt::Facet, FacetEval>> out;
    for (size_t k = 0; k < candidates.size(); ++k)
      if (crosses[k] && (!far_ends[k] || empty_ball(candidates[k], hits[k])))
        out.emplace_back(candidates[k], restricted(candidates[k], ends[2 * k], ends[2 * k + 1], hits[k]));
    return out;
  }

private:
  const SurfaceDomain& domain_;
  const RefinementCriteria& criteria_;
  Dt dt_;
  Ch hint_;
  std::priority_queue<Entry> queue_;
  std::vector<std::pair<const void*, const void*>> seen_; // facets through the new vertex
};

} // namespace

RefinementResult refine_restricted_delaunay(const SurfaceDomain& domain, const RefinementCriteria& criteria,
                                            const ProgressFn& progress) {
  Refiner refiner(domain, criteria);
  return refiner.run(progress);
}

} // namespace delone
