#include <delone_common/mesh_invariants.hpp>
#include <delone_common/plugin_host.hpp>

#include <algorithm>

namespace delone {

double SurfaceMesh::diagonal() const {
  if (positions.empty()) return 0;
  Vec3 lo = vertex(0), hi = lo;
  for (size_t i = 1; i < vertex_count(); ++i)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], positions[3 * i + k]);
      hi[k] = std::max(hi[k], positions[3 * i + k]);
    }
  return norm(sub(hi, lo));
}

void Host::check(delone_status status, const std::string& what) const {
  if (status == DELONE_OK) return;
  // The engine's own message names the cause (ABI 1.1); an older engine gives the status.
  const char* cause =
      s_->struct_size >= DELONE_SERVICES_SIZE_1_1 && s_->last_error ? s_->last_error() : nullptr;
  if (cause && *cause) throw PluginError(status, what + " failed: " + cause);
  throw PluginError(status, what + " failed (status " + std::to_string(status) + ")");
}

SurfaceMesh Host::read(delone_mesh mesh) const {
  SurfaceMesh m;
  m.positions.resize(3 * s_->mesh_vertex_count(mesh));
  m.triangles.resize(3 * s_->mesh_triangle_count(mesh));
  check(s_->mesh_get_positions(mesh, m.positions.data(), m.vertex_count()), "reading positions");
  check(s_->mesh_get_triangles(mesh, m.triangles.data(), m.triangle_count()), "reading triangles");
  return m;
}

std::vector<float> Host::read_float_attribute(delone_mesh mesh, const char* name, delone_domain domain,
                                              uint32_t components) const {
  delone_attribute_info info{};
  info.struct_size = sizeof info;
  if (s_->mesh_find_attribute(mesh, name, domain, &info) != DELONE_OK) return {};
  if (info.scalar != DELONE_SCALAR_FLOAT32 || info.components != components) return {};
  std::vector<float> v(info.count * components);
  check(s_->mesh_get_attribute(mesh, name, domain, v.data(), v.size() * sizeof(float)),
        std::string("reading attribute ") + name);
  return v;
}

delone_mesh Host::create(const SurfaceMesh& m) const {
  DELONE_CHECK_MESH(m, kIndicesInRange, "building an output mesh");
  delone_mesh out = nullptr;
  check(s_->mesh_create(&out), "creating a mesh");
  try {
    check(s_->mesh_set_positions(out, m.positions.data(), m.vertex_count()),
          "setting the output's positions");
    check(s_->mesh_set_triangles(out, m.triangles.data(), m.triangle_count()),
          "setting the output's triangles");
  } catch (...) {
    s_->mesh_destroy(out);
    throw;
  }
  return out;
}

void Host::copy_attributes(delone_mesh from, delone_mesh to, delone_domain domain,
                           const std::vector<uint32_t>& source, const std::string& except) const {
  const size_t count = s_->mesh_attribute_count(from);
  for (size_t a = 0; a < count; ++a) {
    delone_attribute_info info{};
    info.struct_size = sizeof info;
    check(s_->mesh_attribute_info(from, a, &info), "reading attribute info");
    if (info.domain != domain || except == info.name) continue;
    const std::string name = info.name; // the info's pointer dies with the next mutation
    std::vector<uint32_t> raw(info.count * info.components), out(source.size() * info.components, 0);
    check(s_->mesh_get_attribute(from, name.c_str(), domain, raw.data(), raw.size() * 4),
          "reading attribute " + name);
    for (size_t i = 0; i < source.size(); ++i)
      if (source[i] != UINT32_MAX)
        for (uint32_t c = 0; c < info.components; ++c)
          out[i * info.components + c] = raw[source[i] * info.components + c];
    check(s_->mesh_set_attribute(to, name.c_str(), domain, info.scalar, info.components, out.data(),
                                 source.size()),
          "writing attribute " + name);
  }
}

void Host::set_attribute(delone_mesh mesh, const char* name, delone_domain domain, uint32_t components,
                         const std::vector<float>& values) const {
  check(s_->mesh_set_attribute(mesh, name, domain, DELONE_SCALAR_FLOAT32, components, values.data(),
                               values.size() / components),
        std::string("writing attribute ") + name);
}

void Host::progress(double fraction, const char* stage) const {
  if (s_->progress(ctx_, fraction, stage)) throw PluginError(DELONE_ERROR_CANCELLED, "cancelled");
}

void Host::log(delone_log_level level, const std::string& message) const {
  s_->log(ctx_, level, message.c_str());
}

void Host::report(const nlohmann::json& object) const {
  const std::string s = object.dump();
  check(s_->report_merge(ctx_, s.c_str()), "writing the report");
}

void Host::stage_time(const char* stage, double seconds) const {
  s_->stage_time(ctx_, stage, seconds);
}

} // namespace delone
