// Polygons of the text formats (OFF, OBJ, PLY) as triangles.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace delone {

// Appends triangles covering `polygon` (corner indices into `positions`, xyz per vertex) and
// returns how many (polygon.size() - 2; 0 below three corners). A convex polygon, one of more
// than 256 corners, or one whose corners are not all in `positions` yet, is fanned from its
// first corner; a non-convex one is cut into ears in its own plane, so no triangle lies
// outside it (a fan of CGAL's corner_poly.off's L-shaped hexagons overlaps itself).
size_t append_polygon(std::vector<uint32_t>& triangles, const std::vector<uint32_t>& polygon,
                      const std::vector<double>& positions);

} // namespace delone
