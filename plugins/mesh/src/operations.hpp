// The mesh plugin's operations (each defined in its own file).
#pragma once

#include <delone/plugin.h>

namespace delone::mesh {

extern const delone_services* services;

extern const delone_operation_desc repair_operation;

} // namespace delone::mesh
