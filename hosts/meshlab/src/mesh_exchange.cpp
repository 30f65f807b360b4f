#include "mesh_exchange.hpp"

#include <delone_common/region_colours.hpp>

#include <common/meshmodel.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace delone_meshlab {
namespace {

unsigned char to_byte(float x) {
  return static_cast<unsigned char>(std::min(255l, std::max(0l, std::lround(double(x) * 255.0))));
}

} // namespace

delone::Mesh to_delone(const MeshModel& model) {
  const CMeshO& cm = model.cm;
  std::vector<uint32_t> index(cm.vert.size(), UINT32_MAX);
  std::vector<double> xyz;
  xyz.reserve(3 * size_t(cm.vn));
  uint32_t live = 0;
  for (size_t i = 0; i < cm.vert.size(); ++i) {
    if (cm.vert[i].IsD()) continue;
    index[i] = live++;
    for (int k = 0; k < 3; ++k)
      xyz.push_back(double(cm.vert[i].cP()[k]));
  }
  std::vector<uint32_t> triangles;
  triangles.reserve(3 * size_t(cm.fn));
  for (const CFaceO& f : cm.face) {
    if (f.IsD()) continue;
    for (int k = 0; k < 3; ++k)
      triangles.push_back(index[vcg::tri::Index(cm, f.cV(k))]);
  }

  delone::Mesh mesh;
  mesh.set_positions(xyz);
  if (!triangles.empty()) mesh.set_triangles(triangles);

  // MeshLab always stores vertex normals; a point set read without any holds zeros, which are
  // not normals and are not sent.
  std::vector<float> normals, colours, quality, uvs;
  bool any_normal = false;
  const bool has_colour = model.hasDataMask(MeshModel::MM_VERTCOLOR);
  const bool has_quality = model.hasDataMask(MeshModel::MM_VERTQUALITY);
  const bool has_uv = model.hasDataMask(MeshModel::MM_VERTTEXCOORD);
  for (const CVertexO& v : cm.vert) {
    if (v.IsD()) continue;
    for (int k = 0; k < 3; ++k) {
      normals.push_back(float(v.cN()[k]));
      any_normal |= normals.back() != 0.0f;
    }
    if (has_colour)
      for (int k = 0; k < 4; ++k)
        colours.push_back(float(v.cC()[k]) / 255.0f);
    if (has_quality) quality.push_back(float(v.cQ()));
    if (has_uv) {
      uvs.push_back(float(v.cT().U()));
      uvs.push_back(float(v.cT().V()));
    }
  }
  if (any_normal) mesh.set_attribute("NORMAL", DELONE_DOMAIN_VERTEX, 3, normals);
  if (has_colour) mesh.set_attribute("COLOR_0", DELONE_DOMAIN_VERTEX, 4, colours);
  if (has_quality) mesh.set_attribute(kQualityAttribute, DELONE_DOMAIN_VERTEX, 1, quality);
  if (has_uv) mesh.set_attribute("TEXCOORD_0", DELONE_DOMAIN_VERTEX, 2, uvs);

  if (!triangles.empty() && model.hasDataMask(MeshModel::MM_FACECOLOR)) {
    std::vector<float> face_colours;
    for (const CFaceO& f : cm.face)
      if (!f.IsD())
        for (int k = 0; k < 4; ++k)
          face_colours.push_back(float(f.cC()[k]) / 255.0f);
    mesh.set_attribute("COLOR_0", DELONE_DOMAIN_FACE, 4, face_colours);
  }

  // Named per-vertex scalars and per-face integers starting with '_' (what from_delone made of
  // the engine's results, or another filter's) go back under their names. vcglib's lookup takes
  // a mutable mesh but only reads it.
  CMeshO& readable = const_cast<CMeshO&>(cm);
  std::vector<std::string> names;
  vcg::tri::Allocator<CMeshO>::GetAllPerVertexAttribute<Scalarm>(readable, names);
  for (const std::string& name : names) {
    if (name.empty() || name[0] != '_' || name == kQualityAttribute) continue;
    auto h = vcg::tri::Allocator<CMeshO>::FindPerVertexAttribute<Scalarm>(readable, name);
    std::vector<float> values;
    for (size_t i = 0; i < cm.vert.size(); ++i)
      if (!cm.vert[i].IsD()) values.push_back(float(h[i]));
    mesh.set_attribute(name, DELONE_DOMAIN_VERTEX, 1, values);
  }
  if (!triangles.empty()) {
    vcg::tri::Allocator<CMeshO>::GetAllPerFaceAttribute<int>(readable, names);
    for (const std::string& name : names) {
      if (name.empty() || name[0] != '_') continue;
      auto h = vcg::tri::Allocator<CMeshO>::FindPerFaceAttribute<int>(readable, name);
      std::vector<uint32_t> values;
      for (size_t f = 0; f < cm.face.size(); ++f)
        if (!cm.face[f].IsD()) values.push_back(uint32_t(std::max(h[f], 0)));
      mesh.set_attribute(name, DELONE_DOMAIN_FACE, 1, values);
    }
  }
  return mesh;
}

int from_delone(const delone::Mesh& mesh, MeshModel& model, std::vector<std::string>* notes) {
  auto note = [&](const std::string& s) {
    if (notes) notes->push_back(s);
  };
  const std::vector<double> xyz = mesh.positions();
  const std::vector<uint32_t> triangles = mesh.triangles();
  const size_t nv = xyz.size() / 3, nf = triangles.size() / 3;

  CMeshO& cm = model.cm;
  cm.Clear();
  model.clearDataMask(MeshModel::MM_VERTCOLOR | MeshModel::MM_VERTQUALITY | MeshModel::MM_VERTTEXCOORD |
                      MeshModel::MM_FACECOLOR | MeshModel::MM_FACEQUALITY | MeshModel::MM_WEDGTEXCOORD);
  auto vi = vcg::tri::Allocator<CMeshO>::AddVertices(cm, nv);
  for (size_t i = 0; i < nv; ++i, ++vi)
    vi->P() = Point3m(Scalarm(xyz[3 * i]), Scalarm(xyz[3 * i + 1]), Scalarm(xyz[3 * i + 2]));
  if (nf > 0) {
    auto fi = vcg::tri::Allocator<CMeshO>::AddFaces(cm, nf);
    for (size_t f = 0; f < nf; ++f, ++fi)
      for (int k = 0; k < 3; ++k)
        fi->V(k) = &cm.vert[triangles[3 * f + k]];
  }
  int mask = MeshModel::MM_VERTCOORD | MeshModel::MM_VERTNORMAL | (nf ? int(MeshModel::MM_FACEVERT) : 0);

  if (mesh.has_attribute("NORMAL")) {
    const auto n = mesh.attribute<float>("NORMAL");
    for (size_t i = 0; i < nv; ++i)
      cm.vert[i].N() = Point3m(n[3 * i], n[3 * i + 1], n[3 * i + 2]);
    if (nf) vcg::tri::UpdateNormal<CMeshO>::PerFaceNormalized(cm);
    note("vertex normals: NORMAL");
  } else if (nf) {
    vcg::tri::UpdateNormal<CMeshO>::PerVertexNormalizedPerFaceNormalized(cm);
  }
  if (nf) mask |= MeshModel::MM_FACENORMAL;

  for (const delone_attribute_info& a : mesh.attributes()) {
    const std::string name = a.name;
    if (a.domain == DELONE_DOMAIN_VERTEX && name == "COLOR_0" && a.components >= 3) {
      const auto c = mesh.attribute<float>(name);
      model.updateDataMask(MeshModel::MM_VERTCOLOR);
      for (size_t i = 0; i < nv; ++i)
        cm.vert[i].C() =
            vcg::Color4b(to_byte(c[a.components * i]), to_byte(c[a.components * i + 1]),
                         to_byte(c[a.components * i + 2]), a.components == 4 ? to_byte(c[4 * i + 3]) : 255);
      mask |= MeshModel::MM_VERTCOLOR;
      note("vertex colours: COLOR_0");
    } else if (a.domain == DELONE_DOMAIN_VERTEX && name == "TEXCOORD_0" && a.components == 2) {
      const auto t = mesh.attribute<float>(name);
      model.updateDataMask(MeshModel::MM_VERTTEXCOORD);
      for (size_t i = 0; i < nv; ++i) {
        cm.vert[i].T().U() = t[2 * i];
        cm.vert[i].T().V() = t[2 * i + 1];
        cm.vert[i].T().N() = 0;
      }
      mask |= MeshModel::MM_VERTTEXCOORD;
      note("vertex texture coordinates: TEXCOORD_0");
    } else if (a.domain == DELONE_DOMAIN_VERTEX && a.components == 1 && name[0] == '_') {
      // Every scalar vertex result is kept under its own name (Filters > Quality can map it).
      std::vector<float> values(nv);
      if (a.scalar == DELONE_SCALAR_UINT32) {
        const auto u = mesh.attribute<uint32_t>(name);
        std::transform(u.begin(), u.end(), values.begin(), [](uint32_t x) { return float(x); });
      } else {
        values = mesh.attribute<float>(name);
      }
      auto h = vcg::tri::Allocator<CMeshO>::GetPerVertexAttribute<Scalarm>(cm, name);
      for (size_t i = 0; i < nv; ++i)
        h[i] = values[i];
    } else if (a.domain == DELONE_DOMAIN_FACE && a.components == 1 && name[0] == '_' &&
               a.scalar == DELONE_SCALAR_UINT32) {
      const auto u = mesh.attribute<uint32_t>(name, DELONE_DOMAIN_FACE);
      auto h = vcg::tri::Allocator<CMeshO>::GetPerFaceAttribute<int>(cm, name);
      for (size_t f = 0; f < nf; ++f)
        h[f] = int(u[f]);
    }
  }

  const char* quality_from = nullptr;
  if (mesh.has_attribute("_EPSILON"))
    quality_from = "_EPSILON";
  else if (mesh.has_attribute(kQualityAttribute))
    quality_from = kQualityAttribute;
  if (quality_from) {
    const auto q = mesh.attribute<float>(quality_from);
    model.updateDataMask(MeshModel::MM_VERTQUALITY);
    for (size_t i = 0; i < nv; ++i)
      cm.vert[i].Q() = q[i];
    mask |= MeshModel::MM_VERTQUALITY;
    note(std::string("vertex quality: ") + quality_from);
  }

  if (nf && mesh.has_attribute("COLOR_0", DELONE_DOMAIN_FACE)) {
    const auto c = mesh.attribute<float>("COLOR_0", DELONE_DOMAIN_FACE);
    const size_t k = c.size() / nf;
    model.updateDataMask(MeshModel::MM_FACECOLOR);
    for (size_t f = 0; f < nf; ++f)
      cm.face[f].C() = vcg::Color4b(to_byte(c[k * f]), to_byte(c[k * f + 1]), to_byte(c[k * f + 2]),
                                    k == 4 ? to_byte(c[k * f + 3]) : 255);
    mask |= MeshModel::MM_FACECOLOR;
    note("face colours: COLOR_0");
  } else if (nf && mesh.has_attribute("_REGION", DELONE_DOMAIN_FACE)) {
    const auto r = mesh.attribute<uint32_t>("_REGION", DELONE_DOMAIN_FACE);
    model.updateDataMask(MeshModel::MM_FACECOLOR);
    for (size_t f = 0; f < nf; ++f) {
      const auto c = delone::region_colour(r[f]);
      cm.face[f].C() = vcg::Color4b(c[0], c[1], c[2], 255);
    }
    mask |= MeshModel::MM_FACECOLOR;
    note("face colours: _REGION");
  }

  vcg::tri::UpdateBounding<CMeshO>::Box(cm);
  return mask;
}

} // namespace delone_meshlab
