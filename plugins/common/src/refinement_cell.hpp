// The Delaunay cell the surface refinement works on: CGAL's Delaunay cell plus what the
// refinement keeps per cell, so that nothing is looked up in a hash map on the hot path.
#pragma once

#include "refinement_arena.hpp"

#include <CGAL/Delaunay_triangulation_cell_base_3.h>

#include <array>
#include <cstdint>

namespace delone {

inline constexpr uint32_t kNoFacetEval = UINT32_MAX;
inline constexpr int8_t kSideUnknown = -1, kSidePending = -2;

template <typename Gt, typename Cb = CGAL::Delaunay_triangulation_cell_base_3<Gt>>
class RefinementCell : public Cb {
  using Point = typename Gt::Point_3;

public:
  using Vertex_handle = typename Cb::Vertex_handle;
  using Cell_handle = typename Cb::Cell_handle;
  using Geom_traits = Gt;

  template <typename Tds2> struct Rebind_TDS {
    using Cb2 = typename Cb::template Rebind_TDS<Tds2>::Other;
    using Other = RefinementCell<Gt, Cb2>;
  };

  using Cb::Cb;

  // The circumcentre, computed once: every facet evaluation needs its two cells' (the ends of
  // its dual edge), and a cell is asked from each of its four facets. Stored in the cell, not
  // on the heap as CGAL's cell base with circumcenter does (an allocation per cell).
  const Point& circumcenter(const Gt& gt = Gt()) const {
    if (!has_circumcenter_) {
      circumcenter_ = Cb::circumcenter(gt);
      has_circumcenter_ = true;
    }
    return circumcenter_;
  }
  void set_vertex(int i, Vertex_handle v) {
    has_circumcenter_ = false;
    side = kSideUnknown;
    Cb::set_vertex(i, v);
  }
  void set_vertices() {
    has_circumcenter_ = false;
    side = kSideUnknown;
    Cb::set_vertices();
  }
  void set_vertices(Vertex_handle v0, Vertex_handle v1, Vertex_handle v2, Vertex_handle v3) {
    has_circumcenter_ = false;
    side = kSideUnknown;
    Cb::set_vertices(v0, v1, v2, v3);
  }

  // Per facet (by the index of the opposite vertex): the refiner's current evaluation of it
  // when it is restricted and this cell is its canonical side, else kNoFacetEval. The refiner
  // clears it whenever either cell of the facet changes, so a stored evaluation is current.
  std::array<uint32_t, 4> facet_eval{kNoFacetEval, kNoFacetEval, kNoFacetEval, kNoFacetEval};
  // Marks cells created in the current batch of insertions.
  uint32_t mark = 0;
  // For two-sided domains: whether the circumcentre is inside (1), outside (0), not asked yet
  // (kSideUnknown), asked in the current batch (kSidePending). Asked only for cells with a
  // facet whose dual edge meets the surface.
  int8_t side = kSideUnknown;

private:
  mutable Point circumcenter_;
  mutable bool has_circumcenter_ = false;
};

} // namespace delone
