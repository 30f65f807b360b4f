// Every operation the engine lists, as a MeshLab 2020.09 filter named "Delone: <title>", with its
// parameters generated from the operation's JSON Schema when MeshLab loads the plugin. The plugin
// reaches the engine only through the C ABI (delone.hpp); an operation added to the engine is a
// filter here with no code written for it.
#pragma once

#include <delone/delone.hpp>

#include <common/interfaces.h>

#include <memory>
#include <string>
#include <vector>

class DeloneFilterPlugin : public QObject, public MeshFilterInterface {
  Q_OBJECT
  MESHLAB_PLUGIN_IID_EXPORTER(MESH_FILTER_INTERFACE_IID)
  Q_INTERFACES(MeshFilterInterface)

public:
  DeloneFilterPlugin();
  ~DeloneFilterPlugin() override;

  QString pluginName() const override;
  QString filterName(FilterIDType id) const override;
  QString filterInfo(FilterIDType id) const override;
  FilterClass getClass(QAction* action) override;
  FILTER_ARITY filterArity(QAction* action) const override;
  int getPreConditions(QAction* action) const override;
  int postCondition(QAction* action) const override;
  void initParameterSet(QAction* action, MeshDocument& md, RichParameterList& par) override;
  bool applyFilter(QAction* action, MeshDocument& md, const RichParameterList& par,
                   vcg::CallBackPos* cb) override;

private:
  struct Operation {
    delone::OperationInfo info;
    QString name; // "Delone: <title>"
    bool produces_mesh = false;
  };
  static void release_engines();
  const Operation& operation(QAction* action) const;
  bool fail(const std::string& message);

  std::unique_ptr<delone::Engine> engine_;
  std::vector<Operation> operations_;
};
