// The delone_mesh_* functions of delone.h: copies in and out of the mesh store.
#include "error_state.hpp"
#include "mesh_handle.hpp"
#include "versioned_struct.hpp"

#include <delone_formats/mesh_io.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

using delone::Attribute;
using delone::fail;
using delone::guarded;

namespace {

delone_mesh_t& checked(delone_mesh mesh) {
  if (!mesh) fail(DELONE_ERROR_INVALID_ARGUMENT, "mesh handle is null");
  return *mesh;
}

void check_info(const delone_attribute_info* info) {
  if (!info) fail(DELONE_ERROR_INVALID_ARGUMENT, "attribute info is null");
  delone::check_struct_size<delone_attribute_info>(info->struct_size, DELONE_ATTRIBUTE_INFO_SIZE_1_0,
                                                   "delone_attribute_info");
}

void fill(const Attribute& a, delone_attribute_info* info) {
  delone_attribute_info i{};
  i.struct_size = sizeof(i);
  i.name = a.name.c_str();
  i.domain = a.domain;
  i.scalar = a.scalar;
  i.components = a.components;
  i.count = a.count();
  delone::write_versioned(info, i, DELONE_ATTRIBUTE_INFO_SIZE_1_0, "delone_attribute_info");
}

delone_io_options io_options(const delone_io_options* options) {
  delone_io_options defaults{};
  defaults.struct_size = sizeof(defaults);
  return options ? delone::read_versioned(*options, defaults, DELONE_IO_OPTIONS_SIZE_1_0, "delone_io_options")
                 : defaults;
}

} // namespace

extern "C" {

DELONE_API delone_status delone_mesh_create(delone_mesh* out) {
  return guarded([&] {
    if (!out) fail(DELONE_ERROR_INVALID_ARGUMENT, "output pointer is null");
    *out = new delone_mesh_t();
  });
}

DELONE_API void delone_mesh_destroy(delone_mesh mesh) {
  delete mesh;
}

DELONE_API delone_status delone_mesh_clone(delone_mesh mesh, delone_mesh* out) {
  return guarded([&] {
    if (!out) fail(DELONE_ERROR_INVALID_ARGUMENT, "output pointer is null");
    auto copy = std::make_unique<delone_mesh_t>();
    copy->data = checked(mesh).data;
    *out = copy.release();
  });
}

DELONE_API size_t delone_mesh_vertex_count(delone_mesh mesh) {
  return mesh ? mesh->data.vertex_count() : 0;
}

DELONE_API size_t delone_mesh_triangle_count(delone_mesh mesh) {
  return mesh ? mesh->data.triangle_count() : 0;
}

DELONE_API delone_status delone_mesh_set_positions(delone_mesh mesh, const double* xyz, size_t vertex_count) {
  return guarded([&] {
    delone_mesh_t& m = checked(mesh);
    if (!xyz && vertex_count) fail(DELONE_ERROR_INVALID_ARGUMENT, "positions pointer is null");
    for (size_t i = 0; i < 3 * vertex_count; ++i)
      if (!std::isfinite(xyz[i]))
        fail(DELONE_ERROR_BAD_INPUT, "vertex " + std::to_string(i / 3) + " has a non-finite coordinate");
    for (uint32_t t : m.data.triangles)
      if (t >= vertex_count)
        fail(DELONE_ERROR_INVALID_ARGUMENT,
             "the mesh has triangles referring to vertex " + std::to_string(t) + " but only " +
                 std::to_string(vertex_count) + " positions were given; set the triangles first");
    m.mutated();
    m.data.positions.assign(xyz, xyz + 3 * vertex_count);
    auto& attrs = m.data.attributes;
    attrs.erase(std::remove_if(attrs.begin(), attrs.end(),
                               [&](const Attribute& a) {
                                 return a.domain == DELONE_DOMAIN_VERTEX && a.count() != vertex_count;
                               }),
                attrs.end());
  });
}

DELONE_API delone_status delone_mesh_get_positions(delone_mesh mesh, double* xyz, size_t capacity) {
  return guarded([&] {
    const delone_mesh_t& m = checked(mesh);
    if (capacity < m.data.vertex_count())
      fail(DELONE_ERROR_INVALID_ARGUMENT, "capacity " + std::to_string(capacity) + " is below the " +
                                              std::to_string(m.data.vertex_count()) + " vertices");
    if (!xyz && m.data.vertex_count()) fail(DELONE_ERROR_INVALID_ARGUMENT, "positions pointer is null");
    std::copy(m.data.positions.begin(), m.data.positions.end(), xyz);
  });
}

DELONE_API delone_status delone_mesh_set_triangles(delone_mesh mesh, const uint32_t* indices,
                                                   size_t triangle_count) {
  return guarded([&] {
    delone_mesh_t& m = checked(mesh);
    if (!indices && triangle_count) fail(DELONE_ERROR_INVALID_ARGUMENT, "indices pointer is null");
    const size_t n = m.data.vertex_count();
    for (size_t i = 0; i < 3 * triangle_count; ++i)
      if (indices[i] >= n)
        fail(DELONE_ERROR_BAD_INPUT, "triangle " + std::to_string(i / 3) + " refers to vertex " +
                                         std::to_string(indices[i]) + " but the mesh has " +
                                         std::to_string(n) + " vertices");
    m.mutated();
    m.data.triangles.assign(indices, indices + 3 * triangle_count);
    auto& attrs = m.data.attributes;
    attrs.erase(std::remove_if(attrs.begin(), attrs.end(),
                               [](const Attribute& a) { return a.domain == DELONE_DOMAIN_FACE; }),
                attrs.end());
  });
}

DELONE_API delone_status delone_mesh_get_triangles(delone_mesh mesh, uint32_t* indices, size_t capacity) {
  return guarded([&] {
    const delone_mesh_t& m = checked(mesh);
    if (capacity < m.data.triangle_count())
      fail(DELONE_ERROR_INVALID_ARGUMENT, "capacity " + std::to_string(capacity) + " is below the " +
                                              std::to_string(m.data.triangle_count()) + " triangles");
    if (!indices && m.data.triangle_count()) fail(DELONE_ERROR_INVALID_ARGUMENT, "indices pointer is null");
    std::copy(m.data.triangles.begin(), m.data.triangles.end(), indices);
  });
}

DELONE_API size_t delone_mesh_attribute_count(delone_mesh mesh) {
  return mesh ? mesh->data.attributes.size() : 0;
}

DELONE_API delone_status delone_mesh_attribute_info(delone_mesh mesh, size_t index,
                                                    delone_attribute_info* info) {
  return guarded([&] {
    const delone_mesh_t& m = checked(mesh);
    check_info(info);
    if (index >= m.data.attributes.size())
      fail(DELONE_ERROR_INVALID_ARGUMENT, "attribute index " + std::to_string(index) + " out of range (" +
                                              std::to_string(m.data.attributes.size()) + ")");
    fill(m.data.attributes[index], info);
  });
}

DELONE_API delone_status delone_mesh_find_attribute(delone_mesh mesh, const char* name, delone_domain domain,
                                                    delone_attribute_info* info) {
  return guarded([&] {
    const delone_mesh_t& m = checked(mesh);
    if (!name) fail(DELONE_ERROR_INVALID_ARGUMENT, "attribute name is null");
    const Attribute* a = m.data.find(name, domain);
    if (!a)
      fail(DELONE_ERROR_NOT_FOUND, std::string("no ") + (domain == DELONE_DOMAIN_VERTEX ? "vertex" : "face") +
                                       " attribute '" + name + "'");
    if (info) {
      check_info(info);
      fill(*a, info);
    }
  });
}

DELONE_API delone_status delone_mesh_set_attribute(delone_mesh mesh, const char* name, delone_domain domain,
                                                   delone_scalar scalar, uint32_t components,
                                                   const void* data, size_t count) {
  return guarded([&] {
    delone_mesh_t& m = checked(mesh);
    if (!name) fail(DELONE_ERROR_INVALID_ARGUMENT, "attribute name is null");
    if (domain != DELONE_DOMAIN_VERTEX && domain != DELONE_DOMAIN_FACE)
      fail(DELONE_ERROR_INVALID_ARGUMENT, "attribute '" + std::string(name) + "': unknown domain");
    if (scalar != DELONE_SCALAR_FLOAT32 && scalar != DELONE_SCALAR_UINT32)
      fail(DELONE_ERROR_INVALID_ARGUMENT, "attribute '" + std::string(name) + "': unknown scalar type");
    if (components < 1 || components > 4)
      fail(DELONE_ERROR_INVALID_ARGUMENT, "attribute '" + std::string(name) + "' has " +
                                              std::to_string(components) + " components; 1 to 4 are allowed");
    if (!data && count) fail(DELONE_ERROR_INVALID_ARGUMENT, "attribute data pointer is null");
    Attribute a;
    a.name = name;
    a.domain = domain;
    a.scalar = scalar;
    a.components = components;
    if (scalar == DELONE_SCALAR_FLOAT32)
      a.f.assign(static_cast<const float*>(data), static_cast<const float*>(data) + count * components);
    else
      a.u.assign(static_cast<const uint32_t*>(data), static_cast<const uint32_t*>(data) + count * components);
    m.data.set(std::move(a));
  });
}

DELONE_API delone_status delone_mesh_get_attribute(delone_mesh mesh, const char* name, delone_domain domain,
                                                   void* data, size_t capacity_bytes) {
  return guarded([&] {
    const delone_mesh_t& m = checked(mesh);
    if (!name) fail(DELONE_ERROR_INVALID_ARGUMENT, "attribute name is null");
    const Attribute* a = m.data.find(name, domain);
    if (!a)
      fail(DELONE_ERROR_NOT_FOUND, std::string("no ") + (domain == DELONE_DOMAIN_VERTEX ? "vertex" : "face") +
                                       " attribute '" + name + "'");
    const size_t bytes = 4 * (a->scalar == DELONE_SCALAR_FLOAT32 ? a->f.size() : a->u.size());
    if (capacity_bytes < bytes)
      fail(DELONE_ERROR_INVALID_ARGUMENT, "attribute '" + std::string(name) + "' needs " +
                                              std::to_string(bytes) + " bytes, capacity is " +
                                              std::to_string(capacity_bytes));
    if (!data && bytes) fail(DELONE_ERROR_INVALID_ARGUMENT, "attribute data pointer is null");
    if (bytes)
      std::memcpy(data,
                  a->scalar == DELONE_SCALAR_FLOAT32 ? static_cast<const void*>(a->f.data())
                                                     : static_cast<const void*>(a->u.data()),
                  bytes);
  });
}

DELONE_API delone_status delone_mesh_remove_attribute(delone_mesh mesh, const char* name,
                                                      delone_domain domain) {
  return guarded([&] {
    delone_mesh_t& m = checked(mesh);
    if (!name) fail(DELONE_ERROR_INVALID_ARGUMENT, "attribute name is null");
    if (!m.data.remove(name, domain))
      fail(DELONE_ERROR_NOT_FOUND, "no attribute '" + std::string(name) + "'");
  });
}

DELONE_API delone_status delone_mesh_read(const char* path, const delone_io_options* options,
                                          delone_mesh* out) {
  return guarded([&] {
    if (!path) fail(DELONE_ERROR_INVALID_ARGUMENT, "path is null");
    if (!out) fail(DELONE_ERROR_INVALID_ARGUMENT, "output pointer is null");
    delone::ReadOptions ro;
    const delone_io_options o = io_options(options);
    if (o.format) ro.format = o.format;
    ro.keep_local = o.flags & DELONE_IO_KEEP_LOCAL;
    auto m = std::make_unique<delone_mesh_t>();
    m->data = delone::read_mesh(path, ro);
    *out = m.release();
  });
}

DELONE_API delone_status delone_mesh_write(delone_mesh mesh, const char* path,
                                           const delone_io_options* options) {
  return guarded([&] {
    const delone_mesh_t& m = checked(mesh);
    if (!path) fail(DELONE_ERROR_INVALID_ARGUMENT, "path is null");
    delone::WriteOptions wo;
    const delone_io_options o = io_options(options);
    if (o.format) wo.format = o.format;
    wo.ascii = o.flags & DELONE_IO_ASCII;
    wo.embed = o.flags & DELONE_IO_EMBED;
    delone::write_mesh(m.data, path, wo);
  });
}

} // extern "C"
