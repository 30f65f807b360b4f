// The normals plugin's operations.
#pragma once

#include <delone/plugin.h>

namespace delone::normals {

extern const delone_services* services;
extern const delone_operation_desc estimate_operation;

} // namespace delone::normals
