#include "schema_parameters.hpp"

#include <common/filter_parameter/rich_parameter_list.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <stdexcept>
#include <string>

namespace delone_meshlab {
namespace {

using json = nlohmann::json;

QString q(const std::string& s) {
  return QString::fromStdString(s);
}

bool is_point3(const json& p) {
  return p.value("minItems", 0) == 3 && p.value("maxItems", 0) == 3 && p.contains("items") &&
         p["items"].value("type", "") == "number";
}

std::string unit_of(const json& p) {
  return p.value("x-unit", "");
}

// The scale between what MeshLab shows and what the engine takes.
double scale_of(const json& p, double diagonal) {
  return unit_of(p) == "diagonal" ? diagonal : 1.0;
}

[[noreturn]] void bad(const std::string& key, const std::string& what) {
  throw std::invalid_argument("parameter '" + key + "': " + what);
}

} // namespace

void add_schema_parameters(const json& schema, double diagonal, RichParameterList& out) {
  if (!(diagonal > 0) || !std::isfinite(diagonal)) diagonal = 1.0;
  const json props = schema.value("properties", json::object());
  for (const auto& item : props.items()) {
    const std::string& key = item.key();
    const json& p = item.value();
    const std::string type = p.value("type", "");
    const QString name = q(key), title = q(p.value("title", key)), help = q(p.value("description", ""));
    const json def = p.value("default", json());
    if (type == "boolean") {
      out.addParam(RichBool(name, def.is_boolean() && def.get<bool>(), title, help));
    } else if (type == "integer") {
      const double d = def.is_number() ? def.get<double>() : 0.0;
      out.addParam(RichInt(name, int(std::min(double(INT_MAX), std::max(double(INT_MIN), d))), title, help));
    } else if (type == "number") {
      const double d = def.is_number() ? def.get<double>() : 0.0;
      if (!unit_of(p).empty()) {
        const double s = scale_of(p, diagonal);
        const double hi =
            p.contains("maximum") ? std::min(p["maximum"].get<double>() * s, diagonal) : diagonal;
        out.addParam(RichAbsPerc(name, float(d * s), 0.0f, float(std::max(hi, d * s)), title, help));
      } else {
        out.addParam(RichFloat(name, float(d), title, help));
      }
    } else if (type == "string" && p.contains("enum")) {
      QStringList values;
      int index = 0;
      for (const json& e : p["enum"]) {
        if (def.is_string() && e == def) index = values.size();
        values << q(e.get<std::string>());
      }
      out.addParam(RichEnum(name, index, values, title, help));
    } else if (type == "string") {
      out.addParam(RichString(name, q(def.is_string() ? def.get<std::string>() : ""), title, help));
    } else if (type == "array" && is_point3(p)) {
      vcg::Point3f v(0, 0, 0);
      if (def.is_array() && def.size() == 3)
        for (int k = 0; k < 3; ++k)
          v[k] = def[k].get<float>();
      out.addParam(RichPoint3f(name, v, title, help));
    } else {
      out.addParam(RichString(name, q(def.is_null() ? std::string() : def.dump()), title, help + " (JSON)"));
    }
  }
}

json schema_parameter_values(const json& schema, double diagonal, const RichParameterList& values) {
  if (!(diagonal > 0) || !std::isfinite(diagonal)) diagonal = 1.0;
  json params = json::object();
  const json props = schema.value("properties", json::object());
  for (const auto& item : props.items()) {
    const std::string& key = item.key();
    const json& p = item.value();
    const QString name = q(key);
    if (!values.hasParameter(name)) continue;
    const Value& v = values.getParameterByName(name).value();
    const std::string type = p.value("type", "");
    const json def = p.value("default", json());
    json value;
    if (type == "boolean") {
      if (!v.isBool()) bad(key, "expected a boolean (RichBool)");
      value = v.getBool();
    } else if (type == "integer") {
      if (!v.isInt() || v.isEnum()) bad(key, "expected an integer (RichInt)");
      value = v.getInt();
    } else if (type == "number") {
      if (!v.isFloat()) bad(key, "expected a number (RichFloat or RichAbsPerc)");
      const float shown = v.isAbsPerc() ? v.getAbsPerc() : v.getFloat();
      const double s = scale_of(p, diagonal);
      // MeshLab holds floats and writes them to scripts with 6 significant digits: a value that
      // close to the default is the default (sent exactly), anything else is the user's.
      if (def.is_number()) {
        const double d = def.get<double>() * s;
        if (std::fabs(double(shown) - d) <= 1e-5 * std::fabs(d)) continue;
      }
      value = double(shown) / s;
    } else if (type == "string" && p.contains("enum")) {
      if (!v.isEnum()) bad(key, "expected one of the listed values (RichEnum)");
      const int i = v.getEnum();
      if (i < 0 || size_t(i) >= p["enum"].size())
        bad(key, "choice " + std::to_string(i) + " is not one of the " + std::to_string(p["enum"].size()) +
                     " listed");
      value = p["enum"][size_t(i)];
    } else if (type == "string") {
      if (!v.isString()) bad(key, "expected text (RichString)");
      value = v.getString().toStdString();
    } else if (type == "array" && is_point3(p)) {
      if (!v.isPoint3f()) bad(key, "expected a point (RichPoint3f)");
      const vcg::Point3f x = v.getPoint3f();
      if (def.is_array() && def.size() == 3 && x[0] == def[0].get<float>() && x[1] == def[1].get<float>() &&
          x[2] == def[2].get<float>())
        continue;
      value = json::array({double(x[0]), double(x[1]), double(x[2])});
    } else {
      if (!v.isString()) bad(key, "expected JSON text (RichString)");
      const std::string text = v.getString().toStdString();
      if (text.empty()) continue;
      value = json::parse(text, nullptr, false);
      if (value.is_discarded()) bad(key, "'" + text + "' is not JSON");
    }
    if (value == def) continue;
    params[key] = value;
  }
  return params;
}

} // namespace delone_meshlab
