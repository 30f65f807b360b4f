#include <delone_common/limit_surface.hpp>

#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>

#include <delone_common/point_neighbors.hpp>

#include <algorithm>
#include <memory>
#include <numeric>
#include <stdexcept>

namespace delone {
namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

// A point as OpenSubdiv's primvar interpolation wants it.
struct Point {
  double p[3];
  void Clear() { p[0] = p[1] = p[2] = 0; }
  void AddWithWeight(const Point& s, double w) { p[0] += w * s.p[0], p[1] += w * s.p[1], p[2] += w * s.p[2]; }
};

// The cage's adaptive refinement and the patch table over it (Gregory end caps).
struct Patches {
  std::unique_ptr<Far::TopologyRefiner> refiner;
  std::unique_ptr<Far::PatchTable> table;
};

Patches build_patches(const SurfaceMesh& cage, SubdivisionScheme scheme) {
  const int nf = int(cage.triangle_count());
  std::vector<int> per_face(size_t(nf), 3);
  std::vector<int> indices(cage.triangles.begin(), cage.triangles.end());
  Far::TopologyDescriptor desc;
  desc.numVertices = int(cage.vertex_count());
  desc.numFaces = nf;
  desc.numVertsPerFace = per_face.data();
  desc.vertIndicesPerFace = indices.data();
  Sdc::Options sdc;
  sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  const Sdc::SchemeType type = scheme == SubdivisionScheme::Loop ? Sdc::SCHEME_LOOP : Sdc::SCHEME_CATMARK;
  Patches p;
  p.refiner.reset(Factory::Create(desc, Factory::Options(type, sdc)));
  if (!p.refiner) throw std::invalid_argument("OpenSubdiv cannot build a topology from the cage");
  const int isolation = 6;
  Far::PatchTableFactory::Options po(isolation);
  po.SetPatchPrecision<double>();
  po.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
  p.refiner->RefineAdaptive(po.GetRefineAdaptiveOptions());
  p.table.reset(Far::PatchTableFactory::Create(*p.refiner, po));
  return p;
}

// Control points of every level, then the patches' local points.
std::vector<Point> control_points(const SurfaceMesh& cage, const Patches& p) {
  const int total = p.refiner->GetNumVerticesTotal(), local = p.table->GetNumLocalPoints();
  std::vector<Point> cv(size_t(total + local));
  for (size_t i = 0; i < cage.vertex_count(); ++i)
    for (int c = 0; c < 3; ++c)
      cv[i].p[c] = cage.positions[3 * i + size_t(c)];
  Far::PrimvarRefinerReal<double> primvar(*p.refiner);
  Point* src = cv.data();
  for (int level = 1; level <= p.refiner->GetMaxLevel(); ++level) {
    Point* dst = src + p.refiner->GetLevel(level - 1).GetNumVertices();
    primvar.Interpolate(level, src, dst);
    src = dst;
  }
  // ComputeLocalPointValues() reads the float stencils only; these are double.
  if (local > 0) p.table->GetLocalPointStencilTable<double>()->UpdateValues(cv.data(), cv.data() + total);
  return cv;
}

// The samples of all ptex faces before welding: positions, curvature frames, triangles.
struct RawSamples {
  std::vector<double> positions;
  std::vector<CurvatureFrame> frames;
  std::vector<uint32_t> triangles;
};

// The limit point and its curvature at (u, v) of a ptex face, into `raw`; -1 where no patch
// covers it, else its sample index.
int sample_at(const Patches& p, const Far::PatchMap& map, const std::vector<Point>& cv, int face, double u,
              double v, bool triangles, RawSamples& raw) {
  const Far::PatchTable::PatchHandle* h = map.FindPatch(face, u, v);
  if (!h) return -1;
  double w[6][20];
  p.table->EvaluateBasis(*h, u, v, w[0], w[1], w[2], w[3], w[4], w[5]);
  const Far::ConstIndexArray idx = p.table->GetPatchVertices(*h);
  Vec3 d[6] = {};
  for (int k = 0; k < idx.size(); ++k)
    for (int q = 0; q < 6; ++q)
      for (int c = 0; c < 3; ++c)
        d[q][size_t(c)] += w[q][k] * cv[size_t(idx[k])].p[c];
  // On a rotated sub-triangle (Loop) OpenSubdiv negates the derivative weights to undo the
  // rotation; right for the first derivatives, but the second ones must keep their sign (they
  // are quadratic in the parameters).
  if (triangles && p.table->GetPatchParam(*h).IsTriangleRotated())
    for (int q = 3; q < 6; ++q)
      d[q] = scale(-1, d[q]);
  const int id = int(raw.positions.size() / 3);
  raw.positions.insert(raw.positions.end(), d[0].begin(), d[0].end());
  raw.frames.push_back(parametric_curvature(d[1], d[2], d[3], d[4], d[5]));
  return id;
}

// A (grid + 1)^2 lattice of samples on one ptex face (its lower triangle for Loop), and its
// triangles.
void sample_face(const Patches& p, const Far::PatchMap& map, const std::vector<Point>& cv, int face, int grid,
                 bool triangles, RawSamples& raw) {
  std::vector<int> id((size_t(grid) + 1) * (size_t(grid) + 1), -1);
  for (int j = 0; j <= grid; ++j)
    for (int i = 0; i <= grid; ++i) {
      if (triangles && i + j > grid) continue;
      // Just inside the domain: on its closing edges the patch lookup can pick a patch that
      // does not cover the point (then the basis extrapolates wildly).
      const double inset = 1e-9;
      double u = std::clamp(double(i) / grid, inset, 1 - inset),
             v = std::clamp(double(j) / grid, inset, 1 - inset);
      if (triangles && u + v > 1 - inset) {
        const double excess = (u + v - (1 - inset)) / 2;
        u -= excess, v -= excess;
      }
      id[size_t(j) * size_t(grid + 1) + size_t(i)] = sample_at(p, map, cv, face, u, v, triangles, raw);
    }
  auto at = [&](int i, int j) { return id[size_t(j) * size_t(grid + 1) + size_t(i)]; };
  auto point = [&](int a) {
    return Vec3{raw.positions[3 * size_t(a)], raw.positions[3 * size_t(a) + 1],
                raw.positions[3 * size_t(a) + 2]};
  };
  auto emit = [&](int a, int b, int c) {
    if (a < 0 || b < 0 || c < 0) return;
    // Wound so the geometric normal agrees with the limit normal (Ps x Pt) at its samples.
    const Vec3 n =
        add(add(raw.frames[size_t(a)].normal, raw.frames[size_t(b)].normal), raw.frames[size_t(c)].normal);
    if (dot(cross(sub(point(b), point(a)), sub(point(c), point(a))), n) < 0) std::swap(b, c);
    raw.triangles.insert(raw.triangles.end(), {uint32_t(a), uint32_t(b), uint32_t(c)});
  };
  for (int j = 0; j < grid; ++j)
    for (int i = 0; i < grid; ++i) {
      if (triangles) {
        if (i + j < grid) emit(at(i, j), at(i + 1, j), at(i, j + 1));
        if (i + j + 1 < grid) emit(at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
      } else {
        emit(at(i, j), at(i + 1, j), at(i + 1, j + 1));
        emit(at(i, j), at(i + 1, j + 1), at(i, j + 1));
      }
    }
}

// Weld the samples shared by neighbouring ptex faces (their edges evaluate to the same limit
// points up to rounding; where patches of different kinds meet, up to their tolerance): union
// points closer than 1e-7 of the bounding box, far below the grid's spacing.
void weld(const RawSamples& raw, LimitSampling& out) {
  SurfaceMesh tmp;
  tmp.positions = raw.positions;
  const double tol = 1e-7 * std::max(tmp.diagonal(), 1e-300);
  const size_t n = raw.positions.size() / 3;
  std::vector<uint32_t> rep(n);
  std::iota(rep.begin(), rep.end(), 0u);
  const PointIndex index(raw.positions);
  uint32_t nb[32]; // up to twice the largest valence of ptex corners meeting at a point
  double d2[32];
  for (size_t i = 0; i < n; ++i) {
    const size_t k = index.knn(&raw.positions[3 * i], 32, nb, d2);
    for (size_t j = 0; j < k; ++j)
      if (d2[j] <= tol * tol) rep[i] = std::min(rep[i], nb[j]);
  }
  for (size_t i = 0; i < n; ++i) // chains to the smallest representative
    while (rep[rep[i]] != rep[i])
      rep[i] = rep[rep[i]];
  std::vector<uint32_t> remap(n, 0xffffffffu);
  for (size_t i = 0; i < n; ++i) {
    if (rep[i] != i) continue;
    remap[i] = uint32_t(out.mesh.vertex_count());
    out.mesh.positions.insert(out.mesh.positions.end(), raw.positions.begin() + ptrdiff_t(3 * i),
                              raw.positions.begin() + ptrdiff_t(3 * i + 3));
    out.frames.push_back(raw.frames[i]);
  }
  const std::vector<uint32_t>& tris = raw.triangles;
  for (size_t t = 0; t < tris.size(); t += 3) {
    const uint32_t a = remap[rep[tris[t]]], b = remap[rep[tris[t + 1]]], c = remap[rep[tris[t + 2]]];
    if (a == b || b == c || a == c) continue;
    out.mesh.triangles.insert(out.mesh.triangles.end(), {a, b, c});
  }
}

} // namespace

LimitSampling sample_limit_surface(const SurfaceMesh& cage, SubdivisionScheme scheme, int grid) {
  const Patches patches = build_patches(cage, scheme);
  const std::vector<Point> cv = control_points(cage, patches);
  LimitSampling out;
  out.ptex_faces = size_t(patches.table->GetNumPtexFaces());
  out.grid = grid;
  const Far::PatchMap map(*patches.table);
  RawSamples raw;
  for (int face = 0; face < int(out.ptex_faces); ++face)
    sample_face(patches, map, cv, face, grid, scheme == SubdivisionScheme::Loop, raw);
  weld(raw, out);
  return out;
}

} // namespace delone
