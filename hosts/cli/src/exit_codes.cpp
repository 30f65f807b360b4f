#include "exit_codes.hpp"

namespace delone::cli {

int exit_code_for(delone_status status, bool writing_output) {
  switch (status) {
  case DELONE_OK:
    return kOk;
  case DELONE_ERROR_INVALID_ARGUMENT:
    return kUsage;
  case DELONE_ERROR_BAD_INPUT:
  case DELONE_ERROR_NOT_FOUND:
  case DELONE_ERROR_UNSUPPORTED:
    return writing_output ? kOutput : kBadInput;
  case DELONE_ERROR_IO:
    return writing_output ? kOutput : kBadInput;
  case DELONE_ERROR_ABI_MISMATCH:
    return kPlugin;
  case DELONE_ERROR_OPERATION_FAILED:
  case DELONE_ERROR_OUT_OF_MEMORY:
    return kFailed;
  case DELONE_ERROR_CANCELLED:
    return kCancelled;
  case DELONE_ERROR_INTERNAL:
    return kInternal;
  }
  return kInternal;
}

} // namespace delone::cli
