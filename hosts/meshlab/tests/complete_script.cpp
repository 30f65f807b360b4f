// Completes a MeshLab filter script (.mlx) for a given input mesh: every filter gets every
// parameter its plugin declares, in the plugin's order, with the script's values where it gives
// them and the plugin's defaults (computed for that mesh, as MeshLab's dialog would) elsewhere.
// MeshLab 2020.09's meshlabserver needs complete scripts: it asserts when more than one parameter
// is left out. The scripts kept in hosts/meshlab/tests/ therefore give only what each test sets.
//
//   delone_meshlab_complete_script PLUGIN.so INPUT_MESH PARTIAL.mlx OUTPUT.mlx
#include "../src/mesh_exchange.hpp"

#include <common/interfaces.h>

#include <QApplication>
#include <QDomDocument>
#include <QFile>
#include <QPluginLoader>
#include <QTextStream>

#include <cstdio>
#include <cstdlib>
#include <exception>

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s PLUGIN.so INPUT_MESH PARTIAL.mlx OUTPUT.mlx\n", argv[0]);
    return 2;
  }
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  QPluginLoader loader(argv[1]);
  auto* filter = qobject_cast<MeshFilterInterface*>(loader.instance());
  if (!filter) {
    std::fprintf(stderr, "%s is not a MeshLab filter plugin: %s\n", argv[1],
                 qUtf8Printable(loader.errorString()));
    return 1;
  }
  MeshDocument md;
  try {
    MeshModel* mm = md.addNewMesh(argv[2], "input", true);
    delone_meshlab::from_delone(delone::Mesh::read(argv[2]), *mm);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }

  QFile in(argv[3]);
  QDomDocument partial;
  if (!in.open(QIODevice::ReadOnly) || !partial.setContent(&in)) {
    std::fprintf(stderr, "cannot read the script %s\n", argv[3]);
    return 1;
  }
  QDomDocument out("FilterScript");
  QDomElement root = out.createElement("FilterScript");
  out.appendChild(root);
  for (QDomElement f = partial.documentElement().firstChildElement("filter"); !f.isNull();
       f = f.nextSiblingElement("filter")) {
    const QString name = f.attribute("name");
    QAction* action = nullptr;
    for (QAction* a : filter->actions())
      if (a->text() == name) action = a;
    if (!action) { // not one of ours: kept as the script has it
      root.appendChild(out.importNode(f, true));
      continue;
    }
    RichParameterList required;
    filter->initParameterSet(action, md, required);
    QDomElement g = out.createElement("filter");
    g.setAttribute("name", name);
    for (const RichParameter& rp : required) {
      QDomElement given;
      for (QDomElement p = f.firstChildElement("Param"); !p.isNull(); p = p.nextSiblingElement("Param"))
        if (p.attribute("name") == rp.name()) given = p;
      // The plugin's own element (an enum's values, a length's range) with the script's values.
      QDomElement e = rp.fillToXMLDocument(out, false);
      const QDomNamedNodeMap attributes = given.attributes();
      for (int i = 0; i < attributes.count(); ++i) {
        const QDomAttr at = attributes.item(i).toAttr();
        if (at.name() != "name" && at.name() != "type") e.setAttribute(at.name(), at.value());
      }
      g.appendChild(e);
    }
    for (QDomElement p = f.firstChildElement("Param"); !p.isNull(); p = p.nextSiblingElement("Param"))
      if (!required.hasParameter(p.attribute("name"))) {
        std::fprintf(stderr, "filter '%s' has no parameter '%s'\n", qUtf8Printable(name),
                     qUtf8Printable(p.attribute("name")));
        return 1;
      }
    root.appendChild(g);
  }
  QFile o(argv[4]);
  if (!o.open(QIODevice::WriteOnly)) {
    std::fprintf(stderr, "cannot write %s\n", argv[4]);
    return 1;
  }
  QTextStream(&o) << out.toString(1);
  o.close();
  // The plugin (and the engine it holds) goes before the application, not in static teardown.
  loader.unload();
  return 0;
}
