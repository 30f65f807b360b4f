#include "error_state.hpp"

#include <cstdlib>

namespace delone {
namespace {
thread_local std::string last_error;
}

delone_status set_last_error(delone_status status, const std::string& message) {
  last_error = message;
  return status;
}

} // namespace delone

extern "C" {

DELONE_API const char* delone_last_error(void) {
  return delone::last_error.c_str();
}

DELONE_API const char* delone_status_name(delone_status status) {
  switch (status) {
  case DELONE_OK:
    return "ok";
  case DELONE_ERROR_INVALID_ARGUMENT:
    return "invalid argument";
  case DELONE_ERROR_BAD_INPUT:
    return "bad input";
  case DELONE_ERROR_NOT_FOUND:
    return "not found";
  case DELONE_ERROR_UNSUPPORTED:
    return "unsupported";
  case DELONE_ERROR_IO:
    return "i/o error";
  case DELONE_ERROR_ABI_MISMATCH:
    return "ABI mismatch";
  case DELONE_ERROR_OPERATION_FAILED:
    return "operation failed";
  case DELONE_ERROR_CANCELLED:
    return "cancelled";
  case DELONE_ERROR_OUT_OF_MEMORY:
    return "out of memory";
  case DELONE_ERROR_INTERNAL:
    return "internal error";
  }
  return "unknown status";
}

DELONE_API uint32_t delone_abi_version(void) {
  return DELONE_ABI_VERSION;
}

DELONE_API void delone_free(void* pointer) {
  std::free(pointer);
}

} // extern "C"
