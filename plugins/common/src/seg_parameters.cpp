#include <delone_common/seg_parameters.hpp>

#include <delone_common/vertex_normals.hpp>

#include <stdexcept>

namespace delone {

std::string with_seg_parameters(const std::string& schema) {
  nlohmann::json s = nlohmann::json::parse(schema);
  const nlohmann::json seg = nlohmann::json::parse(R"({
    "seg_attributes": {"type": "array", "items": {"type": "string"}, "default": ["NORMAL"],
      "title": "SEG embedding attributes",
      "description": "metric seg: attributes after the position in x(p) = (p, w1 f1(p), ...): NORMAL, TEXCOORD_0, COLOR_0, _SEG (fitted) or a float '_' one."},
    "seg_weights": {"type": "array", "items": {"type": "number", "minimum": 0}, "default": [],
      "title": "SEG weights",
      "description": "metric seg: each attribute's weight over the diagonal (_SEG's in model units), one each or one for all; empty: 0.05 each (1 for _SEG)."},
    "seg_position_scale": {"type": "number", "default": 1, "minimum": 0, "maximum": 1000,
      "title": "SEG position scale", "description": "metric = seg: the factor on the position coordinates."},
    "seg_scaling": {"type": "string", "enum": ["linear", "log", "table"], "default": "linear",
      "title": "SEG scaling", "description": "metric = seg: d(r) = a r; log: a ln(b r + 1); table: seg_table's samples (checked: d(0) = 0, d' >= 0, d(r) / r non-increasing)."},
    "seg_a": {"type": "number", "default": 1, "exclusiveMinimum": 0, "maximum": 1000000, "title": "SEG scaling a",
      "description": "metric = seg: a in a r or a ln(b r + 1)."},
    "seg_b": {"type": "number", "default": 1, "exclusiveMinimum": 0, "maximum": 1000000, "title": "SEG scaling b",
      "description": "metric = seg, scaling = log: b in a ln(b r + 1), per model unit."},
    "seg_table": {"type": "array", "items": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
      "default": [], "title": "SEG scaling table",
      "description": "metric = seg, scaling = table: [r, d(r)] samples with increasing r (model units), linear between them, constant after the last."}
  })");
  for (const auto& [k, v] : seg.items())
    s["properties"][k] = v;
  return s.dump();
}

SegSetup seg_setup(const Host& host, delone_mesh input, const RepairedMesh& repaired, const nlohmann::json& p,
                   const std::string& op) {
  const SurfaceMesh& mesh = repaired.mesh;
  const std::vector<std::string> names = p.at("seg_attributes").get<std::vector<std::string>>();
  std::vector<double> weights = p.at("seg_weights").get<std::vector<double>>();
  // _SEG and _SEG_<k> hold a fitted embedding's own coordinates (voronoi.fit_embedding): their
  // weight is absolute (1: as fitted); every other channel's is relative to the diagonal.
  auto fitted = [](const std::string& name) { return name == "_SEG" || name.rfind("_SEG_", 0) == 0; };
  if (weights.empty())
    for (const std::string& name : names)
      weights.push_back(fitted(name) ? 1.0 : 0.05);
  if (weights.size() == 1 && names.size() > 1) weights.assign(names.size(), weights[0]);
  if (weights.size() != names.size())
    throw PluginError(DELONE_ERROR_INVALID_ARGUMENT,
                      op + ": seg_weights has " + std::to_string(weights.size()) + " weights for " +
                          std::to_string(names.size()) + " seg_attributes (give one each, or one for all)");
  const double diagonal = mesh.diagonal();
  std::vector<EmbeddingChannel> channels;
  const size_t nv = mesh.vertex_count();
  for (size_t i = 0; i < names.size(); ++i) {
    EmbeddingChannel c;
    c.name = names[i];
    c.weight = fitted(c.name) ? weights[i] : weights[i] * diagonal;
    if (c.name == "NORMAL") {
      const std::vector<double> n = unsplit_vertex_normals(mesh, NormalWeighting::Angle);
      c.components = 3;
      c.values.assign(n.begin(), n.end());
    } else {
      delone_attribute_info info{};
      info.struct_size = sizeof info;
      if (host.services().mesh_find_attribute(input, c.name.c_str(), DELONE_DOMAIN_VERTEX, &info) !=
          DELONE_OK)
        throw PluginError(DELONE_ERROR_BAD_INPUT, op + ": seg_attributes names '" + c.name +
                                                      "', which the input has not as a vertex attribute");
      if (info.scalar != DELONE_SCALAR_FLOAT32)
        throw PluginError(DELONE_ERROR_BAD_INPUT, op + ": vertex attribute '" + c.name +
                                                      "' is not float; an embedding needs float coordinates");
      const std::vector<float> values =
          host.read_float_attribute(input, c.name.c_str(), DELONE_DOMAIN_VERTEX, info.components);
      c.components = info.components;
      c.values.assign(nv * c.components, 0.0f);
      for (size_t v = 0; v < nv; ++v) {
        const uint32_t s = v < repaired.vertex_source.size() ? repaired.vertex_source[v] : kNoSource;
        if (s == kNoSource || size_t(s) * c.components >= values.size()) continue;
        for (uint32_t k = 0; k < c.components; ++k)
          c.values[v * c.components + k] = values[size_t(s) * c.components + k];
      }
    }
    channels.push_back(std::move(c));
  }
  SegSetup setup;
  setup.embedding = attribute_embedding(mesh, p.at("seg_position_scale").get<double>(), channels);

  const std::string kind = p.at("seg_scaling");
  SegScaling& s = setup.scaling;
  s.kind = kind == "log"     ? SegScaling::Kind::Log
           : kind == "table" ? SegScaling::Kind::Table
                             : SegScaling::Kind::Linear;
  s.a = p.at("seg_a");
  s.b = p.at("seg_b");
  for (const auto& row : p.at("seg_table"))
    s.table.emplace_back(row.at(0).get<double>(), row.at(1).get<double>());
  try {
    check_scaling(s);
  } catch (const std::invalid_argument& e) {
    throw PluginError(DELONE_ERROR_INVALID_ARGUMENT, op + ": " + e.what());
  }
  nlohmann::json ch = nlohmann::json::array();
  for (size_t i = 0; i < channels.size(); ++i)
    ch.push_back(
        {{"attribute", channels[i].name}, {"components", channels[i].components}, {"weight", weights[i]}});
  setup.report = {{"dimension", setup.embedding.dimension}, {"channels", ch}, {"scaling", kind}};
  return setup;
}

} // namespace delone
