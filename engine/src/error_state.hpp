// Thread-local last error and the catch-all that guards every exported function.
#pragma once

#include <delone/delone.h>
#include <delone_formats/error.hpp>

#include <new>
#include <string>

namespace delone {

delone_status set_last_error(delone_status status, const std::string& message);

// Runs `body`; any exception becomes a status with its message stored as the last error.
template <class Body> delone_status guarded(Body&& body) noexcept {
  try {
    body();
    return DELONE_OK;
  } catch (const Error& e) {
    return set_last_error(e.status(), e.what());
  } catch (const std::bad_alloc&) {
    return set_last_error(DELONE_ERROR_OUT_OF_MEMORY, "out of memory");
  } catch (const std::exception& e) {
    return set_last_error(DELONE_ERROR_INTERNAL, std::string("internal error: ") + e.what());
  } catch (...) {
    return set_last_error(DELONE_ERROR_INTERNAL, "internal error: unknown exception");
  }
}

} // namespace delone
