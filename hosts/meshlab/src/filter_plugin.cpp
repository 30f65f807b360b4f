#include "filter_plugin.hpp"

#include "mesh_exchange.hpp"
#include "schema_parameters.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <sstream>
#include <thread>

namespace {

using json = nlohmann::json;

// MeshLab's parameters that no schema has: schema keys are snake_case, these are not.
const QString kNewLayer = "NewLayer";
const QString kSecondMesh = "SecondMesh";

QString q(const std::string& s) {
  return QString::fromStdString(s);
}

json schema_of(const delone::OperationInfo& info) {
  json s = json::parse(info.schema_json, nullptr, false);
  return s.is_object() ? s : json::object();
}

double diagonal_of(const MeshModel* m) {
  return (m && m->cm.vn > 0) ? double(m->cm.bbox.Diag()) : 1.0;
}

// meshlabserver leaves with exit() when a script fails, and Qt deletes plugins after the static
// destructors of the libraries the engine uses (TBB's among them) have run: the engine must go
// before them. A handler registered after those libraries started runs before their teardown.
std::vector<DeloneFilterPlugin*>& live_plugins() {
  static auto* plugins = new std::vector<DeloneFilterPlugin*>; // never destroyed: used at exit
  return *plugins;
}

} // namespace

void DeloneFilterPlugin::release_engines() {
  for (DeloneFilterPlugin* p : live_plugins())
    p->engine_.reset();
}

DeloneFilterPlugin::DeloneFilterPlugin() {
  // A plugin MeshLab cannot use must not take MeshLab down: with no engine there are no filters,
  // and the reason goes to MeshLab's console.
  try {
    engine_ = std::make_unique<delone::Engine>();
    for (delone::OperationInfo& info : engine_->operations()) {
      Operation op;
      op.name = q("Delone: " + info.title);
      op.produces_mesh = (info.flags & DELONE_OP_PRODUCES_MESH) != 0;
      op.info = std::move(info);
      operations_.push_back(std::move(op));
    }
  } catch (const std::exception& e) {
    qWarning("Delone: the engine did not start (%s); no Delone filters", e.what());
    operations_.clear();
  }
  // Two operations with one title get their ids too, so every filter name stays unique.
  for (size_t i = 0; i < operations_.size(); ++i)
    for (size_t j = 0; j < operations_.size(); ++j)
      if (i != j && operations_[i].info.title == operations_[j].info.title)
        operations_[i].name = q("Delone: " + operations_[i].info.title + " (" + operations_[i].info.id + ")");
  if (engine_) {
    static const bool registered = std::atexit(&DeloneFilterPlugin::release_engines) == 0;
    (void)registered;
    live_plugins().push_back(this);
  }
  for (size_t i = 0; i < operations_.size(); ++i) {
    typeList << FilterIDType(i);
    actionList << new QAction(operations_[i].name, this);
  }
}

DeloneFilterPlugin::~DeloneFilterPlugin() {
  auto& live = live_plugins();
  live.erase(std::remove(live.begin(), live.end(), this), live.end());
}

QString DeloneFilterPlugin::pluginName() const {
  return "Delone";
}

QString DeloneFilterPlugin::filterName(FilterIDType id) const {
  return (id >= 0 && size_t(id) < operations_.size()) ? operations_[size_t(id)].name : QString();
}

QString DeloneFilterPlugin::filterInfo(FilterIDType id) const {
  if (id < 0 || size_t(id) >= operations_.size()) return QString();
  const delone::OperationInfo& info = operations_[size_t(id)].info;
  return q(info.description + "<br><br>Delone operation <code>" + info.id + "</code> (plugin " + info.plugin +
           "); the parameters' tooltips are the operation's documentation.");
}

const DeloneFilterPlugin::Operation& DeloneFilterPlugin::operation(QAction* action) const {
  return operations_.at(size_t(ID(action)));
}

// MeshLab 2020.09's menus are a fixed set of classes (a class of one's own needs MeshLab's own
// code changed), so each operation goes where MeshLab users look for its kind, by its id's first
// part; an operation of a kind not listed goes to Remeshing (it makes a mesh) or Measure.
MeshFilterInterface::FilterClass DeloneFilterPlugin::getClass(QAction* action) {
  const Operation& op = operation(action);
  const std::string kind = op.info.id.substr(0, op.info.id.find('.'));
  if (kind == "measure") return Measure;
  if (kind == "mesh") return Cleaning;
  if (kind == "normals") return FilterClass(Normal | PointSet);
  if (kind == "surface") return FilterClass(Remeshing | PointSet);
  if (kind == "voronoi") return FilterClass(Sampling | FaceColoring);
  return op.produces_mesh ? Remeshing : Measure;
}

MeshFilterInterface::FILTER_ARITY DeloneFilterPlugin::filterArity(QAction* action) const {
  return operation(action).info.max_inputs > 1 ? FIXED : SINGLE_MESH;
}

// No precondition: where an operation cannot take the mesh (a point set where it needs
// triangles), the engine's own message says why, in the GUI and in meshlabserver alike.
int DeloneFilterPlugin::getPreConditions(QAction*) const {
  return MeshModel::MM_NONE;
}

int DeloneFilterPlugin::postCondition(QAction* action) const {
  return operation(action).produces_mesh ? int(MeshModel::MM_ALL) : int(MeshModel::MM_NONE);
}

void DeloneFilterPlugin::initParameterSet(QAction* action, MeshDocument& md, RichParameterList& par) {
  const Operation& op = operation(action);
  delone_meshlab::add_schema_parameters(schema_of(op.info), diagonal_of(md.mm()), par);
  if (op.info.max_inputs > 1) {
    MeshModel* second = md.mm();
    for (MeshModel* m : md.meshList)
      if (m != md.mm()) second = m;
    par.addParam(
        RichMesh(kSecondMesh, second, &md, "Second mesh",
                 "The operation's second input (mesh B); the current mesh is the first. When it is the "
                 "current mesh itself, only the current mesh is given."));
  }
  if (op.produces_mesh)
    par.addParam(RichBool(kNewLayer, true, "Result in a new layer",
                          "The result goes into a new layer (made current) and the input is kept; otherwise "
                          "the result replaces the current mesh."));
}

bool DeloneFilterPlugin::fail(const std::string& message) {
  errorMessage = q(message);
  // meshlabserver prints the log, not errorMsg(): the message goes to both.
  Log(GLLogStream::WARNING, message);
  return false;
}

bool DeloneFilterPlugin::applyFilter(QAction* action, MeshDocument& md, const RichParameterList& par,
                                     vcg::CallBackPos* cb) {
  const Operation& op = operation(action);
  const std::string& id = op.info.id;
  if (!engine_) return fail("Delone: the engine did not start");
  MeshModel* current = md.mm();
  try {
    const json schema = schema_of(op.info);
    json params;
    try {
      params = delone_meshlab::schema_parameter_values(schema, diagonal_of(current), par);
      engine_->validate(id, params.dump());
    } catch (const std::exception& e) {
      return fail("Delone " + id + ": " + e.what());
    }

    std::vector<delone::Mesh> meshes;
    // The current mesh is the first input of operations that take one (not of those that make a
    // mesh from their parameters alone).
    if (op.info.max_inputs > 0 && current && current->cm.vn > 0)
      meshes.push_back(delone_meshlab::to_delone(*current));
    if (op.info.min_inputs > meshes.size())
      return fail("Delone " + id + ": needs a mesh; the document has no current mesh with vertices");
    if (op.info.max_inputs > 1 && par.hasParameter(kSecondMesh)) {
      MeshModel* second = par.getMesh(kSecondMesh);
      if (second && second != current && second->cm.vn > 0)
        meshes.push_back(delone_meshlab::to_delone(*second));
    }
    std::vector<const delone::Mesh*> inputs;
    for (const delone::Mesh& m : meshes)
      inputs.push_back(&m);

    // Progress and log lines may come from the engine's worker threads; MeshLab's progress bar
    // and log belong to the thread that called the filter, so other threads' lines wait for it.
    const std::thread::id caller = std::this_thread::get_id();
    std::mutex mutex;
    std::vector<std::pair<delone_log_level, std::string>> lines;
    auto progress = [&](double fraction, const char* stage) {
      if (cb && std::this_thread::get_id() == caller) cb(int(100.0 * fraction), stage ? stage : "");
      return false;
    };
    auto log = [&](delone_log_level level, const char* message) {
      std::lock_guard<std::mutex> lock(mutex);
      lines.emplace_back(level, message ? message : "");
    };
    delone::RunResult r = engine_->run(id, params.dump(), inputs, progress, log);
    for (const auto& line : lines)
      Log(line.first >= DELONE_LOG_WARNING ? GLLogStream::WARNING : GLLogStream::FILTER,
          "Delone " + id + ": " + line.second);
    if (r.status != DELONE_OK) return fail("Delone " + id + " failed: " + r.message);

    // The report, one line per field, so MeshLab's log shows the guarantees measured.
    json report = json::parse(r.report_json, nullptr, false);
    Log("Delone " + id + " report:");
    if (report.is_object()) {
      for (const auto& item : report.items())
        Log("  " + item.key() + ": " + item.value().dump());
    } else {
      Log("  " + r.report_json);
    }

    if (op.produces_mesh && r.has_output) {
      const bool new_layer = !par.hasParameter(kNewLayer) || par.getBool(kNewLayer);
      MeshModel* target = current;
      if (new_layer || !target) {
        const QString label = (current ? current->label() + " " : QString()) + q(id);
        target = md.addNewMesh("", label, true);
      }
      std::vector<std::string> notes;
      const int mask = delone_meshlab::from_delone(r.output, *target, &notes);
      target->updateDataMask(mask);
      for (const std::string& n : notes)
        Log("Delone " + id + ": " + n);
      Log("Delone " + id + ": " + std::to_string(target->cm.vn) + " vertices, " +
          std::to_string(target->cm.fn) + " triangles into layer '" + target->label().toStdString() + "'");
    }
    if (cb) cb(100, "done");
    return true;
  } catch (const std::exception& e) {
    return fail("Delone " + id + ": " + e.what());
  }
}

MESHLAB_PLUGIN_NAME_EXPORTER(DeloneFilterPlugin)
