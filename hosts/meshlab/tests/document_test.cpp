// The filter plugin inside a MeshLab document, in process, as MeshLab's GUI drives it: the
// progress callback follows the engine's stages, a failing run leaves the document as it was
// (no layer added, the mesh untouched) with the engine's message in errorMsg(), and a result
// replaces the current mesh or goes into a new layer as asked.
//
//   delone_meshlab_document_test FILTER_PLUGIN.so MESH TEST_PLUGIN_DIR
#include "../src/mesh_exchange.hpp"

#include <common/interfaces.h>

#include <QApplication>
#include <QPluginLoader>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
  std::printf("%s - %s\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++failures;
}

std::vector<std::pair<int, std::string>> progress;

bool record(const int pos, const char* str) {
  progress.emplace_back(pos, str ? str : "");
  return true;
}

QAction* find(MeshFilterInterface* f, const QString& name) {
  for (QAction* a : f->actions())
    if (a->text() == name) return a;
  return nullptr;
}

std::vector<float> positions(const MeshModel& m) {
  std::vector<float> p;
  for (const CVertexO& v : m.cm.vert)
    for (int k = 0; k < 3; ++k)
      p.push_back(v.cP()[k]);
  return p;
}

} // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s FILTER_PLUGIN.so MESH TEST_PLUGIN_DIR\n", argv[0]);
    return 2;
  }
  qputenv("QT_QPA_PLATFORM", "offscreen");
  qputenv("DELONE_PLUGIN_PATH", argv[3]);
  QApplication app(argc, argv);
  QPluginLoader loader(argv[1]);
  auto* filter = qobject_cast<MeshFilterInterface*>(loader.instance());
  if (!filter) {
    std::fprintf(stderr, "%s: %s\n", argv[1], qUtf8Printable(loader.errorString()));
    return 1;
  }
  GLLogStream log;
  filter->setLog(&log);
  MeshDocument md;
  MeshModel* mm = md.addNewMesh(argv[2], "input", true);
  delone_meshlab::from_delone(delone::Mesh::read(argv[2]), *mm);
  const std::vector<float> before = positions(*mm);
  const int vn = mm->cm.vn, fn = mm->cm.fn;
  auto unchanged = [&] {
    return md.size() == 1 && md.mm() == mm && mm->cm.vn == vn && mm->cm.fn == fn && positions(*mm) == before;
  };

  QAction* remesh = find(filter, "Delone: Epsilon-net remesh");
  QAction* fails = find(filter, "Delone: Fails");
  check(remesh && fails, "the engine's operations and a test plugin's are filters");
  if (!remesh || !fails) return 1;

  // A parameter out of range: refused before the engine runs, nothing changed.
  RichParameterList par;
  filter->initParameterSet(remesh, md, par);
  par.setValue("vertices", IntValue(2));
  par.setValue("NewLayer", BoolValue(false));
  bool ok = filter->applyFilter(remesh, md, par, record);
  check(!ok && filter->errorMsg().contains("parameter 'vertices' of 'remesh.enet': 2 is below the minimum 4"),
        "a bad parameter fails with the engine's message: " + filter->errorMsg().toStdString());
  check(unchanged(), "a refused run leaves the document as it was");

  // An operation failing inside the engine: its message, nothing changed.
  RichParameterList none;
  filter->initParameterSet(fails, md, none);
  ok = filter->applyFilter(fails, md, none, record);
  check(!ok && filter->errorMsg().contains("test.fail could not do it"),
        "a failing operation's message reaches errorMsg(): " + filter->errorMsg().toStdString());
  check(unchanged(), "a failed run leaves the document as it was");

  // A run: progress through the engine's stages, from low to 100.
  progress.clear();
  par.setValue("vertices", IntValue(1500));
  par.setValue("hausdorff_samples", IntValue(20000));
  ok = filter->applyFilter(remesh, md, par, record);
  check(ok && md.size() == 1 && mm->cm.vn >= 1500 && mm->cm.vn < vn,
        "NewLayer=false: the result (" + std::to_string(mm->cm.vn) + " vertices) replaces the current mesh");
  bool monotone = true, stages = false;
  for (size_t i = 1; i < progress.size(); ++i)
    monotone &= progress[i].first >= progress[i - 1].first;
  for (const auto& p : progress)
    stages |= p.second == "farthest point";
  check(progress.size() > 5 && monotone && progress.back().first == 100 && stages,
        "the progress callback follows the engine (" + std::to_string(progress.size()) +
            " calls, non-decreasing, 'farthest point' among the stages, ending at 100)");
  QStringList lines;
  log.print(lines);
  check(lines.join("\n").contains("\"guarantees_hold\":true"),
        "the report's guarantees are in MeshLab's log");

  par.setValue("NewLayer", BoolValue(true));
  par.setValue("vertices", IntValue(800));
  ok = filter->applyFilter(remesh, md, par, record);
  check(ok && md.size() == 2 && md.mm() != mm && md.mm()->cm.vn >= 800 && md.mm()->cm.vn < 900,
        "NewLayer=true: the result goes into a new current layer, the input stays");

  loader.unload();
  std::printf(failures ? "%d failed\n" : "all document tests passed\n", failures);
  return failures ? 1 : 0;
}
