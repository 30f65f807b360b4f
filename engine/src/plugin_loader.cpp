// Plugin discovery and loading: dlopen, the one entry symbol, the ABI handshake.
#include "engine_handle.hpp"
#include "error_state.hpp"
#include "parameter_schema.hpp"
#include "versioned_struct.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <filesystem>

namespace delone {

namespace fs = std::filesystem;

namespace {

// The entry's descriptor, checked against this engine's ABI and read as a 1.0-or-later struct
// (a newer plugin's extra fields are not read).
delone_plugin_desc handshake(void* handle, const std::string& path, const delone_plugin_desc*& desc) {
  auto entry = reinterpret_cast<delone_plugin_entry_fn>(::dlsym(handle, DELONE_PLUGIN_ENTRY_NAME));
  if (!entry)
    fail(DELONE_ERROR_BAD_INPUT,
         "'" + path + "' is not a Delone plugin: it does not export " DELONE_PLUGIN_ENTRY_NAME);
  try {
    desc = entry(&engine_services());
  } catch (...) {
    fail(DELONE_ERROR_BAD_INPUT, "plugin '" + path + "' threw from " DELONE_PLUGIN_ENTRY_NAME);
  }
  if (!desc) fail(DELONE_ERROR_BAD_INPUT, "plugin '" + path + "' refused to initialise");
  if (desc->struct_size < sizeof(uint32_t) * 3)
    fail(DELONE_ERROR_ABI_MISMATCH, "plugin '" + path + "' returned a malformed descriptor");
  if (desc->abi_major != DELONE_ABI_MAJOR)
    fail(DELONE_ERROR_ABI_MISMATCH,
         "plugin '" + path + "' was built for Delone ABI " + std::to_string(desc->abi_major) + "." +
             std::to_string(desc->abi_minor) + ", but this engine implements ABI " +
             std::to_string(DELONE_ABI_MAJOR) + "." + std::to_string(DELONE_ABI_MINOR));
  if (desc->struct_size < DELONE_PLUGIN_DESC_SIZE_1_0)
    fail(DELONE_ERROR_ABI_MISMATCH, "plugin '" + path + "' descriptor is too small");
  return read_versioned(*desc, delone_plugin_desc{}, DELONE_PLUGIN_DESC_SIZE_1_0, "delone_plugin_desc");
}

// The operations, an array of the plugin's struct size (which may differ from ours), each
// checked and its schema parsed and checked.
std::vector<std::unique_ptr<Operation>> read_operations(const delone_plugin_desc& pd,
                                                        const std::string& name) {
  const uint32_t stride = pd.operation_count && pd.operations ? pd.operations[0].struct_size : 0;
  if (pd.operation_count && (!pd.operations || stride < DELONE_OPERATION_DESC_SIZE_1_0))
    fail(DELONE_ERROR_BAD_INPUT, "plugin '" + name + "': its operation table is malformed (struct_size " +
                                     std::to_string(stride) + ")");
  std::vector<std::unique_ptr<Operation>> ops;
  for (size_t i = 0; i < pd.operation_count; ++i) {
    const auto* raw = reinterpret_cast<const delone_operation_desc*>(
        reinterpret_cast<const unsigned char*>(pd.operations) + i * size_t(stride));
    if (raw->struct_size != stride)
      fail(DELONE_ERROR_BAD_INPUT, "plugin '" + name + "': operation " + std::to_string(i) +
                                       " has struct_size " + std::to_string(raw->struct_size) +
                                       ", unlike the first's " + std::to_string(stride));
    const delone_operation_desc d = read_versioned(*raw, delone_operation_desc{},
                                                   DELONE_OPERATION_DESC_SIZE_1_0, "delone_operation_desc");
    if (!d.id || !d.run || !d.schema_json)
      fail(DELONE_ERROR_BAD_INPUT, "plugin '" + name + "': operation " + std::to_string(i) +
                                       " is malformed (missing id, schema or run)");
    auto op = std::make_unique<Operation>();
    op->desc = d;
    op->plugin = name;
    try {
      op->schema = nlohmann::json::parse(d.schema_json);
    } catch (const std::exception& e) {
      fail(DELONE_ERROR_BAD_INPUT,
           "plugin '" + name + "': schema of '" + d.id + "' is not valid JSON: " + e.what());
    }
    check_schema(op->schema, d.id);
    ops.push_back(std::move(op));
  }
  return ops;
}

} // namespace

// Loads one plugin file into `engine`; throws Error on refusal (the engine is unchanged).
void load_plugin_file(delone_engine_t& engine, const std::string& path) {
  for (const LoadedPlugin& p : engine.plugins)
    if (std::error_code ec; fs::equivalent(p.path, path, ec)) return; // already loaded
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* e = ::dlerror();
    fail(DELONE_ERROR_BAD_INPUT, "cannot load plugin '" + path + "': " + (e ? e : "dlopen failed"));
  }
  struct Closer {
    void* h;
    bool keep = false;
    ~Closer() {
      if (!keep) ::dlclose(h);
    }
  } closer{handle};
  const delone_plugin_desc* desc = nullptr;
  const delone_plugin_desc pd = handshake(handle, path, desc);
  const std::string name = pd.name ? pd.name : fs::path(path).stem().string();
  std::vector<std::unique_ptr<Operation>> ops = read_operations(pd, name);
  for (auto& op : ops) {
    if (engine.find(op->desc.id)) {
      engine.load_log += "plugin '" + name + "': operation '" + op->desc.id +
                         "' already provided by another plugin; ignored\n";
      continue;
    }
    engine.operations.push_back(std::move(op));
  }
  engine.plugins.push_back(LoadedPlugin{handle, path, desc});
  closer.keep = true;
  engine.load_log += "loaded '" + path + "' (" + name + " " + (desc->version ? desc->version : "") + ", " +
                     std::to_string(desc->operation_count) + " operations)\n";
}

// A file, or every lib*.so / *.so in a folder (sorted, so loading order is reproducible).
// Returns the first failure's status, after trying every file; messages go to the load log.
delone_status load_plugin_path(delone_engine_t& engine, const std::string& path, std::string* first_error) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    const std::string msg = "plugin path '" + path + "' does not exist";
    engine.load_log += msg + "\n";
    if (first_error) *first_error = msg;
    return DELONE_ERROR_NOT_FOUND;
  }
  std::vector<std::string> files;
  if (fs::is_directory(path, ec)) {
    for (const auto& e : fs::directory_iterator(path, ec))
      if (e.is_regular_file() && e.path().extension() == ".so") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
  } else {
    files.push_back(path);
  }
  delone_status status = DELONE_OK;
  for (const std::string& f : files) {
    const delone_status s = guarded([&] { load_plugin_file(engine, f); });
    if (s != DELONE_OK) {
      engine.load_log += std::string("refused: ") + delone_last_error() + "\n";
      if (status == DELONE_OK) {
        status = s;
        if (first_error) *first_error = delone_last_error();
      }
    }
  }
  return status;
}

std::string default_plugin_dir() {
  Dl_info info;
  if (::dladdr(reinterpret_cast<void*>(&delone_engine_create), &info) && info.dli_fname) {
    const fs::path lib = fs::weakly_canonical(fs::path(info.dli_fname));
    return (lib.parent_path() / "delone" / "plugins").string();
  }
  return {};
}

} // namespace delone
