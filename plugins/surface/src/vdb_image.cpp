// 3D images from OpenVDB files (the format of Blender's volumes), sampled trilinearly.
#include "image_sources.hpp"

// OpenVDB's headers need default visibility: with -fvisibility=hidden, initialize() crashes
// registering its grid types (measured with Debian's OpenVDB 10).
#pragma GCC visibility push(default)
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#pragma GCC visibility pop

#include <mutex>

namespace delone::surface {

VdbImage read_vdb(const std::string& path, const std::string& name) {
  static std::once_flag init;
  std::call_once(init, [] { openvdb::initialize(); });
  auto fail = [&](const std::string& why) -> PluginError {
    return PluginError(DELONE_ERROR_BAD_INPUT, "cannot read the 3D image '" + path + "': " + why);
  };
  openvdb::FloatGrid::Ptr grid;
  try {
    openvdb::io::File file(path);
    file.open(false); // no delayed loading: the file may change after we return
    openvdb::GridBase::Ptr base;
    if (!name.empty()) {
      if (!file.hasGrid(name)) throw fail("it has no grid named '" + name + "'");
      base = file.readGrid(name);
      grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
      if (!grid) throw fail("grid '" + name + "' holds " + base->valueType() + ", not float values");
    } else {
      for (auto it = file.beginName(); it != file.endName() && !grid; ++it) {
        base = file.readGrid(it.gridName());
        grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
      }
      if (!grid) throw fail("it holds no float grid");
    }
    file.close();
  } catch (const openvdb::Exception& e) {
    throw fail(e.what());
  }
  const openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
  if (box.empty()) throw fail("grid '" + grid->getName() + "' has no active voxels");
  VdbImage image;
  image.grid = grid->getName();
  image.level_set = grid->getGridClass() == openvdb::GRID_LEVEL_SET;
  // A ball around the active voxels' world corners, one voxel wider (the sampler reads the
  // background beyond them, so the surface of a level set or a fog volume lies inside).
  const openvdb::Vec3d lo = box.min().asVec3d() - 1.0, hi = box.max().asVec3d() + 1.0;
  openvdb::Vec3d c = grid->transform().indexToWorld(0.5 * (lo + hi));
  image.centre = {c.x(), c.y(), c.z()};
  for (int corner = 0; corner < 8; ++corner) {
    const openvdb::Vec3d q(corner & 1 ? hi.x() : lo.x(), corner & 2 ? hi.y() : lo.y(),
                           corner & 4 ? hi.z() : lo.z());
    image.radius = std::max(image.radius, (grid->transform().indexToWorld(q) - c).length());
  }
  // One accessor (a cache of the last leaf) shared by the copies: evaluation is sequential.
  struct Sampler {
    explicit Sampler(openvdb::FloatGrid::ConstPtr g)
        : grid(std::move(g)), accessor(grid->getConstAccessor()), sampler(accessor, grid->transform()) {}
    openvdb::FloatGrid::ConstPtr grid;
    openvdb::FloatGrid::ConstAccessor accessor;
    openvdb::tools::GridSampler<openvdb::FloatGrid::ConstAccessor, openvdb::tools::BoxSampler> sampler;
  };
  auto s = std::make_shared<Sampler>(grid);
  image.value = [s](const Vec3& p) { return double(s->sampler.wsSample(openvdb::Vec3d(p[0], p[1], p[2]))); };
  return image;
}

} // namespace delone::surface
