// The measure plugin's operations (each defined in its own file).
#pragma once

#include <delone/plugin.h>

namespace delone::measure {

extern const delone_services* services;

extern const delone_operation_desc hausdorff_operation;
extern const delone_operation_desc quality_operation;

} // namespace delone::measure
