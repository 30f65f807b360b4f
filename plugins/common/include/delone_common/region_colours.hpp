// Distinct display colours for region ids (Voronoi cells, connected parts): hues spaced by the
// golden angle, so neighbouring ids never look alike, with saturation and value varied in a short
// cycle to separate ids whose hues come round close again.
#pragma once

#include <array>
#include <cstdint>

namespace delone {

std::array<unsigned char, 3> region_colour(uint32_t region);

} // namespace delone
