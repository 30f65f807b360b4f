// A 3D image and an iso value as an implicit surface: trilinear interpolation of the grid
// (paper 000, section 7.5.3 and Figure 7.9), read from NRRD or OpenVDB.
#include "image_sources.hpp"

#include <cmath>

namespace delone::surface {

std::function<double(const Vec3&)> trilinear(std::shared_ptr<const DenseImage> image, Vec3& centre,
                                             double& radius) {
  // world = origin + A index, A's columns the axes: index = A^-1 (world - origin).
  const Vec3 &a = image->axes[0], &b = image->axes[1], &c = image->axes[2];
  const Vec3 bc = cross(b, c), ca = cross(c, a), ab = cross(a, b);
  const double det = dot(a, bc);
  if (!(std::abs(det) > 0))
    throw PluginError(DELONE_ERROR_BAD_INPUT, "the 3D image's axes are degenerate (collinear or coplanar)");
  const Vec3 rows[3] = {scale(1 / det, bc), scale(1 / det, ca), scale(1 / det, ab)};
  Vec3 far = image->origin;
  for (int k = 0; k < 3; ++k)
    far = add(far, scale(double(image->size[k] - 1), image->axes[k]));
  centre = scale(0.5, add(image->origin, far));
  radius = 0.5 * norm(sub(far, image->origin)) * 1.01;
  // A non-orthogonal grid's corners need not be the diagonal's ends: take the farthest.
  for (int corner = 0; corner < 8; ++corner) {
    Vec3 p = image->origin;
    for (int k = 0; k < 3; ++k)
      if (corner >> k & 1) p = add(p, scale(double(image->size[k] - 1), image->axes[k]));
    radius = std::max(radius, norm(sub(p, centre)) * 1.01);
  }
  return [image, rows](const Vec3& p) {
    const Vec3 q = sub(p, image->origin);
    double u[3];
    size_t i[3];
    for (int k = 0; k < 3; ++k) {
      const double x = dot(rows[k], q);
      const double top = double(image->size[k] - 1);
      if (!(x >= 0 && x <= top)) return std::nan("");
      i[k] = std::min(size_t(x), image->size[k] - 2);
      u[k] = x - double(i[k]);
    }
    const size_t sx = 1, sy = image->size[0], sz = image->size[0] * image->size[1];
    const float* v = image->values.data() + i[0] * sx + i[1] * sy + i[2] * sz;
    auto lerp = [](double a, double b, double t) { return a + t * (b - a); };
    const double c00 = lerp(v[0], v[sx], u[0]), c10 = lerp(v[sy], v[sy + sx], u[0]);
    const double c01 = lerp(v[sz], v[sz + sx], u[0]), c11 = lerp(v[sz + sy], v[sz + sy + sx], u[0]);
    return lerp(lerp(c00, c10, u[1]), lerp(c01, c11, u[1]), u[2]);
  };
}

ImplicitFunction image_implicit(const ImageOptions& o) {
  if (o.path.empty())
    throw PluginError(
        DELONE_ERROR_INVALID_ARGUMENT,
        "surface.mesh with domain 'image' needs the parameter 'image' (a .nrrd, .nhdr or .vdb file)");
  auto ends_with = [&](const char* ext) {
    const std::string e = ext;
    return o.path.size() >= e.size() && o.path.compare(o.path.size() - e.size(), e.size(), e) == 0;
  };
  ImplicitFunction f;
  std::function<double(const Vec3&)> value;
  bool level_set = false;
  if (ends_with(".vdb")) {
    VdbImage vdb = read_vdb(o.path, o.grid);
    value = std::move(vdb.value);
    level_set = vdb.level_set;
    f.centre = vdb.centre;
    f.radius = vdb.radius;
    f.what = "OpenVDB grid '" + vdb.grid + "' of " + o.path;
  } else if (ends_with(".nrrd") || ends_with(".nhdr")) {
    auto image = std::make_shared<const DenseImage>(read_nrrd(o.path));
    value = trilinear(image, f.centre, f.radius);
    f.what = "NRRD image " + o.path;
  } else {
    throw PluginError(DELONE_ERROR_INVALID_ARGUMENT, "parameter 'image' of 'surface.mesh': '" + o.path +
                                                         "' is not a .nrrd, .nhdr or .vdb file");
  }
  const bool below = o.inside == "below" || (o.inside == "auto" && level_set);
  const double iso = o.iso;
  // f < 0 inside; NaN (outside the grid) stays NaN, which the oracle counts as outside.
  f.f = below ? std::function<double(const Vec3&)>([value, iso](const Vec3& p) { return value(p) - iso; })
              : std::function<double(const Vec3&)>([value, iso](const Vec3& p) { return iso - value(p); });
  return f;
}

} // namespace delone::surface
