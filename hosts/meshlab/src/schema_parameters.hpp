// An operation's JSON Schema as MeshLab parameters, and MeshLab's values back as the operation's
// parameter object, so that every engine operation is a MeshLab filter with no code of its own.
//
//   integer -> RichInt (clamped to int)      number -> RichFloat
//   boolean -> RichBool                      string with enum -> RichEnum (the value's index)
//   string -> RichString                     array of 3 numbers -> RichPoint3f
//   other arrays -> RichString holding JSON  "x-unit": "diagonal" or "length" -> RichAbsPerc
//
// "x-unit": "diagonal" marks a number given as a fraction of the input's bounding-box diagonal;
// MeshLab shows it in model units and as a percentage of the diagonal (RichAbsPerc) and sends the
// fraction back. "x-unit": "length" marks a number in model units, shown the same way.
#pragma once

#include <nlohmann/json.hpp>

class RichParameterList;

namespace delone_meshlab {

// `diagonal` is the current mesh's bounding-box diagonal (1 when there is no mesh, so a
// diagonal-relative value then reads as the fraction itself).
void add_schema_parameters(const nlohmann::json& schema, double diagonal, RichParameterList& out);

// Only values that differ from the schema's default are returned (MeshLab's parameters are
// single-precision and its scripts keep 6 digits: a default that went through either stays the
// schema's exact default).
// Throws std::invalid_argument naming the parameter when a value cannot be what the schema asks
// (a script giving a string for a number, an array that is not JSON).
nlohmann::json schema_parameter_values(const nlohmann::json& schema, double diagonal,
                                       const RichParameterList& values);

} // namespace delone_meshlab
