// 3D images from NRRD files (teem's nrrd library): the dense grid and its placement.
#include "image_sources.hpp"

#include <teem/nrrd.h>

#include <cmath>
#include <cstdlib>

namespace delone::surface {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw PluginError(DELONE_ERROR_BAD_INPUT, "cannot read the 3D image '" + path + "': " + why);
}

// teem stacks one line per call level, outermost first ("[nrrd] nrrdLoad: trouble reading"):
// the innermost line says what is wrong; keep it without its "[nrrd] function:" prefix.
std::string teem_error() {
  char* err = biffGetDone(NRRD);
  std::string s = err ? err : "";
  std::free(err);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' '))
    s.pop_back();
  std::string line = s.substr(s.rfind('\n') == std::string::npos ? 0 : s.rfind('\n') + 1);
  if (line.rfind("[nrrd] ", 0) == 0) {
    const size_t colon = line.find(": ");
    line = colon == std::string::npos ? line.substr(7) : line.substr(colon + 2);
  }
  return line.empty() ? "unreadable NRRD" : line;
}

} // namespace

DenseImage read_nrrd(const std::string& path) {
  Nrrd* raw = nrrdNew();
  Nrrd* converted = nrrdNew();
  struct Free {
    Nrrd* a;
    Nrrd* b;
    ~Free() { nrrdNuke(a), nrrdNuke(b); }
  } guard{raw, converted};
  if (nrrdLoad(raw, path.c_str(), nullptr)) fail(path, teem_error());
  if (raw->dim != 3) fail(path, "it has " + std::to_string(raw->dim) + " dimensions, not 3");
  if (nrrdConvert(converted, raw, nrrdTypeFloat)) fail(path, teem_error());
  DenseImage image;
  for (int a = 0; a < 3; ++a) {
    image.size[a] = raw->axis[a].size;
    if (image.size[a] < 2) fail(path, "axis " + std::to_string(a) + " has fewer than 2 samples");
  }
  if (raw->spaceDim == 3) {
    for (int a = 0; a < 3; ++a) {
      image.origin[a] = std::isfinite(raw->spaceOrigin[a]) ? raw->spaceOrigin[a] : 0;
      for (int c = 0; c < 3; ++c)
        image.axes[a][c] = raw->axis[a].spaceDirection[c];
    }
  } else if (raw->spaceDim == 0) {
    for (int a = 0; a < 3; ++a) {
      const double s = raw->axis[a].spacing;
      image.axes[a] = {0, 0, 0};
      image.axes[a][a] = std::isfinite(s) && s != 0 ? s : 1;
      image.origin[a] = std::isfinite(raw->axis[a].min) ? raw->axis[a].min : 0;
    }
  } else {
    fail(path, "its space has " + std::to_string(raw->spaceDim) + " dimensions, not 3");
  }
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(norm(image.axes[a])) || norm(image.axes[a]) == 0)
      fail(path, "axis " + std::to_string(a) + " has no usable spacing or space direction");
  const size_t n = image.size[0] * image.size[1] * image.size[2];
  const float* v = static_cast<const float*>(converted->data);
  image.values.assign(v, v + n);
  for (float x : image.values)
    if (!std::isfinite(x)) fail(path, "it holds non-finite values");
  return image;
}

} // namespace delone::surface
