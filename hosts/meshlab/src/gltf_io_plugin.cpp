#include "gltf_io_plugin.hpp"

#include "mesh_exchange.hpp"

#include <exception>

using vcg::tri::io::Mask;

namespace {

// What a glTF written by Delone can hold, as MeshLab's export mask.
constexpr int kCapability = Mask::IOM_VERTCOORD | Mask::IOM_FACEINDEX | Mask::IOM_VERTNORMAL |
                            Mask::IOM_VERTCOLOR | Mask::IOM_VERTQUALITY | Mask::IOM_VERTTEXCOORD |
                            Mask::IOM_FACECOLOR;

int io_mask_of(int mm_mask, bool has_normals) {
  int io = Mask::IOM_VERTCOORD;
  if (mm_mask & MeshModel::MM_FACEVERT) io |= Mask::IOM_FACEINDEX;
  if (has_normals) io |= Mask::IOM_VERTNORMAL;
  if (mm_mask & MeshModel::MM_VERTCOLOR) io |= Mask::IOM_VERTCOLOR;
  if (mm_mask & MeshModel::MM_VERTQUALITY) io |= Mask::IOM_VERTQUALITY;
  if (mm_mask & MeshModel::MM_VERTTEXCOORD) io |= Mask::IOM_VERTTEXCOORD;
  if (mm_mask & MeshModel::MM_FACECOLOR) io |= Mask::IOM_FACECOLOR;
  return io;
}

std::string path_of(const QString& fileName) {
  return QFile::encodeName(fileName).toStdString();
}

} // namespace

QString DeloneGltfIOPlugin::pluginName() const {
  return "Delone glTF";
}

QList<MeshIOInterface::Format> DeloneGltfIOPlugin::importFormats() const {
  return {Format("glTF 2.0 (Delone)", "GLTF"), Format("glTF 2.0 binary (Delone)", "GLB")};
}

QList<MeshIOInterface::Format> DeloneGltfIOPlugin::exportFormats() const {
  return importFormats();
}

void DeloneGltfIOPlugin::GetExportMaskCapability(QString&, int& capability, int& defaultBits) const {
  capability = defaultBits = kCapability;
}

bool DeloneGltfIOPlugin::open(const QString&, const QString& fileName, MeshModel& m, int& mask,
                              const RichParameterList&, vcg::CallBackPos* cb, QWidget*) {
  try {
    if (cb) cb(0, "Reading glTF");
    const delone::Mesh mesh = delone::Mesh::read(path_of(fileName));
    if (cb) cb(60, "Building the mesh");
    const int mm = delone_meshlab::from_delone(mesh, m);
    mask = io_mask_of(mm, mesh.has_attribute("NORMAL"));
    if (cb) cb(100, "Done");
    return true;
  } catch (const std::exception& e) {
    // MeshLab's dialog shows errorMsg(); meshlabserver prints only that loading failed, so
    // the reason goes to the console too.
    errorMessage = QString::fromStdString(e.what());
    qWarning("Delone glTF: %s", e.what());
    return false;
  }
}

bool DeloneGltfIOPlugin::save(const QString&, const QString& fileName, MeshModel& m, const int mask,
                              const RichParameterList&, vcg::CallBackPos* cb, QWidget*) {
  try {
    if (cb) cb(0, "Writing glTF");
    delone::Mesh mesh = delone_meshlab::to_delone(m);
    // What the user left out of the export dialog (or a script's mask) is not written.
    const struct {
      int bit;
      const char* name;
      delone_domain domain;
    } optional[] = {{Mask::IOM_VERTNORMAL, "NORMAL", DELONE_DOMAIN_VERTEX},
                    {Mask::IOM_VERTCOLOR, "COLOR_0", DELONE_DOMAIN_VERTEX},
                    {Mask::IOM_VERTQUALITY, delone_meshlab::kQualityAttribute, DELONE_DOMAIN_VERTEX},
                    {Mask::IOM_VERTTEXCOORD, "TEXCOORD_0", DELONE_DOMAIN_VERTEX},
                    {Mask::IOM_FACECOLOR, "COLOR_0", DELONE_DOMAIN_FACE}};
    for (const auto& o : optional)
      if (!(mask & o.bit) && mesh.has_attribute(o.name, o.domain))
        delone::check(delone_mesh_remove_attribute(mesh.get(), o.name, o.domain));
    // Delone writes through a temporary file renamed at the end: a failed save leaves no file.
    mesh.write(path_of(fileName));
    if (cb) cb(100, "Done");
    return true;
  } catch (const std::exception& e) {
    errorMessage = QString::fromStdString(e.what());
    qWarning("Delone glTF: %s", e.what());
    return false;
  }
}

MESHLAB_PLUGIN_NAME_EXPORTER(DeloneGltfIOPlugin)
