#include <delone_common/consistent_orientation.hpp>
#include <delone_common/mesh_topology.hpp>
#include <delone_common/restricted_delaunay.hpp>
#include <delone_common/union_find.hpp>
#include <delone_geometry/triangle_measures.hpp>

#include "refinement_cell.hpp"
#include "rotated_domain.hpp"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <queue>
#include <tuple>
#include <unordered_map>

namespace delone {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
// Vertices carry their index in the output.
using Tds = CGAL::Triangulation_data_structure_3<CGAL::Triangulation_vertex_base_with_info_3<uint32_t, K>,
                                                 RefinementCell<K>>;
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

// body(k) for k < n, in parallel when there are enough (a single insertion's few dozen facets
// are not worth the tasks).
constexpr size_t kParallelFacets = 256;
template <class Body> void for_each_index(size_t n, const Body& body) {
  if (n < kParallelFacets) {
    for (size_t k = 0; k < n; ++k)
      body(k);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 64), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k != r.end(); ++k)
      body(k);
  });
}

struct FacetEval {
  Ch cell; // the facet, from its canonical side
  int index = 0;
  Vec3 centre{};        // surface Delaunay ball centre
  double radius = 0;    // its radius
  double min_angle = 0; // degrees
  double distance = 0;  // centre to the facet's circumcentre
  double size = 0;      // the size bound at the centre
};

class Refiner {
public:
  Refiner(const SurfaceDomain& d, const RefinementCriteria& c) : domain_(d), criteria_(c) {}

  // The facet's dual Voronoi edge, clipped to the domain's ball; false when it misses the ball.
  // `far`: an end was more than a thousand ball radii away (a nearly flat cell), where the
  // computed circumcentre may not be the Voronoi vertex; see empty_ball().
  // `ends`: the cells whose circumcentres a and b are (null: the infinite cell); `clipped`: bit
  // e set where end e was moved onto the ball (that cell's circumcentre lies outside it).
  bool dual_segment(const Dt::Facet& f, Vec3& a, Vec3& b, bool* far = nullptr, Ch* ends = nullptr,
                    uint8_t* clipped = nullptr) const {
    if (clipped) *clipped = 0;
    const Ch c = f.first;
    const Dt::Facet m = dt_.mirror_facet(f);
    const bool c_inf = dt_.is_infinite(c), m_inf = dt_.is_infinite(m.first);
    if (c_inf && m_inf) return false;
    if (!c_inf && !m_inf) {
      a = v3(dt_.dual(c));
      b = v3(dt_.dual(m.first));
      // Both ends inside the domain's ball (most facets): nothing to clip, and neither end is
      // far (an end inside the ball is within 2 R of the facet's plane).
      const double R2 = domain_.radius() * domain_.radius();
      if (dot(sub(a, domain_.centre()), sub(a, domain_.centre())) <= R2 &&
          dot(sub(b, domain_.centre()), sub(b, domain_.centre())) <= R2) {
        if (far) *far = false;
        if (ends) ends[0] = c, ends[1] = m.first;
        return true;
      }
      if (ends) ends[0] = c, ends[1] = m.first;
    } else if (!hull_ray(f, m, a, b, ends, clipped)) {
      return false;
    }
    return clip_to_ball(f, a, b, far, clipped);
  }

  // A hull facet: its dual is a ray from the finite cell's circumcentre, away from the cell,
  // given as a segment reaching past the domain's ball.
  bool hull_ray(const Dt::Facet& f, const Dt::Facet& m, Vec3& a, Vec3& b, Ch* ends, uint8_t* clipped) const {
    const bool c_inf = dt_.is_infinite(f.first);
    const Ch fin = c_inf ? m.first : f.first;
    const int fi = c_inf ? m.second : f.second;
    const Point p0 = fin->vertex((fi + 1) & 3)->point(), p1 = fin->vertex((fi + 2) & 3)->point(),
                p2 = fin->vertex((fi + 3) & 3)->point();
    Vec3 n = v3(CGAL::ORIGIN + CGAL::cross_product(p1 - p0, p2 - p0));
    const Vec3 opposite = v3(fin->vertex(fi)->point());
    if (dot(n, sub(opposite, v3(p0))) > 0) n = scale(-1, n);
    const double l = norm(n);
    if (!(l > 0)) return false;
    a = v3(dt_.dual(fin));
    if (ends) ends[0] = fin, ends[1] = Ch();
    if (clipped) *clipped = 2;
    const double reach = norm(sub(a, domain_.centre())) + 2 * domain_.radius();
    b = add(a, scale(reach / l, n));
    return true;
  }

  // The surface lies in the domain's ball: clip the dual edge to it. The edge lies on the
  // line through the facet's circumcentre along its normal; parametrise it from there, not
  // from its ends: the circumcentre of a nearly flat cell (four samples on one flat input
  // triangle, common once the size is below the input's edge length) can be 1e15 away, and
  // a + t (b - a), or a quadratic with 1e24 terms, then keeps no digit near the ball, so
  // neighbouring facets disagreed on crossings and the restricted surface got holes. An
  // end inside the ball is kept exactly, so facets sharing it see the same point.
  bool clip_to_ball(const Dt::Facet& f, Vec3& a, Vec3& b, bool* far, uint8_t* clipped) const {
    const int i = f.second;
    const Point q0 = f.first->vertex((i + 1) & 3)->point(), q1 = f.first->vertex((i + 2) & 3)->point(),
                q2 = f.first->vertex((i + 3) & 3)->point();
    const Vec3 d = sub(b, a);
    Vec3 n = v3(CGAL::ORIGIN + CGAL::cross_product(q1 - q0, q2 - q0));
    const double ln = norm(n);
    Vec3 cc;
    if (ln > 0 && std::isfinite(ln)) {
      cc = v3(CGAL::circumcenter(q0, q1, q2));
      n = scale((dot(n, d) < 0 ? -1.0 : 1.0) / ln, n); // along a -> b
    } else {
      // Collinear vertices (samples on a line of a flat face, common on axis-aligned CAD
      // parts): no circumcentre, but the two cells' circumcentres still bound the dual edge,
      // and the facet must stay visible to be refined away.
      const double ld = norm(d);
      if (!(ld > 0) || !std::isfinite(ld)) return false;
      cc = a;
      n = scale(1 / ld, d);
    }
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
    if (clipped) *clipped = uint8_t((s0 != sa ? 1 : 0) | (s1 != sb ? 2 : 0));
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

  // Whether no vertex is nearer to the ball centre than the facet's own: true on the exact
  // Voronoi edge; a segment between two far, inexact circumcentres can stray off it, and its
  // crossing is then no surface Delaunay ball (knot1 at size 0.005 proposed centres that were
  // vertices already). The balls through the facet's vertices centred on its dual line form a
  // pencil; on either side of the facet's plane, the first vertex such a ball takes in as its
  // centre moves to that side is the opposite vertex of the facet's cell there (its
  // circumball is empty), so these two vertices decide.
  bool empty_ball(const Dt::Facet& f, const Vec3& centre) const {
    const double r = norm(sub(centre, v3(f.first->vertex((f.second + 1) & 3)->point())));
    const Dt::Facet m = dt_.mirror_facet(f);
    for (const Vh& v : {f.first->vertex(f.second), m.first->vertex(m.second)})
      if (!dt_.is_infinite(v) && norm(sub(v3(v->point()), centre)) < r * (1 - 1e-9)) return false;
    return true;
  }

  // A restricted facet's surface Delaunay ball (centre `hit` on its dual edge) and shape.
  FacetEval restricted(const Dt::Facet& f, const Vec3& hit) const {
    FacetEval e;
    const Ch c = f.first;
    const int i = f.second;
    e.cell = c;
    e.index = i;
    e.centre = hit;
    const Vec3 p0 = v3(c->vertex((i + 1) & 3)->point()), p1 = v3(c->vertex((i + 2) & 3)->point()),
               p2 = v3(c->vertex((i + 3) & 3)->point());
    e.radius = norm(sub(hit, p0));
    e.min_angle = smallest_angle(p0, p1, p2);
    const Point cc = CGAL::circumcenter(pt(p0), pt(p1), pt(p2));
    e.distance = norm(sub(hit, v3(cc)));
    e.size = criteria_.size; // the sizing field is applied by the caller (it may not be thread-safe)
    return e;
  }

  // How bad a restricted facet is: > 1 means it must be refined.
  double badness(const FacetEval& e) const {
    double b = 0;
    // The angle bound terminates on smooth surfaces (Exercise 7.12). It applies to every facet:
    // the two-sided oracle and the nudge removed the cascades at the creases of piecewise-linear
    // inputs that an exemption of small facets used to stop (issue 18).
    if (e.min_angle < criteria_.angle_degrees)
      b = std::max(b, criteria_.angle_degrees / std::max(e.min_angle, 1e-3));
    if (e.radius > e.size) b = std::max(b, e.radius / e.size);
    if (e.distance > criteria_.distance) b = std::max(b, e.distance / criteria_.distance);
    return b;
  }

  // A bad facet: its evaluation, current while the evaluation's generation is unchanged (a
  // release bumps it), so a queued facet is checked without touching the triangulation.
  struct Entry {
    double priority;
    double tie; // equal priorities (symmetric configurations) are ordered by the ball centre
    uint32_t eval, generation;
    bool operator<(const Entry& o) const {
      return priority != o.priority ? priority < o.priority : tie < o.tie;
    }
  };

  void release(Ch c, int i) {
    uint32_t& slot = c->facet_eval[i];
    if (slot == kNoFacetEval) return;
    ++generation_[slot];
    free_.push_back(slot);
    slot = kNoFacetEval;
  }

  uint32_t store(const FacetEval& e) {
    if (free_.empty()) {
      evals_.push_back(e);
      generation_.push_back(0);
      return uint32_t(evals_.size() - 1);
    }
    const uint32_t id = free_.back();
    free_.pop_back();
    evals_[id] = e;
    return id;
  }

  // Evaluates facets (from either side, each once) and queues the bad ones. The dual edges are
  // computed in parallel and go to the oracle as one batch; the triangulation is only read
  // meanwhile (when in parallel, circumcentres are cached first, so even the caches are not
  // written).
  void evaluate(const std::vector<Dt::Facet>& facets) {
    const size_t n = facets.size();
    if (n >= kParallelFacets)
      for (const Dt::Facet& f : facets) {
        if (!dt_.is_infinite(f.first)) dt_.dual(f.first);
        const Ch m = f.first->neighbor(f.second);
        if (!dt_.is_infinite(m)) dt_.dual(m);
      }
    canon_.resize(n);
    ends_.resize(2 * n);
    end_cells_.resize(2 * n);
    clipped_.resize(n);
    flags_.resize(n);
    auto segment = [&](size_t k) {
      canon_[k] = canonical(facets[k]);
      bool far = false;
      const bool ok =
          dual_segment(canon_[k], ends_[2 * k], ends_[2 * k + 1], &far, &end_cells_[2 * k], &clipped_[k]);
      flags_[k] = uint8_t(ok) | uint8_t(far << 1);
    };
    for_each_index(n, segment);
    // Only the facets whose dual edge meets the domain's ball go to the oracle.
    size_t kept = 0;
    for (size_t k = 0; k < n; ++k)
      if (flags_[k] & 1) {
        ends_[2 * kept] = ends_[2 * k];
        ends_[2 * kept + 1] = ends_[2 * k + 1];
        end_cells_[2 * kept] = end_cells_[2 * k];
        end_cells_[2 * kept + 1] = end_cells_[2 * k + 1];
        clipped_[kept] = clipped_[k];
        ++kept;
      }
    ends_.resize(2 * kept);
    domain_.intersect_all(ends_, crosses_, hits_);
    if (domain_.two_sided()) keep_two_sided(kept);
    // Shapes in parallel too; then, in order, the rare checks that walk the triangulation, the
    // sizing field (its evaluator may not be thread-safe), the slots and the queue.
    at_.resize(n);
    for (size_t k = 0, next = 0; k < n; ++k)
      at_[k] = (flags_[k] & 1) ? uint32_t(next++) : UINT32_MAX;
    shapes_.resize(n);
    auto shape = [&](size_t k) {
      const uint32_t at = at_[k];
      if (at != UINT32_MAX && crosses_[at]) shapes_[k] = restricted(canon_[k], hits_[at]);
    };
    for_each_index(n, shape);
    for (size_t k = 0; k < n; ++k) {
      const Dt::Facet& f = canon_[k];
      const Dt::Facet m = dt_.mirror_facet(f);
      release(f.first, f.second);
      release(m.first, m.second);
      const uint32_t at = at_[k];
      if (at == UINT32_MAX || !crosses_[at]) continue;
      if ((flags_[k] & 2) && !empty_ball(f, hits_[at])) continue;
      FacetEval& e = shapes_[k];
      e.size = std::min(e.size, domain_.sizing(e.centre));
      const uint32_t id = store(e);
      f.first->facet_eval[f.second] = id;
      const double b = badness(e);
      if (b > 1)
        queue_.push(Entry{b, e.centre[0] + 1e-3 * e.centre[1] + 1e-6 * e.centre[2], id, generation_[id]});
    }
  }

  // Two-sided domains: of the dual edges that meet the surface, keeps those whose ends lie on
  // opposite sides, with the first hit from the outside end (on the boundary of the solid even
  // where the input's sheets overlap). The sides are asked once per cell, only for cells with
  // such a facet (most facets' dual edges miss the surface); a clipped end is outside (on the
  // domain's ball).
  void keep_two_sided(size_t kept) {
    side_cells_.clear();
    side_points_.clear();
    for (size_t k = 0; k < kept; ++k)
      for (int e = 0; e < 2; ++e) {
        const Ch c = end_cells_[2 * k + e];
        if (c == Ch()) {
          continue;
        } else if (clipped_[k] & (1 << e)) {
          c->side = 0; // a circumcentre outside the ball is outside the surface
        } else if (crosses_[k] && c->side == kSideUnknown) {
          c->side = kSidePending;
          side_cells_.push_back(c);
          side_points_.push_back(ends_[2 * k + e]);
        }
      }
    domain_.inside_all(side_points_, sides_);
    for (size_t j = 0; j < side_cells_.size(); ++j)
      side_cells_[j]->side = int8_t(sides_[j] ? 1 : 0);
    reversed_.clear();
    reversed_at_.clear();
    bisected_.clear();
    bisected_at_.clear();
    for (size_t k = 0; k < kept; ++k) {
      const Ch ca = end_cells_[2 * k], cb = end_cells_[2 * k + 1];
      const int sa = ca != Ch() && !(clipped_[k] & 1) ? ca->side : 0,
                sb = cb != Ch() && !(clipped_[k] & 2) ? cb->side : 0;
      if (!crosses_[k]) {
        // The oracle's float rays missed a crossing that the sides (known from other facets)
        // show, as where a dual edge runs in the plane of a flat input face: found by
        // bisection on the inside test, so the boundary between the sides stays closed.
        if (sa >= 0 && sb >= 0 && sa != sb) {
          bisected_.push_back(ends_[2 * k + (sa == 1)]);
          bisected_.push_back(ends_[2 * k + (sa != 1)]);
          bisected_at_.push_back(uint32_t(k));
        }
        continue;
      }
      if (sa == sb) {
        crosses_[k] = 0;
      } else if (sa == 1) {
        reversed_.push_back(ends_[2 * k + 1]);
        reversed_.push_back(ends_[2 * k]);
        reversed_at_.push_back(uint32_t(k));
      }
    }
    if (!reversed_.empty()) {
      domain_.intersect_all(reversed_, reversed_crosses_, reversed_hits_);
      for (size_t j = 0; j < reversed_at_.size(); ++j)
        if (reversed_crosses_[j]) hits_[reversed_at_[j]] = reversed_hits_[j];
    }
    if (!bisected_.empty()) {
      bisect(bisected_, reversed_hits_);
      for (size_t j = 0; j < bisected_at_.size(); ++j) {
        crosses_[bisected_at_[j]] = 1;
        hits_[bisected_at_[j]] = reversed_hits_[j];
      }
    }
  }

  // For segments from an outside to an inside end (pairs in `ends`), a point where the side
  // changes, to 1e-10 of the domain's radius: all segments' midpoints at once per step.
  void bisect(const std::vector<Vec3>& ends, std::vector<Vec3>& out) const {
    const size_t n = ends.size() / 2;
    std::vector<double> lo(n, 0), hi(n, 1);
    std::vector<Vec3> mid(n);
    std::vector<uint8_t> in;
    double longest = 0;
    for (size_t k = 0; k < n; ++k)
      longest = std::max(longest, norm(sub(ends[2 * k + 1], ends[2 * k])));
    for (double width = 1; width * longest > 1e-10 * domain_.radius() && width > 1e-17; width /= 2) {
      for (size_t k = 0; k < n; ++k)
        mid[k] = add(ends[2 * k], scale(0.5 * (lo[k] + hi[k]), sub(ends[2 * k + 1], ends[2 * k])));
      domain_.inside_all(mid, in);
      for (size_t k = 0; k < n; ++k)
        (in[k] ? hi[k] : lo[k]) = 0.5 * (lo[k] + hi[k]);
    }
    out.resize(n);
    for (size_t k = 0; k < n; ++k)
      out[k] = add(ends[2 * k], scale(0.5 * (lo[k] + hi[k]), sub(ends[2 * k + 1], ends[2 * k])));
  }

  // The ball centre moved by 1e-4 of the ball's radius along the surface, in a direction drawn
  // from its coordinates (so the same facet always gets the same point). On flat, axis-aligned
  // faces (CAD parts) exact centres land on the midpoints of right triangles' hypotenuses:
  // samples on lines and circles, collinear facets without a dual edge and flat cells, and the
  // manifold phase then cascaded (CGAL's corner.off, the cubes); the nudge keeps such points in
  // general position. The nudged point is the oracle's hit of a short segment along the facet's
  // normal through the centre moved in the facet's plane, so it is on the surface as exactly
  // as the centre; where that segment misses, the centre itself.
  Vec3 nudged(const Vec3& centre, const Dt::Facet& facet) const {
    const Ch c = facet.first;
    const int i = facet.second;
    const Vec3 a = v3(c->vertex((i + 1) & 3)->point()), b = v3(c->vertex((i + 2) & 3)->point()),
               d = v3(c->vertex((i + 3) & 3)->point());
    const Vec3 n = cross(sub(b, a), sub(d, a));
    const double ln = norm(n), lab = norm(sub(b, a));
    if (!(ln > 0) || !(lab > 0)) return centre;
    const Vec3 e1 = scale(1 / lab, sub(b, a)), e2 = scale(1 / ln, cross(n, e1)), normal = scale(1 / ln, n);
    uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (double x : centre) {
      uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      h = (h ^ bits) * 0xff51afd7ed558ccdULL;
      h ^= h >> 33;
    }
    const double t = double(h & 0xffff) * (2 * M_PI / 65536.0), r = norm(sub(centre, a));
    const Vec3 moved = add(centre, add(scale(1e-4 * r * std::cos(t), e1), scale(1e-4 * r * std::sin(t), e2)));
    Vec3 hit;
    if (domain_.intersect(add(moved, scale(-0.02 * r, normal)), add(moved, scale(0.02 * r, normal)), hit) &&
        norm(sub(hit, moved)) < 1e-2 * r)
      return hit;
    return centre;
  }

  // Inserts p, the ball centre of `facet` (nudged), unless it was a vertex already (no) or it
  // encroaches a protected segment, which is split instead (split). p lies (to the nudge) on the dual edge,
  // so it is in conflict with one of the facet's two cells (the balls through the facet's
  // vertices centred on its dual edge between the two circumcentres lie in the union of the
  // two cells' circumballs): no point location is needed.
  enum class Inserted { no, yes, split };
  Inserted insert(const Vec3& centre, const Dt::Facet& facet) {
    const Vec3 p = nudged(centre, facet);
    const Point q = pt(p);
    Ch c = facet.first;
    if (dt_.side_of_sphere(c, q, true) != CGAL::ON_BOUNDED_SIDE) {
      c = c->neighbor(facet.second);
      if (dt_.side_of_sphere(c, q, true) != CGAL::ON_BOUNDED_SIDE) {
        // Rounding put p outside both: locate it (a vertex already, or elsewhere).
        Dt::Locate_type lt;
        int li, lj;
        c = dt_.locate(q, lt, li, lj, facet.first);
        if (lt == Dt::VERTEX) return Inserted::no;
      }
    }
    boundary_.clear();
    conflicts_.clear();
    dt_.find_conflicts(q, c, std::back_inserter(boundary_), std::back_inserter(conflicts_));
    uint32_t curve;
    double s0, s1;
    if (!samples_.empty() && encroached(p, curve, s0, s1))
      return split(curve, s0, s1) ? Inserted::split : Inserted::no;
    fill_hole(q);
    return Inserted::yes;
  }

  // Inserts q into the hole find_conflicts() left in boundary_ and conflicts_: the cells in
  // conflict go (their facets' evaluations and those of the facets across the hole's boundary
  // are released, since those facets' dual edges change) and the new cells are marked and
  // collected for evaluate_created().
  Vh fill_hole(const Point& q) {
    outside_.clear();
    for (const Dt::Facet& f : boundary_) {
      const Ch out = f.first->neighbor(f.second);
      const int j = out->index(f.first);
      release(out, j);
      outside_.emplace_back(out, j);
    }
    for (const Ch& k : conflicts_) {
      for (int i = 0; i < 4; ++i)
        release(k, i);
      k->mark = 0;
    }
    const Vh v = dt_.insert_in_hole(q, conflicts_.begin(), conflicts_.end(), boundary_.front().first,
                                    boundary_.front().second);
    if (touched_) {
      touched_->push_back(v);
      for (const auto& [out, j] : outside_)
        for (int k = 1; k <= 3; ++k)
          if (!dt_.is_infinite(out->vertex((j + k) & 3))) touched_->push_back(out->vertex((j + k) & 3));
    }
    for (const auto& [out, j] : outside_) {
      const Ch created = out->neighbor(j);
      created->mark = stamp_;
      created_.push_back(created);
    }
    return v;
  }

  // Protected curves (in the manner of Cheng-Dey-Ramos, Dey-Levine and CGAL Mesh_3's features,
  // with diametral balls of unweighted samples instead of weighted protecting balls): samples
  // along the creases and corners of the input, consecutive ones joined by segments whose
  // diametral balls refinement points may not enter. A point that would is not inserted; the
  // segment is split at its midpoint on the curve instead, so each segment stays a Delaunay
  // edge with an empty ball, and the restricted surface has it as an edge: the creases and
  // corners appear in the output as edges and vertices.
  void sample_curves() {
    const double spacing = criteria_.curve_spacing > 0 ? criteria_.curve_spacing : criteria_.size;
    samples_.assign(criteria_.curves.size(), {});
    min_split_ = spacing / 64;
    for (uint32_t k = 0; k < criteria_.curves.size(); ++k) {
      const FeatureCurve& c = criteria_.curves[k];
      const double L = c.length();
      if (!(L > 0) || !std::isfinite(spacing)) continue;
      // Chords within a quarter of the distance bound of the curve where it bends.
      const double deviation = std::isfinite(criteria_.distance) ? 0.25 * criteria_.distance : spacing;
      for (const double s : c.samples(spacing, deviation)) {
        // A sample a rounding away from another (curves meeting at a corner) is that one.
        const Point q = pt(c.at(s));
        Vh v;
        if (dt_.number_of_vertices() > 0) {
          v = dt_.nearest_vertex(q);
          if (CGAL::squared_distance(v->point(), q) > 1e-18 * spacing * spacing) v = Vh();
        }
        add_curve_sample(k, s, v != Vh() ? v : dt_.insert(q));
      }
    }
  }

  void add_curve_sample(uint32_t curve, double s, Vh v) {
    samples_[curve].emplace(s, v);
    on_curve_[&*v].emplace_back(curve, s);
    ++curve_samples_;
  }

  // The first protected segment whose diametral ball holds p, among those at the vertices of
  // the cells in conflict with p (a segment's ball lies in the circumballs of the cells around
  // it, so one that holds p has a cell in conflict); segments shorter than min_split_ are no
  // longer protected (a sharp corner between two curves would split them without end).
  bool encroached(const Vec3& p, uint32_t& curve, double& s0, double& s1) const {
    for (const Ch& k : conflicts_)
      for (int i = 0; i < 4; ++i) {
        const Vh v = k->vertex(i);
        if (dt_.is_infinite(v)) continue;
        const auto it = on_curve_.find(&*v);
        if (it == on_curve_.end()) continue;
        const Vec3 pv = v3(v->point());
        for (const auto& [c, s] : it->second) {
          const auto& samples = samples_[c];
          const double L = criteria_.curves[c].length();
          const bool closed = criteria_.curves[c].closed;
          const auto at = samples.find(s);
          std::pair<double, Vh> around[2] = {{0, Vh()}, {0, Vh()}}; // previous, next (unwrapped)
          if (at != samples.begin())
            around[0] = *std::prev(at);
          else if (closed)
            around[0] = {samples.rbegin()->first - L, samples.rbegin()->second};
          if (std::next(at) != samples.end())
            around[1] = *std::next(at);
          else if (closed)
            around[1] = {samples.begin()->first + L, samples.begin()->second};
          for (const auto& [sw, w] : around) {
            if (w == Vh() || w == v) continue;
            const Vec3 pw = v3(w->point());
            const double half = 0.5 * norm(sub(pw, pv));
            if (half < 0.5 * min_split_) continue;
            const Vec3 mid = scale(0.5, add(pv, pw));
            if (norm(sub(p, mid)) < half) {
              curve = c;
              s0 = std::min(s, sw);
              s1 = std::max(s, sw);
              return true;
            }
          }
        }
      }
    return false;
  }

  // Splits the protected segment [s0, s1] of a curve at its midpoint on the curve.
  bool split(uint32_t curve, double s0, double s1) {
    const FeatureCurve& c = criteria_.curves[curve];
    const double L = c.length();
    double mid = 0.5 * (s0 + s1);
    if (mid < 0) mid += L;
    if (mid >= L && c.closed) mid -= L;
    const Point q = pt(c.at(mid));
    Dt::Locate_type lt;
    int li, lj;
    const auto near = samples_[curve].lower_bound(std::max(0.0, std::min(mid, L)));
    const Ch start = near != samples_[curve].end() ? near->second->cell() : Ch();
    const Ch cell = dt_.locate(q, lt, li, lj, start);
    if (lt == Dt::VERTEX) return false;
    boundary_.clear();
    conflicts_.clear();
    dt_.find_conflicts(q, cell, std::back_inserter(boundary_), std::back_inserter(conflicts_));
    add_curve_sample(curve, mid, fill_hole(q));
    ++curve_splits_;
    return true;
  }

  void begin_batch() {
    stamp_ += 2;
    created_.clear();
  }

  // Evaluates the facets of the cells the batch created and that are still there, each once.
  void evaluate_created() {
    const uint32_t live = stamp_ + 1;
    cells_.clear();
    for (const Ch& c : created_)
      if (c->mark == stamp_) {
        c->mark = live;
        cells_.push_back(c);
      }
    facets_.clear();
    for (const Ch& c : cells_)
      for (int i = 0; i < 4; ++i) {
        const Ch m = c->neighbor(i);
        // Between two new cells: reached from its canonical side only (a choice by the points,
        // not by addresses, so the queue's order and the output do not follow memory layout).
        if (m->mark == live && canonical(Dt::Facet(c, i)).first != c) continue;
        facets_.emplace_back(c, i);
      }
    for (const Ch& c : cells_)
      c->mark = 0;
    created_.clear();
    evaluate(facets_);
  }

  RefinementResult run(const ProgressFn& progress) {
    progress_ = &progress;
    RefinementResult r;
    sample_curves();
    insert_initial_points();
    // No 3D triangulation (no initial points: no surface was found; or all in one plane):
    // nothing is restricted, and the caller reports the empty result.
    if (dt_.dimension() < 3) {
      r.points = dt_.number_of_vertices();
      r.flat = r.points >= 3;
      r.converged = false;
      return r;
    }
    {
      std::vector<Dt::Facet> all(dt_.finite_facets_begin(), dt_.finite_facets_end());
      evaluate(all);
    }
    refine_queue(r);
    std::vector<uint32_t> facets; // evaluations of the restricted facets
    const bool facets_current = refine_to_manifold(r, facets);
    write_output(r, facets, facets_current);
    if (progress) progress(1.0);
    return r;
  }

  // With curve samples in, initial points near them only make short edges.
  void insert_initial_points() {
    const double clearance = samples_.empty() ? 0 : 16 * min_split_;
    for (const Vec3& p : domain_.initial_points())
      if (clearance == 0 || dt_.number_of_vertices() == 0 ||
          norm(sub(v3(dt_.nearest_vertex(pt(p))->point()), p)) >= clearance)
        dt_.insert(pt(p));
  }

  // The last fraction sent, repeated as a poll after the refinement.
  void poll() const {
    if (*progress_) (*progress_)(reported_);
  }

  // Bad facets are refined worst first, strictly: after each insertion the new cells' facets
  // are evaluated and queued before the next pop. Batches of the worst 16-128 facets, their
  // new facets evaluated together in parallel, were no faster on 2 cores (within the
  // machine's 20-30% noise) and left non-manifold edges for the manifold phase where the
  // strict order left none (elephant, knot1 at size 0.005), so the manifold phase alone
  // inserts in batches.
  void refine_queue(RefinementResult& r) {
    while (!queue_.empty()) {
      const Entry e = queue_.top();
      queue_.pop();
      if (generation_[e.eval] != e.generation) continue; // changed since it was queued
      if (dt_.number_of_vertices() >= criteria_.max_points) {
        r.converged = false;
        return;
      }
      begin_batch();
      const FacetEval& ev = evals_[e.eval];
      const Inserted got = insert(ev.centre, Dt::Facet(ev.cell, ev.index));
      if (got == Inserted::yes) ++r.steps;
      // A split segment: the facet is asked again (its centre may now be free to go in).
      if (got == Inserted::split) queue_.push(e);
      evaluate_created();
      if (*progress_ && ++since_report_ == 250) {
        since_report_ = 0;
        reported_ = std::min(0.95, double(dt_.number_of_vertices()) / double(criteria_.max_points));
        (*progress_)(reported_);
      }
    }
  }

  using Edge = std::pair<const void*, const void*>; // by its vertices' addresses, ordered
  static Edge facet_edge(const Dt::Facet& f, int k) {
    const void* a = &*f.first->vertex((f.second + 1 + k) & 3);
    const void* b = &*f.first->vertex((f.second + 1 + (k + 1) % 3) & 3);
    return a < b ? Edge{a, b} : Edge{b, a};
  }

  // Topological refinement: facets on boundary or non-manifold edges of the restricted
  // triangulation are refined too, until it is a closed 2-manifold (as CGAL's manifold
  // criterion does). Their ball centres are surface points at positive distance, so this
  // only adds points. A safety stop: when this would more than double the sample, something
  // is wrong (a feature below the sampling's resolution, or an oracle that answers
  // inconsistently); stop and report not converged rather than run away. Returns whether
  // `facets` are the output's (the last round inserted nothing).
  bool refine_to_manifold(RefinementResult& r, std::vector<uint32_t>& facets) {
    const size_t before_manifold = dt_.number_of_vertices();
    bool manifold_done = !criteria_.manifold, facets_current = false;
    // After a round, only edges and vertices of the cells its insertions made can have changed:
    // the next round looks at the restricted facets around those vertices alone (cheese.off
    // took 175 rounds of about ten insertions each, every one sorting all 180k facets' edges:
    // 35 s). The phase ends only after a round over every facet finds nothing to do.
    std::vector<Vh> touched;
    std::vector<const void*> near_vertices;
    bool local = false;
    // At most 200 rounds over every facet; the local ones between them each insert a point at
    // least, and the safety stop above bounds them.
    for (int rounds = 0; criteria_.manifold && r.converged && (local || rounds < 200);) {
      rounds += !local;
      poll();
      if (r.manifold_steps > before_manifold) {
        r.converged = false;
        break;
      }
      std::sort(touched.begin(), touched.end());
      touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
      near_vertices.clear();
      for (const Vh& v : touched)
        near_vertices.push_back(&*v);
      std::sort(near_vertices.begin(), near_vertices.end());
      const std::vector<const void*>* near = local ? &near_vertices : nullptr;
      facets = local ? restricted_facets_around(touched) : restricted_facets();
      std::vector<size_t> chosen;
      FacetIndex index;
      if (local) {
        // Sorted: an edge is bad unless it occurs twice.
        std::vector<Edge> edges;
        edges.reserve(3 * facets.size());
        for (const uint32_t id : facets)
          for (int k = 0; k < 3; ++k)
            edges.push_back(facet_edge(facet(id), k));
        std::sort(edges.begin(), edges.end());
        chosen = bad_edge_facets(facets, edges, near);
        // Every edge manifold: pinched vertices (a link of several cycles) next; per such
        // vertex its facet with the largest ball.
        if (chosen.empty()) chosen = pinched_vertex_facets(facets, near);
      } else {
        index = index_facets(facets);
        chosen = bad_edge_facets(facets, index);
        if (chosen.empty()) chosen = pinched_vertex_facets(facets, index);
      }
      touched.clear();
      touched_ = &touched;
      if (chosen.empty() && local) {
        local = false; // nothing left near the last insertions: a round over every facet
        continue;
      }
      if (chosen.empty()) {
        // A closed 2-manifold: last, protected segments the restricted surface went around
        // (where a crease's two sheets leave the segment's Voronoi face through one Voronoi
        // edge) are split, their halves' faces narrower, and the rounds go on.
        const size_t splits = split_missing_segments(index);
        if (splits == 0) {
          facets_current = manifold_done = true;
          break;
        }
        r.manifold_steps += splits;
        evaluate_created();
        refine_queue(r);
        local = true;
        continue;
      }
      const size_t added = insert_centres(facets, chosen);
      if (!added && !local) {
        facets_current = true;
        break;
      }
      r.manifold_steps += added;
      refine_queue(r);
      local = added > 0;
    }
    touched_ = nullptr;
    // Out of rounds, or every bad facet's centre was a vertex already: not a closed 2-manifold.
    if (!manifold_done) r.converged = false;
    return facets_current;
  }

  // The restricted facets of a round over all of them, by compact vertex numbers (held in the
  // vertices' info() until the output numbers them): each corner's vertex, and the edges as
  // (key, corner) sorted by key (corner 3n + k: facet n's edge from its vertex k to k + 1).
  // Sorting 64-bit keys once replaced a sort of address pairs and a binary search per facet
  // edge, and the pinched vertices' per-vertex link sorts (a third of fandisk's time with
  // features).
  struct FacetIndex {
    std::vector<Vh> vertices;
    std::vector<uint32_t> corner_vertex;
    std::vector<std::pair<uint64_t, uint32_t>> edges;
    static uint64_t key(uint32_t a, uint32_t b) {
      return a < b ? uint64_t(a) << 32 | b : uint64_t(b) << 32 | a;
    }
    uint32_t number(const Vh& v) const {
      const uint32_t id = v->info();
      return id < vertices.size() && vertices[id] == v ? id : UINT32_MAX;
    }
    bool has_edge(const Vh& a, const Vh& b) const {
      const uint32_t x = number(a), y = number(b);
      if (x == UINT32_MAX || y == UINT32_MAX) return false;
      const auto it = std::lower_bound(edges.begin(), edges.end(), std::make_pair(key(x, y), uint32_t(0)));
      return it != edges.end() && it->first == key(x, y);
    }
  };

  FacetIndex index_facets(const std::vector<uint32_t>& facets) const {
    FacetIndex x;
    x.corner_vertex.resize(3 * facets.size());
    for (const uint32_t id : facets) {
      const Dt::Facet f = facet(id);
      for (int k = 1; k <= 3; ++k)
        f.first->vertex((f.second + k) & 3)->info() = UINT32_MAX;
    }
    for (size_t n = 0; n < facets.size(); ++n) {
      const Dt::Facet f = facet(facets[n]);
      for (int k = 0; k < 3; ++k) {
        const Vh v = f.first->vertex((f.second + 1 + k) & 3);
        if (v->info() == UINT32_MAX) {
          v->info() = uint32_t(x.vertices.size());
          x.vertices.push_back(v);
        }
        x.corner_vertex[3 * n + size_t(k)] = v->info();
      }
    }
    x.edges.resize(3 * facets.size());
    for (size_t c = 0; c < x.edges.size(); ++c)
      x.edges[c] = {FacetIndex::key(x.corner_vertex[c], x.corner_vertex[c - c % 3 + (c + 1) % 3]),
                    uint32_t(c)};
    std::sort(x.edges.begin(), x.edges.end());
    return x;
  }

  // bad_edge_facets over every facet, by the index.
  std::vector<size_t> bad_edge_facets(const std::vector<uint32_t>& facets, const FacetIndex& x) const {
    const std::vector<Edge> allowed = boundary_segments();
    std::vector<size_t> chosen;
    for (size_t lo = 0, hi; lo < x.edges.size(); lo = hi) {
      size_t best = x.edges[lo].second / 3;
      for (hi = lo + 1; hi < x.edges.size() && x.edges[hi].first == x.edges[lo].first; ++hi) {
        const size_t n = x.edges[hi].second / 3;
        const double rn = evals_[facets[n]].radius, rb = evals_[facets[best]].radius;
        if (rn > rb || (rn == rb && n < best)) best = n;
      }
      const size_t count = hi - lo;
      if (count == 2) continue;
      if (count == 1 && !allowed.empty()) {
        const uint32_t c = x.edges[lo].second;
        const Edge e = facet_edge(facet(facets[c / 3]), int(c % 3));
        if (std::binary_search(allowed.begin(), allowed.end(), e)) continue;
      }
      chosen.push_back(best);
    }
    return chosen;
  }

  // pinched_vertex_facets over every facet (each edge in two of them, or one on a protected
  // boundary): a vertex's corners joined across the edges at it form its fans.
  std::vector<size_t> pinched_vertex_facets(const std::vector<uint32_t>& facets, const FacetIndex& x) const {
    UnionFind fans(x.corner_vertex.size());
    for (size_t lo = 0, hi; lo < x.edges.size(); lo = hi) {
      for (hi = lo + 1; hi < x.edges.size() && x.edges[hi].first == x.edges[lo].first;)
        ++hi;
      if (hi - lo != 2) continue;
      const uint32_t c1 = x.edges[lo].second, c2 = x.edges[lo + 1].second;
      const uint32_t base1 = c1 - c1 % 3, base2 = c2 - c2 % 3;
      // Each end of the edge: its corner in one facet joined to its corner in the other.
      for (const uint32_t slot : {c1, base1 + (c1 + 1) % 3}) {
        const uint32_t v = x.corner_vertex[slot];
        const uint32_t other = x.corner_vertex[c2] == v ? c2 : base2 + (c2 + 1) % 3;
        fans.unite(slot, other);
      }
    }
    std::vector<uint32_t> count(x.vertices.size(), 0), best(x.vertices.size(), UINT32_MAX);
    for (uint32_t c = 0; c < x.corner_vertex.size(); ++c) {
      const uint32_t v = x.corner_vertex[c];
      count[v] += fans.find(c) == c;
      const uint32_t n = c / 3;
      if (best[v] == UINT32_MAX || evals_[facets[n]].radius > evals_[facets[best[v]]].radius) best[v] = n;
    }
    std::vector<size_t> out;
    for (size_t v = 0; v < x.vertices.size(); ++v)
      if (count[v] >= 2) out.push_back(best[v]);
    return out;
  }

  // Per bad edge, only its facet with the largest ball (as indices into facets): inserting
  // every facet's centre at once crowded points around non-manifold spots and the manifold
  // phase cascaded (armadillo at size 0.0032). On an open surface its protected boundary
  // segments are the edges allowed one facet.
  // With `near` (sorted vertex addresses), only edges with an end among them: `facets` are
  // then those around these vertices, complete for such edges only.
  std::vector<size_t> bad_edge_facets(const std::vector<uint32_t>& facets, const std::vector<Edge>& edges,
                                      const std::vector<const void*>* near) const {
    auto count = [&](const Edge& e) {
      const auto range = std::equal_range(edges.begin(), edges.end(), e);
      return range.second - range.first;
    };
    const std::vector<Edge> allowed = boundary_segments();
    std::vector<std::pair<Edge, size_t>> largest; // bad edge -> facet index
    for (size_t n = 0; n < facets.size(); ++n)
      for (int k = 0; k < 3; ++k) {
        const Edge e = facet_edge(facet(facets[n]), k);
        if (near && !is_near(*near, e.first) && !is_near(*near, e.second)) continue;
        const auto c = count(e);
        if (c != 2 && !(c == 1 && std::binary_search(allowed.begin(), allowed.end(), e)))
          largest.emplace_back(e, n);
      }
    std::sort(largest.begin(), largest.end(), [&](const auto& x, const auto& y) {
      return x.first != y.first ? x.first < y.first
                                : evals_[facets[x.second]].radius > evals_[facets[y.second]].radius;
    });
    std::vector<size_t> chosen;
    for (size_t n = 0; n < largest.size(); ++n)
      if (n == 0 || largest[n].first != largest[n - 1].first) chosen.push_back(largest[n].second);
    return chosen;
  }

  // Inserts the ball centres of the chosen facets, largest ball first, of those still there;
  // returns how many went in.
  size_t insert_centres(const std::vector<uint32_t>& facets, std::vector<size_t> chosen) {
    std::sort(chosen.begin(), chosen.end());
    chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
    std::sort(chosen.begin(), chosen.end(), [&](size_t x, size_t y) {
      const double rx = evals_[facets[x]].radius, ry = evals_[facets[y]].radius;
      return rx != ry ? rx > ry : x < y;
    });
    // Copied before inserting: insertions release evaluations.
    std::vector<std::array<Vh, 3>> triples;
    std::vector<Vec3> centres;
    for (size_t n : chosen) {
      const Dt::Facet f = facet(facets[n]);
      triples.push_back({f.first->vertex((f.second + 1) & 3), f.first->vertex((f.second + 2) & 3),
                         f.first->vertex((f.second + 3) & 3)});
      centres.push_back(evals_[facets[n]].centre);
    }
    size_t added = 0;
    begin_batch();
    for (size_t m = 0; m < chosen.size(); ++m) {
      if ((m & 63) == 63) poll();
      Ch c;
      int i, j, k;
      if (!dt_.is_facet(triples[m][0], triples[m][1], triples[m][2], c, i, j, k)) continue;
      if (insert(centres[m], Dt::Facet(c, 6 - i - j - k)) != Inserted::no) ++added;
    }
    evaluate_created();
    return added;
  }

  // The output: restricted facets, oriented so the normal points to the outer side, and
  // their measures; certified only if every facet meets the bounds (a bad facet whose centre
  // could not go in, a vertex already, is left in the output).
  void write_output(RefinementResult& r, std::vector<uint32_t>& facets, bool facets_current) {
    r.min_angle = 180;
    poll();
    if (!facets_current) facets = restricted_facets();
    poll();
    for (auto v = dt_.finite_vertices_begin(); v != dt_.finite_vertices_end(); ++v)
      v->info() = UINT32_MAX;
    for (size_t n = 0; n < facets.size(); ++n) {
      const uint32_t id = facets[n];
      if ((n & 0x3FFF) == 0x3FFF) poll();
      const FacetEval& e = evals_[id];
      const Dt::Facet f = facet(id);
      uint32_t ids[3];
      for (int k = 0; k < 3; ++k) {
        const Vh v = f.first->vertex((f.second + 1 + k) & 3);
        if (v->info() == UINT32_MAX) {
          v->info() = uint32_t(r.mesh.vertex_count());
          const Vec3 p = v3(v->point());
          r.mesh.positions.insert(r.mesh.positions.end(), p.begin(), p.end());
        }
        ids[k] = v->info();
      }
      r.mesh.triangles.insert(r.mesh.triangles.end(), {ids[0], ids[1], ids[2]});
      r.min_angle = std::min(r.min_angle, e.min_angle);
      r.max_radius = std::max(r.max_radius, e.radius);
      r.max_distance = std::max(r.max_distance, e.distance);
      r.max_size_ratio = std::max(r.max_size_ratio, e.radius / e.size);
      if (badness(e) > 1 + 1e-12) ++r.bad_facets;
    }
    if (r.bad_facets > 0) r.converged = false;
    poll();
    orient_outward(r.mesh, facets);
    r.points = dt_.number_of_vertices();
    r.curve_samples = curve_samples_;
    r.curve_splits = curve_splits_;
  }

  // Makes the winding agree across the manifold edges, then turns each component outward by a
  // vote of up to 15 of its facets: a facet is outward when its normal points the way its dual
  // edge leaves the inside (both ends of the edge may lie on one side of the facet's plane, so
  // not by either end). One inside test per facet would do, but costs a ray cast per facet
  // and can err where the test grazes an edge; a signed volume would turn the inner wall of a
  // hollow solid the wrong way.
  void orient_outward(SurfaceMesh& mesh, const std::vector<uint32_t>& facets) const {
    const std::vector<uint32_t> component = orient_components(mesh);
    uint32_t components = 0;
    for (uint32_t c : component)
      components = std::max(components, c + 1);
    std::vector<std::vector<uint32_t>> members(components);
    for (uint32_t f = 0; f < component.size(); ++f)
      members[component[f]].push_back(f);
    std::vector<uint32_t> voters;
    std::vector<Vec3> starts, directions;
    for (const auto& m : members) {
      const size_t votes = std::min<size_t>(15, m.size());
      for (size_t k = 0; k < votes; ++k) {
        // The dual edge as it was evaluated (from the canonical side, as stored).
        Vec3 a, b;
        if (!dual_segment(facet(facets[m[k * m.size() / votes]]), a, b)) continue;
        voters.push_back(m[k * m.size() / votes]);
        starts.push_back(a);
        directions.push_back(sub(b, a));
      }
    }
    std::vector<uint8_t> inside;
    domain_.inside_all(starts, inside);
    std::vector<int> balance(components, 0);
    for (size_t k = 0; k < voters.size(); ++k) {
      const uint32_t f = voters[k];
      Vec3 outward = inside[k] ? directions[k] : scale(-1, directions[k]);
      const Vec3 a = mesh.vertex(mesh.triangles[3 * f]), b = mesh.vertex(mesh.triangles[3 * f + 1]),
                 c = mesh.vertex(mesh.triangles[3 * f + 2]);
      // An open surface has no inside: its own normal there decides.
      domain_.orientation_normal(scale(1.0 / 3, add(add(a, b), c)), outward);
      balance[component[f]] += dot(cross(sub(b, a), sub(c, a)), outward) < 0 ? -1 : 1;
    }
    for (uint32_t f = 0; f < component.size(); ++f)
      if (balance[component[f]] < 0) std::swap(mesh.triangles[3 * f + 1], mesh.triangles[3 * f + 2]);
  }

  // The segments between consecutive samples of boundary curves, by vertex addresses, sorted.
  std::vector<Edge> boundary_segments() const {
    std::vector<std::pair<const void*, const void*>> out;
    for (uint32_t c = 0; c < samples_.size(); ++c) {
      if (!criteria_.curves[c].boundary || samples_[c].size() < 2) continue;
      auto add_segment = [&](Vh a, Vh b) {
        const void *x = &*a, *y = &*b;
        if (x != y) out.push_back(x < y ? std::make_pair(x, y) : std::make_pair(y, x));
      };
      for (auto it = samples_[c].begin(); std::next(it) != samples_[c].end(); ++it)
        add_segment(it->second, std::next(it)->second);
      if (criteria_.curves[c].closed) add_segment(samples_[c].rbegin()->second, samples_[c].begin()->second);
    }
    std::sort(out.begin(), out.end());
    return out;
  }

  // Splits every protected segment longer than min_split_ that is not an edge of the
  // restricted facets (`edges`: theirs, by vertex addresses, sorted); returns how many. Starts
  // a batch the caller evaluates.
  size_t split_missing_segments(const FacetIndex& index) {
    std::vector<std::tuple<uint32_t, double, double>> missing;
    for (uint32_t c = 0; c < samples_.size(); ++c) {
      const auto& samples = samples_[c];
      if (samples.size() < 2) continue;
      const double L = criteria_.curves[c].length();
      auto check = [&](const std::pair<const double, Vh>& a, const std::pair<const double, Vh>& b,
                       double sb) {
        if (a.second == b.second || index.has_edge(a.second, b.second)) return;
        if (norm(sub(v3(a.second->point()), v3(b.second->point()))) < min_split_) return;
        missing.emplace_back(c, a.first, sb);
      };
      for (auto it = samples.begin(); std::next(it) != samples.end(); ++it)
        check(*it, *std::next(it), std::next(it)->first);
      if (criteria_.curves[c].closed) check(*samples.rbegin(), *samples.begin(), samples.begin()->first + L);
    }
    begin_batch();
    size_t done = 0;
    for (const auto& [c, s0, s1] : missing)
      done += split(c, s0, s1);
    return done;
  }

  // Indices into `facets` (restricted, every edge in two of them) of the facet with the largest
  // ball at each vertex whose facets form more than one cycle around it (a pinched vertex).
  static bool is_near(const std::vector<const void*>& near, const void* v) {
    return std::binary_search(near.begin(), near.end(), v);
  }

  // With `near`, only at those vertices (whose facets are all in `facets`).
  std::vector<size_t> pinched_vertex_facets(const std::vector<uint32_t>& facets,
                                            const std::vector<const void*>* near) const {
    std::vector<std::pair<const void*, uint32_t>> incident; // vertex, facet index
    incident.reserve(3 * facets.size());
    for (size_t n = 0; n < facets.size(); ++n) {
      const Dt::Facet f = facet(facets[n]);
      for (int k = 1; k <= 3; ++k)
        incident.emplace_back(&*f.first->vertex((f.second + k) & 3), uint32_t(n));
    }
    std::sort(incident.begin(), incident.end());
    std::vector<size_t> out;
    std::vector<uint32_t> parent;
    std::vector<std::pair<const void*, uint32_t>> link; // other vertex, position in the group
    for (size_t lo = 0, hi; lo < incident.size(); lo = hi) {
      hi = lo;
      while (hi < incident.size() && incident[hi].first == incident[lo].first)
        ++hi;
      if (near && !is_near(*near, incident[lo].first)) continue;
      const size_t m = hi - lo;
      parent.resize(m);
      for (size_t j = 0; j < m; ++j)
        parent[j] = uint32_t(j);
      auto find = [&](uint32_t x) {
        while (parent[x] != x)
          x = parent[x] = parent[parent[x]];
        return x;
      };
      link.clear();
      for (size_t j = 0; j < m; ++j) {
        const Dt::Facet f = facet(facets[incident[lo + j].second]);
        for (int k = 1; k <= 3; ++k) {
          const void* v = &*f.first->vertex((f.second + k) & 3);
          if (v != incident[lo].first) link.emplace_back(v, uint32_t(j));
        }
      }
      std::sort(link.begin(), link.end());
      size_t cycles = m;
      for (size_t j = 1; j < link.size(); ++j)
        if (link[j].first == link[j - 1].first) {
          const uint32_t x = find(link[j].second), y = find(link[j - 1].second);
          if (x != y) parent[x] = y, --cycles;
        }
      if (cycles < 2) continue;
      size_t best = incident[lo].second;
      for (size_t j = lo; j < hi; ++j)
        if (evals_[facets[incident[j].second]].radius > evals_[facets[best]].radius)
          best = incident[j].second;
      out.push_back(best);
    }
    return out;
  }

  // The evaluations of every restricted facet: the slots of the cells on their canonical sides.
  std::vector<uint32_t> restricted_facets() const {
    std::vector<uint32_t> out;
    for (auto c = dt_.finite_cells_begin(); c != dt_.finite_cells_end(); ++c)
      for (int i = 0; i < 4; ++i)
        if (c->facet_eval[i] != kNoFacetEval) out.push_back(c->facet_eval[i]);
    return out;
  }

  // The restricted facets with a vertex among `vertices`, each once.
  std::vector<uint32_t> restricted_facets_around(const std::vector<Vh>& vertices) const {
    std::vector<uint32_t> out;
    std::vector<Ch> cells;
    for (const Vh& v : vertices) {
      cells.clear();
      dt_.finite_incident_cells(v, std::back_inserter(cells));
      for (const Ch& c : cells)
        for (int i = 0; i < 4; ++i)
          if (c->vertex(i) != v && c->facet_eval[i] != kNoFacetEval) out.push_back(c->facet_eval[i]);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  Dt::Facet facet(uint32_t eval) const { return Dt::Facet(evals_[eval].cell, evals_[eval].index); }

private:
  const SurfaceDomain& domain_;
  const RefinementCriteria& criteria_;
  RefinementArena arena_; // before dt_: its cells live in the arena, which must outlive them
  Dt dt_;
  std::priority_queue<Entry> queue_;
  std::vector<FacetEval> evals_;     // referenced by the cells' facet_eval slots
  std::vector<uint32_t> generation_; // per entry of evals_, bumped when it is released
  std::vector<uint32_t> free_;       // released entries of evals_
  std::vector<uint32_t> at_;
  std::vector<FacetEval> shapes_;
  uint32_t stamp_ = 1; // the batch's mark (odd; +1 marks its live cells)
  std::vector<Ch> created_, cells_, conflicts_;
  std::vector<Dt::Facet> boundary_, facets_, canon_;
  std::vector<std::pair<Ch, int>> outside_;
  std::vector<Vh>* touched_ = nullptr; // in the manifold phase: vertices of the new cells
  std::vector<Vec3> ends_, hits_;
  std::vector<uint8_t> flags_, crosses_;
  std::vector<Ch> end_cells_, side_cells_;
  std::vector<uint8_t> clipped_;
  std::vector<Vec3> side_points_, reversed_, reversed_hits_;
  std::vector<uint8_t> sides_, reversed_crosses_;
  std::vector<uint32_t> reversed_at_, bisected_at_;
  // Protected curves: per curve its samples by arc length; per sample vertex its curves.
  std::vector<std::map<double, Vh>> samples_;
  std::unordered_map<const void*, std::vector<std::pair<uint32_t, double>>> on_curve_;
  double min_split_ = 0;
  size_t curve_samples_ = 0, curve_splits_ = 0;
  const ProgressFn* progress_ = nullptr;
  size_t since_report_ = 0;
  double reported_ = 0;
  std::vector<Vec3> bisected_;
};

} // namespace

RefinementResult refine_restricted_delaunay(const SurfaceDomain& domain, const RefinementCriteria& criteria,
                                            const ProgressFn& progress) {
  // Progress only goes forward: a rerun reports from where the first run stopped.
  double last = 0;
  const ProgressFn forward = [&](double f) {
    last = std::max(last, f);
    if (progress) progress(last);
  };
  RefinementResult r = Refiner(domain, criteria).run(progress ? forward : ProgressFn());
  // Not converged below the point limit: the manifold phase gave up. Where that came from an
  // input aligned with the axes, the turned frame converges; it is not the first choice
  // because there flat faces' samples are nearly (not exactly) coplanar, and CGAL's filtered
  // predicates fall back to exact arithmetic on them (a cube took 0.35 s aligned, 0.66 s
  // turned).
  if (r.converged || r.flat || r.points >= criteria.max_points) return r;
  const RotatedDomain turned(domain);
  RefinementCriteria c = criteria;
  for (FeatureCurve& curve : c.curves)
    for (Vec3& x : curve.points)
      x = RotatedDomain::to_frame(x);
  RefinementResult t = Refiner(turned, c).run(progress ? forward : ProgressFn());
  for (size_t i = 0; i < t.mesh.vertex_count(); ++i) {
    const Vec3 x = RotatedDomain::from_frame(t.mesh.vertex(i));
    std::copy(x.begin(), x.end(), t.mesh.positions.begin() + std::ptrdiff_t(3 * i));
  }
  t.turned = true;
  return t;
}

} // namespace delone
