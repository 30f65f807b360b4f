#include "commands.hpp"

#include "cli_parameters.hpp"
#include "exit_codes.hpp"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <unistd.h>

namespace delone::cli {

namespace {

int report_error(const std::string& message, int code) {
  std::fprintf(stderr, "delone: error: %s\n", message.c_str());
  return code;
}

} // namespace

bool write_text_atomically(const std::string& path, const std::string& text, std::string& error) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      error = "cannot write '" + path + "': " + std::strerror(errno);
      return false;
    }
    out << text;
    out.close();
    if (!out) {
      error = "cannot write '" + path + "'";
      std::remove(tmp.c_str());
      return false;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    error = "cannot write '" + path + "': " + std::strerror(errno);
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

int command_ops(const Engine& engine, bool json) {
  const auto ops = engine.operations();
  if (json) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& op : ops)
      out.push_back({{"id", op.id},
                     {"title", op.title},
                     {"description", op.description},
                     {"plugin", op.plugin},
                     {"concurrent", bool(op.flags & DELONE_OP_CONCURRENT)},
                     {"produces_mesh", bool(op.flags & DELONE_OP_PRODUCES_MESH)},
                     {"needs_triangles", bool(op.flags & DELONE_OP_NEEDS_TRIANGLES)},
                     {"min_inputs", op.min_inputs},
                     {"max_inputs", op.max_inputs},
                     {"schema", nlohmann::json::parse(op.schema_json)}});
    std::cout << out.dump(2) << "\n";
    return kOk;
  }
  if (ops.empty()) {
    std::fprintf(stderr, "delone: no operations: no plugin was loaded.\n%s", engine.load_log().c_str());
    return kPlugin;
  }
  for (const auto& op : ops)
    std::printf("%-22s %s\n", op.id.c_str(), op.title.c_str());
  return kOk;
}

int command_help(const Engine& engine, const std::string& op) {
  try {
    const OperationInfo info = engine.operation(op);
    std::cout << help_from_schema(info.id, info.title, info.description,
                                  nlohmann::json::parse(info.schema_json));
    std::cout << "\nInputs: " << info.min_inputs;
    if (info.max_inputs != info.min_inputs) std::cout << " to " << info.max_inputs;
    std::cout << " mesh(es) (-i)" << ((info.flags & DELONE_OP_PRODUCES_MESH) ? "; writes a mesh (-o)" : "")
              << "\n";
    return kOk;
  } catch (const Exception& e) {
    return report_error(e.what(), kUsage);
  }
}

int command_run(const Engine& engine, const RunArgs& args, Job& job) {
  OperationInfo info;
  try {
    info = engine.operation(args.op);
  } catch (const Exception& e) {
    return report_error(e.what(), kUsage);
  }
  nlohmann::json params;
  try {
    params = parameters_from_cli(nlohmann::json::parse(info.schema_json), args.params_file, args.sets,
                                 args.params_json);
    engine.validate(args.op, params.dump());
  } catch (const std::exception& e) {
    return report_error(e.what(), kUsage);
  }
  const bool produces = info.flags & DELONE_OP_PRODUCES_MESH;
  if (produces && args.output.empty())
    return report_error("'" + args.op + "' writes a mesh: give -o OUTPUT", kUsage);
  if (!produces && !args.output.empty())
    return report_error("'" + args.op + "' produces a report, not a mesh: use --report FILE instead of -o",
                        kUsage);
  if (args.inputs.size() < info.min_inputs || args.inputs.size() > info.max_inputs)
    return report_error(
        "'" + args.op + "' takes " + std::to_string(info.min_inputs) +
            (info.max_inputs != info.min_inputs ? " to " + std::to_string(info.max_inputs) : "") +
            " input(s) (-i), got " + std::to_string(args.inputs.size()),
        kUsage);

  std::vector<Mesh> meshes;
  try {
    for (const auto& in : args.inputs)
      meshes.push_back(Mesh::read(in));
  } catch (const Exception& e) {
    return report_error(e.what(), exit_code_for(e.status()));
  }
  std::vector<const Mesh*> inputs;
  for (const Mesh& m : meshes)
    inputs.push_back(&m);

  ProgressDisplay display(args.progress);
  RunResult r = engine.run(
      args.op, params.dump(), inputs,
      [&](double f, const char* stage) {
        display.update(f, stage);
        return false; // cancellation comes through the job (Ctrl-C)
      },
      [&](delone_log_level level, const char* msg) { display.log(level, msg); }, &job);
  display.finish(r.status, r.message);

  int code = exit_code_for(r.status);
  if (r.status == DELONE_OK && r.has_output) {
    try {
      r.output.write(args.output, args.output_format.empty() ? nullptr : args.output_format.c_str(),
                     (args.ascii ? DELONE_IO_ASCII : 0u) | (args.embed ? DELONE_IO_EMBED : 0u));
    } catch (const Exception& e) {
      report_error(e.what(), kOutput);
      code = exit_code_for(e.status(), true);
    }
  }
  if (!args.report_file.empty()) {
    std::string err;
    if (!write_text_atomically(args.report_file, r.report_json + "\n", err)) {
      report_error(err, kOutput);
      if (code == kOk) code = kOutput;
    }
  } else if (!r.report_json.empty()) {
    std::cout << r.report_json << "\n";
  }
  if (r.status != DELONE_OK) report_error(r.message, code);
  return code;
}

int command_convert(const std::string& in, const std::string& out, bool ascii, bool embed, bool keep_local) {
  Mesh m{nullptr};
  try {
    m = Mesh::read(in, nullptr, keep_local ? DELONE_IO_KEEP_LOCAL : 0u);
  } catch (const Exception& e) {
    return report_error(e.what(), exit_code_for(e.status()));
  }
  try {
    m.write(out, nullptr, (ascii ? DELONE_IO_ASCII : 0u) | (embed ? DELONE_IO_EMBED : 0u));
  } catch (const Exception& e) {
    return report_error(e.what(), e.status() == DELONE_ERROR_UNSUPPORTED ? kUsage : kOutput);
  }
  std::printf("%s -> %s: %zu vertices, %zu triangles\n", in.c_str(), out.c_str(), m.vertex_count(),
              m.triangle_count());
  return kOk;
}

int command_info(const Engine& engine, const std::string& file, bool json) {
  Mesh m{nullptr};
  try {
    m = Mesh::read(file);
  } catch (const Exception& e) {
    return report_error(e.what(), exit_code_for(e.status()));
  }
  nlohmann::json j;
  j["file"] = file;
  j["vertices"] = m.vertex_count();
  j["triangles"] = m.triangle_count();
  j["kind"] = m.triangle_count() ? "triangle mesh" : "point set";
  const auto pos = m.positions();
  if (pos.size() < 3) return report_error("'" + file + "' has no vertices", kBadInput);
  double lo[3] = {pos[0], pos[1], pos[2]}, hi[3] = {pos[0], pos[1], pos[2]};
  for (size_t i = 0; i < pos.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], pos[i]);
    hi[i % 3] = std::max(hi[i % 3], pos[i]);
  }
  j["bbox"] = {{"min", {lo[0], lo[1], lo[2]}}, {"max", {hi[0], hi[1], hi[2]}}};
  nlohmann::json attrs = nlohmann::json::array();
  for (const auto& a : m.attributes())
    attrs.push_back({{"name", a.name},
                     {"domain", a.domain == DELONE_DOMAIN_VERTEX ? "vertex" : "face"},
                     {"type", a.scalar == DELONE_SCALAR_FLOAT32 ? "float" : "uint32"},
                     {"components", a.components}});
  j["attributes"] = attrs;
  if (m.triangle_count()) {
    RunResult r = engine.run("measure.quality", "{}", {&m});
    if (r.status == DELONE_OK) {
      const auto rep = nlohmann::json::parse(r.report_json);
      j["quality"] = rep.value("quality", nlohmann::json::object());
      j["topology"] = rep.value("topology", nlohmann::json::object());
    } else {
      j["quality"] = r.message;
    }
  }
  if (json) {
    std::cout << j.dump(2) << "\n";
    return kOk;
  }
  std::printf("%s: %s, %zu vertices, %zu triangles\n", file.c_str(), j["kind"].get<std::string>().c_str(),
              m.vertex_count(), m.triangle_count());
  std::printf("  bbox      [%g %g %g] .. [%g %g %g]\n", lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
  for (const auto& a : attrs)
    std::printf("  attribute %s (%s, %s x%d)\n", a["name"].get<std::string>().c_str(),
                a["domain"].get<std::string>().c_str(), a["type"].get<std::string>().c_str(),
                a["components"].get<int>());
  const auto topology = j.find("topology");
  const auto quality = j.find("quality");
  if (topology != j.end() && topology->is_object() && quality != j.end() && quality->is_object()) {
    const nlohmann::json& t = *topology;
    const nlohmann::json& q = *quality;
    // Genus and volume exist only for closed (or at least manifold) meshes: say why when absent.
    const nlohmann::json genus = t.value("genus", nlohmann::json());
    const nlohmann::json volume = q.value("volume", nlohmann::json());
    const bool manifold = t.value("manifold", false), closed = t.value("closed", false);
    const std::string genus_text = genus.is_number() ? genus.dump() : "undefined (not a manifold)";
    const std::string volume_text = volume.is_number()   ? volume.dump()
                                    : closed && manifold ? "undefined (inconsistent winding)"
                                                         : "undefined (not closed)";
    std::printf("  topology  %s, %s, %ld component(s), %ld boundary loop(s), genus %s, euler %ld\n",
                manifold ? "manifold" : "NON-MANIFOLD", closed ? "closed" : "open", t.value("components", 0L),
                t.value("boundary_loops", 0L), genus_text.c_str(), t.value("euler_characteristic", 0L));
    if (!manifold)
      std::printf(
          "            %ld non-manifold edge(s), %ld non-manifold vertex(es); mesh.repair fixes them\n",
          t.value("non_manifold_edges", 0L), t.value("non_manifold_vertices", 0L));
    std::printf("  angles    min %.2f, max %.2f degrees; area %g; volume %s\n", q.value("min_angle", 0.0),
                q.value("max_angle", 0.0), q.value("area", 0.0), volume_text.c_str());
  } else if (quality != j.end() && quality->is_string()) {
    std::printf("  quality   not measured: %s\n", quality->get<std::string>().c_str());
  }
  return kOk;
}

} // namespace delone::cli
