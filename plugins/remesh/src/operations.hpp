// The remesh plugin's operations.
#pragma once

#include <delone/plugin.h>

namespace delone::remesh {
extern const delone_services* services;
extern const delone_operation_desc enet_operation;
} // namespace delone::remesh
