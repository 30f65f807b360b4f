// The mutable connectivity of a triangle mesh: each vertex's fan of triangles, kept up to date
// through the local operations remeshing makes (edge flip, edge split, edge collapse), each
// with its validity check, and a journal that takes a tried operation back exactly. The
// static counterpart, for whole-mesh passes, is EdgeTable (edge_table.hpp).
//
// The collapse check is the link condition of Dey, Edelsbrunner, Guha and Nekhayev
// ("Topology preserving edge contraction", 1999): the ends of edge ab may merge when the
// vertices adjacent to both are exactly the apexes of ab's triangles.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace delone {

class TriangleFans {
public:
  static constexpr uint32_t kNone = 0xffffffffu;

  // `triangles` (3 per triangle) is edited in place; it must outlive the fans.
  TriangleFans(std::vector<uint32_t>& triangles, size_t vertex_count);

  size_t vertex_count() const { return fans_.size(); }
  size_t triangle_count() const { return alive_.size(); } // removed ones included
  bool alive(uint32_t t) const { return alive_[t] != 0; }
  std::array<uint32_t, 3> corners(uint32_t t) const {
    return {triangles_[3 * t], triangles_[3 * t + 1], triangles_[3 * t + 2]};
  }
  const std::vector<uint32_t>& fan(uint32_t v) const { return fans_[v]; }
  // The first triangle of a's fan other than `t` that has the edge {a, b}; kNone if none.
  uint32_t across(uint32_t t, uint32_t a, uint32_t b) const;
  bool has_edge(uint32_t a, uint32_t b) const { return across(kNone, a, b) != kNone; }
  size_t edge_uses(uint32_t a, uint32_t b) const; // triangles with the edge {a, b}
  std::vector<uint32_t> ring(uint32_t v) const;   // v's neighbours, increasing

  // The two triangles of an edge: t = (a, b, c) up to rotation, the edge a -> b from its corner
  // j, and u = (b, a, d) across it.
  struct Diamond {
    uint32_t t = kNone, u = kNone, a = kNone, b = kNone, c = kNone, d = kNone;
  };
  // Empty when the edge is not shared by exactly two triangles running it opposite ways.
  std::optional<Diamond> diamond(uint32_t t, int j) const;
  // The same for the edge {a, b}, t the triangle that runs it from a to b.
  std::optional<Diamond> diamond_of_edge(uint32_t a, uint32_t b) const;
  // A flip must not make an edge that is there already (nor a triangle with a repeated vertex).
  bool can_flip(const Diamond& q) const { return q.c != q.d && !has_edge(q.c, q.d); }
  // (a, b, c), (b, a, d) -> (a, d, c), (d, b, c): the edge ab becomes cd.
  void flip(const Diamond& q);
  // A new vertex m on the edge ab: t = (a, m, c), u = (b, m, d), and (m, b, c), (m, a, d)
  // appended. Returns m.
  uint32_t split(const Diamond& q);

  // Merging `gone` into `keep`: the edge's triangles (removed), their apexes, and the
  // triangles that stay around the merged vertex (keep's fan, then gone's, without the shared).
  struct Collapse {
    uint32_t keep = kNone, gone = kNone;
    std::vector<uint32_t> shared, apexes, merged;
    std::vector<uint32_t> region; // the neighbours of keep and gone (both included), increasing
  };
  // Empty unless the link condition holds, the edge has one (boundary) or two triangles, and
  // the merged fan has at least three triangles.
  std::optional<Collapse> collapse_candidate(uint32_t keep, uint32_t gone) const;
  void collapse(const Collapse& q);

  // Operations between begin() and commit() can be taken back with undo(), exactly: the
  // triangles' corners and the fans as they were. undo() without a begin() does nothing.
  void begin();
  void commit();
  void undo();

private:
  void save_triangle(uint32_t t);
  void save_fan(uint32_t v);
  void set(uint32_t t, uint32_t x, uint32_t y, uint32_t z);
  void unfan(uint32_t v, uint32_t t);

  std::vector<uint32_t>& triangles_;
  std::vector<std::vector<uint32_t>> fans_;
  std::vector<uint8_t> alive_;
  // The journal: what was there before the first change since begin().
  bool recording_ = false;
  size_t saved_vertices_ = 0, saved_triangles_ = 0;
  std::vector<std::pair<uint32_t, std::array<uint32_t, 3>>> old_triangles_;
  std::vector<std::pair<uint32_t, uint8_t>> old_alive_;
  std::vector<std::pair<uint32_t, std::vector<uint32_t>>> old_fans_;
};

} // namespace delone
