// libFuzzer target for the parameter validator: the input's first byte picks one of the real
// operations' schemas (from `delone ops --json`, in DELONE_FUZZ_SCHEMAS), the rest is the
// parameter object; a first byte of 255 makes the rest a schema for check_schema, as a
// plugin's schema is checked at load. Refusals are delone::Error; anything else is a finding.
#include "parameter_schema.hpp"

#include <delone_formats/error.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <vector>

namespace {

std::vector<nlohmann::json> schemas;

} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* path = std::getenv("DELONE_FUZZ_SCHEMAS");
  std::ifstream in(path ? path : "");
  const nlohmann::json ops = nlohmann::json::parse(in, nullptr, false);
  if (!ops.is_array() || ops.empty()) {
    std::fprintf(stderr, "set DELONE_FUZZ_SCHEMAS to the output of `delone ops --json`\n");
    std::abort();
  }
  for (const auto& op : ops)
    schemas.push_back(op.at("schema"));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const nlohmann::json doc = nlohmann::json::parse(data + 1, data + size, nullptr, false);
  if (doc.is_discarded()) return 0;
  try {
    if (data[0] == 255) {
      delone::check_schema(doc, "fuzz.op");
      delone::validate_params(doc, nlohmann::json::object(), "fuzz.op");
    } else {
      const nlohmann::json normalized = delone::validate_params(schemas[data[0] % schemas.size()], doc, "fuzz.op");
      if (!normalized.is_object()) std::abort();
    }
  } catch (const delone::Error&) {
  }
  return 0;
}
