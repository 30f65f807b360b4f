// glTF 2.0 (.gltf, .glb) import and export for MeshLab 2020.09, which has neither, through
// Delone's own readers and writers (delone_mesh_read / delone_mesh_write; files written are
// Khronos-validator clean). The mesh crosses as mesh_exchange.hpp says.
#pragma once

#include <common/interfaces.h>

class DeloneGltfIOPlugin : public QObject, public MeshIOInterface {
  Q_OBJECT
  MESHLAB_PLUGIN_IID_EXPORTER(MESH_IO_INTERFACE_IID)
  Q_INTERFACES(MeshIOInterface)

public:
  QString pluginName() const override;
  QList<Format> importFormats() const override;
  QList<Format> exportFormats() const override;
  void GetExportMaskCapability(QString& format, int& capability, int& defaultBits) const override;
  bool open(const QString& format, const QString& fileName, MeshModel& m, int& mask,
            const RichParameterList& par, vcg::CallBackPos* cb = nullptr, QWidget* parent = nullptr) override;
  bool save(const QString& format, const QString& fileName, MeshModel& m, const int mask,
            const RichParameterList& par, vcg::CallBackPos* cb = nullptr, QWidget* parent = nullptr) override;
};
