#include <delone_common/region_colours.hpp>

#include <cmath>

namespace delone {

std::array<unsigned char, 3> region_colour(uint32_t region) {
  const double golden = 0.6180339887498949;
  const double h = std::fmod(0.11 + golden * double(region), 1.0) * 6.0;
  const double s = (region % 3 == 0) ? 0.65 : (region % 3 == 1 ? 0.5 : 0.8);
  const double v = (region % 2 == 0) ? 0.95 : 0.8;
  const int sector = int(h) % 6;
  const double f = h - std::floor(h);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (sector) {
  case 1:
    r = q, g = v, b = p;
    break;
  case 2:
    r = p, g = v, b = t;
    break;
  case 3:
    r = p, g = q, b = v;
    break;
  case 4:
    r = t, g = p, b = v;
    break;
  case 5:
    r = v, g = p, b = q;
    break;
  default:
    break;
  }
  auto byte = [](double x) { return static_cast<unsigned char>(std::lround(255.0 * x)); };
  return {byte(r), byte(g), byte(b)};
}

} // namespace delone
