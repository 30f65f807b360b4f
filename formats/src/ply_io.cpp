// Stanford PLY, ASCII and binary of either byte order. Vertex x/y/z, normals, colours,
// texture coordinates (s/t, u/v, texture_u/texture_v) and every other scalar property (as a
// custom `_` attribute) are kept; so are the faces' scalar properties. Other elements (edges,
// materials) are skipped.
#include "polygon_soup.hpp"
#include "polygon_triangulation.hpp"
#include "text_lines.hpp"

#include <delone_formats/mesh_io.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

namespace delone {
namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool type_of(std::string_view name, Type& t) {
  static const std::pair<const char*, Type> names[] = {
      {"char", Type::Int8},      {"int8", Type::Int8},       {"uchar", Type::UInt8},
      {"uint8", Type::UInt8},    {"short", Type::Int16},     {"int16", Type::Int16},
      {"ushort", Type::UInt16},  {"uint16", Type::UInt16},   {"int", Type::Int32},
      {"int32", Type::Int32},    {"uint", Type::UInt32},     {"uint32", Type::UInt32},
      {"float", Type::Float32},  {"float32", Type::Float32}, {"double", Type::Float64},
      {"float64", Type::Float64}};
  for (const auto& [n, type] : names)
    if (name == n) return t = type, true;
  return false;
}

size_t size_of(Type t) {
  switch (t) {
  case Type::Int8:
  case Type::UInt8:
    return 1;
  case Type::Int16:
  case Type::UInt16:
    return 2;
  case Type::Int32:
  case Type::UInt32:
  case Type::Float32:
    return 4;
  case Type::Float64:
    return 8;
  }
  return 0;
}

bool is_integer(Type t) {
  return t != Type::Float32 && t != Type::Float64;
}
bool is_unsigned(Type t) {
  return t == Type::UInt8 || t == Type::UInt16 || t == Type::UInt32;
}

// The values an integer type holds, so that a text value beyond them (an ASCII file claiming a
// uchar of 1e70) is refused instead of converted.
std::pair<double, double> range_of(Type t) {
  switch (t) {
  case Type::Int8:
    return {-128, 127};
  case Type::UInt8:
    return {0, 255};
  case Type::Int16:
    return {-32768, 32767};
  case Type::UInt16:
    return {0, 65535};
  case Type::Int32:
    return {-2147483648.0, 2147483647.0};
  case Type::UInt32:
    return {0, 4294967295.0};
  default:
    return {-HUGE_VAL, HUGE_VAL};
  }
}

struct Property {
  std::string name;
  Type type = Type::Float32;
  bool list = false;
  Type count_type = Type::UInt8;
};

struct Element {
  std::string name;
  long long count = 0;
  std::vector<Property> properties;
};

enum class Encoding { Ascii, Little, Big };

// Reads one value of the data section, as text or as bytes.
class ValueReader {
public:
  ValueReader(const std::string& path, std::string_view data, Encoding encoding, size_t line_base)
      : path_(path), data_(data), encoding_(encoding), lines_(data, 0), line_base_(line_base) {}

  // False at the end of the data.
  bool read(Type t, double& out) {
    if (encoding_ == Encoding::Ascii) {
      while (!lines_.peek())
        if (!lines_.next()) return false;
      const std::string_view token = lines_.token();
      if (!parse_number(token, out))
        fail(DELONE_ERROR_BAD_INPUT, "ply '" + path_ + "' line " +
                                         std::to_string(line_base_ + lines_.number()) + ": " +
                                         not_a_number(token));
      const auto [lo, hi] = range_of(t);
      if (is_integer(t) && !(out >= lo && out <= hi))
        fail(DELONE_ERROR_BAD_INPUT, "ply '" + path_ + "' line " +
                                         std::to_string(line_base_ + lines_.number()) + ": '" +
                                         std::string(token) + "' is out of range for a property of type " +
                                         (is_unsigned(t) ? "uint" : "int") + std::to_string(8 * size_of(t)));
      return true;
    }
    const size_t n = size_of(t);
    if (pos_ + n > data_.size()) return false;
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    if ((encoding_ == Encoding::Big) != (std::endian::native == std::endian::big))
      for (size_t i = 0; i < n / 2; ++i)
        std::swap(b[i], b[n - 1 - i]);
    switch (t) {
    case Type::Int8:
      out = static_cast<int8_t>(b[0]);
      break;
    case Type::UInt8:
      out = b[0];
      break;
    case Type::Int16:
      out = load<int16_t>(b);
      break;
    case Type::UInt16:
      out = load<uint16_t>(b);
      break;
    case Type::Int32:
      out = load<int32_t>(b);
      break;
    case Type::UInt32:
      out = load<uint32_t>(b);
      break;
    case Type::Float32:
      out = load<float>(b);
      break;
    case Type::Float64:
      out = load<double>(b);
      break;
    }
    return true;
  }

private:
  template <class T> static T load(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof v);
    return v;
  }
  const std::string& path_;
  std::string_view data_;
  Encoding encoding_;
  TextLines lines_;
  size_t line_base_;
  size_t pos_ = 0;
};

// Where each vertex property goes.
struct Channel {
  std::string attribute; // "" : position
  uint32_t component = 0;
  bool integer_colour = false; // 0..255 (or 0..65535) to 0..1
  double colour_scale = 1;
};

std::map<std::string, std::pair<std::string, uint32_t>> known_vertex_properties() {
  return {{"nx", {"NORMAL", 0}},
          {"ny", {"NORMAL", 1}},
          {"nz", {"NORMAL", 2}},
          {"red", {"COLOR_0", 0}},
          {"green", {"COLOR_0", 1}},
          {"blue", {"COLOR_0", 2}},
          {"alpha", {"COLOR_0", 3}},
          {"r", {"COLOR_0", 0}},
          {"g", {"COLOR_0", 1}},
          {"b", {"COLOR_0", 2}},
          {"a", {"COLOR_0", 3}},
          {"diffuse_red", {"COLOR_0", 0}},
          {"diffuse_green", {"COLOR_0", 1}},
          {"diffuse_blue", {"COLOR_0", 2}},
          {"s", {"TEXCOORD_0", 0}},
          {"t", {"TEXCOORD_0", 1}},
          {"u", {"TEXCOORD_0", 0}},
          {"v", {"TEXCOORD_0", 1}},
          {"texture_u", {"TEXCOORD_0", 0}},
          {"texture_v", {"TEXCOORD_0", 1}},
          {"texture_s", {"TEXCOORD_0", 0}},
          {"texture_t", {"TEXCOORD_0", 1}}};
}

// A custom property's attribute: `_name`, with `_name_0`, `_name_1`, ... gathered into one vector.
std::pair<std::string, uint32_t> custom_channel(const std::string& property) {
  std::string name = property[0] == '_' ? property : "_" + property;
  const size_t us = name.rfind('_');
  if (us > 0 && us + 2 == name.size() && name[us + 1] >= '0' && name[us + 1] <= '3')
    return {name.substr(0, us), static_cast<uint32_t>(name[us + 1] - '0')};
  return {name, 0};
}

struct Gathered {
  std::vector<std::string> order;
  std::map<std::string, Attribute> attributes;
  std::map<std::string, std::vector<double>> raw; // per element, 4 slots
};

} // namespace

MeshData read_ply(const std::string& path, std::vector<std::string>& warnings) {
  const std::string bytes = read_whole_file(path);
  if (bytes.empty()) fail(DELONE_ERROR_BAD_INPUT, "ply '" + path + "' is empty");
  auto bad = [&](const std::string& what) { fail(DELONE_ERROR_BAD_INPUT, "ply '" + path + "': " + what); };
  if (bytes.compare(0, 3, "ply") != 0) bad("no 'ply' magic at the start");
  const size_t end_header = bytes.find("end_header");
  if (end_header == std::string::npos) bad("the header has no end_header line");
  size_t data_start = bytes.find('\n', end_header);
  if (data_start == std::string::npos) bad("nothing follows end_header");
  ++data_start;
  TextLines header(std::string_view(bytes).substr(0, end_header), 0);
  Encoding encoding = Encoding::Ascii;
  bool has_format = false;
  std::vector<Element> elements;
  size_t header_lines = 0;
  while (header.next()) {
    header_lines = header.number();
    const std::string_view key = header.token();
    if (key == "ply" || key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      const std::string_view f = header.token();
      if (f == "ascii")
        encoding = Encoding::Ascii;
      else if (f == "binary_little_endian")
        encoding = Encoding::Little;
      else if (f == "binary_big_endian")
        encoding = Encoding::Big;
      else
        bad("unknown format '" + std::string(f) + "'");
      has_format = true;
    } else if (key == "element") {
      Element e;
      e.name = header.token();
      if (!parse_integer(header.token(), e.count) || e.count < 0)
        bad("element " + e.name + " has no valid count");
      elements.push_back(std::move(e));
    } else if (key == "property") {
      if (elements.empty()) bad("a property before any element");
      Property p;
      std::string_view t = header.token();
      if (t == "list") {
        p.list = true;
        if (!type_of(header.token(), p.count_type)) bad("a list property has an unknown count type");
        t = header.token();
      }
      if (!type_of(t, p.type)) bad("property type '" + std::string(t) + "' is unknown");
      p.name = header.token();
      if (p.name.empty()) bad("a property has no name");
      elements.back().properties.push_back(std::move(p));
    } else {
      // Some exporters write free text without `comment` (Blender 2.4): skipped, as other readers do.
      warnings.push_back("unknown header line '" + std::string(header.line()) + "' skipped");
    }
  }
  if (!has_format) bad("the header has no format line");
  const std::string_view data = std::string_view(bytes).substr(data_start);
  // Each element takes at least a byte: a count beyond that is a lie, not a reason to allocate.
  for (const Element& e : elements)
    if (static_cast<unsigned long long>(e.count) > data.size())
      bad("the header declares " + std::to_string(e.count) + " " + e.name + " elements, more than the " +
          std::to_string(data.size()) + " bytes of data can hold");
  ValueReader reader(path, data, encoding, header_lines + 1);
  long long declared_vertices = 0, declared_faces = 0;
  for (const Element& e : elements) {
    if (e.name == "vertex") declared_vertices = e.count;
    if (e.name == "face") declared_faces = e.count;
  }
  auto truncated = [&](const std::string& element, long long index) {
    bad("truncated: its header declares " + std::to_string(declared_vertices) + " vertices and " +
        std::to_string(declared_faces) + " faces, the data ends in " + element + " " + std::to_string(index));
  };

  MeshData m;
  const auto known = known_vertex_properties();
  Gathered vertex_attrs, face_attrs;
  std::vector<uint32_t> polygon;
  size_t skipped_lists = 0, short_faces = 0;
  bool seen_vertices = false;
  for (const Element& e : elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    if (is_vertex) {
      seen_vertices = true;
      for (const char* axis : {"x", "y", "z"})
        if (std::none_of(e.properties.begin(), e.properties.end(),
                         [&](const Property& p) { return p.name == axis && !p.list; }))
          bad("vertices have no '" + std::string(axis) + "' property");
    }
    if (is_face && !seen_vertices) bad("faces come before vertices");
    // Each scalar property's destination, decided once per element.
    std::vector<Channel> channels(e.properties.size());
    Gathered& gathered = is_vertex ? vertex_attrs : face_attrs;
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const Property& p = e.properties[k];
      if (p.list || !(is_vertex || is_face)) continue;
      if (is_vertex && (p.name == "x" || p.name == "y" || p.name == "z")) {
        channels[k].component = static_cast<uint32_t>(p.name[0] - 'x');
        continue;
      }
      auto it = known.find(p.name);
      std::pair<std::string, uint32_t> dest;
      if (it != known.end() && (is_vertex || it->second.first == "COLOR_0"))
        dest = it->second;
      else
        dest = custom_channel(p.name);
      channels[k].attribute = dest.first;
      channels[k].component = dest.second;
      if (dest.first == "COLOR_0" && is_integer(p.type)) {
        channels[k].integer_colour = true;
        channels[k].colour_scale = p.type == Type::UInt16 ? 65535.0 : 255.0;
      }
      if (!gathered.attributes.count(dest.first)) {
        Attribute a;
        a.name = dest.first;
        a.domain = is_vertex ? DELONE_DOMAIN_VERTEX : DELONE_DOMAIN_FACE;
        a.components = 0;
        // Unsigned integer custom properties (region ids, labels) stay integers.
        a.scalar = dest.first[0] == '_' && is_unsigned(p.type) ? DELONE_SCALAR_UINT32 : DELONE_SCALAR_FLOAT32;
        gathered.attributes[dest.first] = a;
        gathered.order.push_back(dest.first);
      }
      Attribute& a = gathered.attributes[dest.first];
      a.components = std::max(a.components, dest.second + 1);
      if (!is_unsigned(p.type)) a.scalar = DELONE_SCALAR_FLOAT32;
    }
    if (is_vertex) m.positions.reserve(3 * e.count);
    for (auto& [name, a] : gathered.attributes)
      if (name == "COLOR_0") a.components = 4;
    for (long long i = 0; i < e.count; ++i) {
      double xyz[3] = {0, 0, 0};
      polygon.clear();
      bool have_polygon = false;
      std::map<std::string, std::array<double, 4>> values;
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        double value = 0;
        if (p.list) {
          double count = 0;
          if (!reader.read(p.count_type, count)) truncated(e.name, i);
          if (!(count >= 0 && count <= 1e6))
            bad(e.name + " " + std::to_string(i) + " has a list of " + std::to_string(count) + " entries");
          const bool corners = is_face && !have_polygon && p.name.rfind("vertex_ind", 0) == 0;
          for (long long j = 0; j < static_cast<long long>(count); ++j) {
            if (!reader.read(p.type, value)) truncated(e.name, i);
            if (!corners) continue;
            if (!(value >= 0 && value < static_cast<double>(m.vertex_count())))
              bad("face " + std::to_string(i) + " refers to vertex " + number_text(value) +
                  ", but there are " + std::to_string(m.vertex_count()) + " vertices");
            polygon.push_back(static_cast<uint32_t>(value));
          }
          if (corners)
            have_polygon = true;
          else if (i == 0)
            ++skipped_lists;
          continue;
        }
        if (!reader.read(p.type, value)) truncated(e.name, i);
        if (!(is_vertex || is_face)) continue;
        const Channel& c = channels[k];
        if (c.attribute.empty()) {
          xyz[c.component] = value;
          continue;
        }
        auto [slot, added] = values.try_emplace(c.attribute, std::array<double, 4>{0, 0, 0, 1});
        slot->second[c.component] = c.integer_colour ? value / c.colour_scale : value;
      }
      if (is_vertex) {
        for (int k = 0; k < 3; ++k)
          if (!std::isfinite(xyz[k])) bad("vertex " + std::to_string(i) + " has a non-finite coordinate");
        m.positions.insert(m.positions.end(), xyz, xyz + 3);
      }
      size_t copies = 1;
      if (is_face) {
        copies = append_polygon(m.triangles, polygon, m.positions);
        if (!copies) ++short_faces;
      }
      if (is_vertex || is_face)
        for (const std::string& name : gathered.order) {
          Attribute& a = gathered.attributes[name];
          const auto it = values.find(name);
          const std::array<double, 4> v = it == values.end() ? std::array<double, 4>{0, 0, 0, 1} : it->second;
          for (size_t c = 0; c < copies; ++c)
            for (uint32_t k = 0; k < a.components; ++k) {
              if (a.scalar == DELONE_SCALAR_UINT32)
                a.u.push_back(static_cast<uint32_t>(v[k]));
              else
                a.f.push_back(static_cast<float>(v[k]));
            }
        }
    }
  }
  if (!seen_vertices) bad("no vertex element");
  if (m.positions.empty()) fail(DELONE_ERROR_BAD_INPUT, "ply '" + path + "' has no vertices");
  if (skipped_lists) warnings.push_back(std::to_string(skipped_lists) + " list properties skipped");
  if (short_faces)
    warnings.push_back(std::to_string(short_faces) + " faces with fewer than 3 corners skipped");
  for (Gathered* g : {&vertex_attrs, &face_attrs})
    for (const std::string& name : g->order) {
      Attribute& a = g->attributes[name];
      if (a.components < 1 || a.components > 4) continue;
      if (a.scalar == DELONE_SCALAR_UINT32 && a.f.size()) continue;
      m.set(std::move(a));
    }
  return m;
}

namespace {

struct Column {
  const Attribute* attribute;
  std::string name; // the property name; "" for positions
};

void property_lines(std::string& header, const std::vector<Column>& columns) {
  for (const Column& c : columns) {
    const Attribute& a = *c.attribute;
    if (is_colour(a)) {
      header += "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n";
      continue;
    }
    const char* type = a.scalar == DELONE_SCALAR_UINT32 ? "uint" : "float";
    static const char* normal[] = {"nx", "ny", "nz"};
    static const char* uv[] = {"s", "t"};
    for (uint32_t k = 0; k < a.components; ++k) {
      std::string name = c.name == "NORMAL" ? normal[k] : c.name == "TEXCOORD_0" ? uv[k] : c.name;
      if (c.name != "NORMAL" && c.name != "TEXCOORD_0" && a.components > 1) name += "_" + std::to_string(k);
      header += std::string("property ") + type + " " + name + "\n";
    }
  }
}

template <class T> void put(std::string& out, T v) {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  if (std::endian::native == std::endian::big) std::reverse(b, b + sizeof v);
  out.append(b, sizeof v);
}

void values(std::string& out, bool ascii, const std::vector<Column>& columns, size_t i) {
  char buf[64];
  for (const Column& c : columns) {
    const Attribute& a = *c.attribute;
    if (is_colour(a)) {
      for (uint32_t k = 0; k < 4; ++k) {
        const float f = k < a.components ? a.f[a.components * i + k] : 1.0f;
        const auto byte = static_cast<unsigned char>(std::clamp(std::lround(f * 255.0f), 0l, 255l));
        if (ascii)
          out.append(buf, std::snprintf(buf, sizeof buf, " %u", unsigned(byte)));
        else
          out.push_back(static_cast<char>(byte));
      }
      continue;
    }
    for (uint32_t k = 0; k < a.components; ++k) {
      if (a.scalar == DELONE_SCALAR_UINT32) {
        const uint32_t u = a.u[a.components * i + k];
        if (ascii)
          out.append(buf, std::snprintf(buf, sizeof buf, " %u", u));
        else
          put(out, u);
      } else {
        const float f = a.f[a.components * i + k];
        if (ascii)
          out.append(buf, std::snprintf(buf, sizeof buf, " %.9g", f));
        else
          put(out, f);
      }
    }
  }
}

std::vector<Column> columns_of(const MeshData& mesh, delone_domain domain) {
  std::vector<Column> columns;
  for (const Attribute& a : mesh.attributes) {
    if (a.domain != domain) continue;
    if (a.name == "NORMAL" && !(domain == DELONE_DOMAIN_VERTEX && is_float_vector(&a, 3))) continue;
    if (a.name == "TEXCOORD_0" && !(domain == DELONE_DOMAIN_VERTEX && is_float_vector(&a, 2))) continue;
    if (a.name == "COLOR_0" && !is_colour(a)) continue;
    columns.push_back({&a, a.name});
  }
  return columns;
}

} // namespace

void write_ply(const MeshData& mesh, const std::string& path, bool ascii) {
  const std::vector<Column> vertex_columns = columns_of(mesh, DELONE_DOMAIN_VERTEX);
  const std::vector<Column> face_columns = columns_of(mesh, DELONE_DOMAIN_FACE);
  std::string out = std::string("ply\nformat ") + (ascii ? "ascii" : "binary_little_endian") +
                    " 1.0\ncomment written by Delone\nelement vertex " + std::to_string(mesh.vertex_count()) +
                    "\nproperty double x\nproperty double y\nproperty double z\n";
  property_lines(out, vertex_columns);
  if (mesh.triangle_count()) {
    out += "element face " + std::to_string(mesh.triangle_count()) +
           "\nproperty list uchar uint vertex_indices\n";
    property_lines(out, face_columns);
  }
  out += "end_header\n";
  char buf[96];
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    const double* p = &mesh.positions[3 * i];
    if (ascii)
      out.append(buf, std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g", p[0], p[1], p[2]));
    else
      put(out, p[0]), put(out, p[1]), put(out, p[2]);
    values(out, ascii, vertex_columns, i);
    if (ascii) out.push_back('\n');
  }
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    const uint32_t* v = &mesh.triangles[3 * t];
    if (ascii)
      out.append(buf, std::snprintf(buf, sizeof buf, "3 %u %u %u", v[0], v[1], v[2]));
    else
      out.push_back(3), put(out, v[0]), put(out, v[1]), put(out, v[2]);
    values(out, ascii, face_columns, t);
    if (ascii) out.push_back('\n');
  }
  write_file_atomically(path, out);
}

} // namespace delone
