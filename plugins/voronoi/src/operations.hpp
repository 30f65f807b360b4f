// The voronoi plugin's operations.
#pragma once

#include <delone/plugin.h>

namespace delone::voronoi {
extern const delone_services* services;
extern const delone_operation_desc diagram_operation;
extern const delone_operation_desc fit_embedding_operation;
} // namespace delone::voronoi
