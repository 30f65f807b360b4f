// Structs that grow at the end (delone.h's versioning rule): a caller's struct_size says how
// many bytes of it exist. Read: at least the 1.0 size, the bytes it has copied over a
// defaulted struct (fields newer than the caller keep their defaults; fields newer than this
// engine are not read). Written: only the caller's bytes, so an older caller's smaller struct
// is never overrun.
#pragma once

#include "error_state.hpp"

#include <algorithm>
#include <cstring>
#include <string>

namespace delone {

template <class T> void check_struct_size(uint32_t struct_size, size_t min_size, const char* name) {
  if (struct_size < min_size)
    fail(DELONE_ERROR_INVALID_ARGUMENT, std::string(name) + ".struct_size is " + std::to_string(struct_size) +
                                            ", below its 1.0 size " + std::to_string(min_size) +
                                            " (set it to sizeof(" + name + "))");
}

// `defaults` for the fields the caller's struct does not have.
template <class T> T read_versioned(const T& in, const T& defaults, size_t min_size, const char* name) {
  check_struct_size<T>(in.struct_size, min_size, name);
  T out = defaults;
  std::memcpy(static_cast<void*>(&out), &in, std::min<size_t>(in.struct_size, sizeof(T)));
  return out;
}

template <class T> void write_versioned(T* out, const T& value, size_t min_size, const char* name) {
  check_struct_size<T>(out->struct_size, min_size, name);
  const uint32_t caller_size = out->struct_size;
  std::memcpy(static_cast<void*>(out), &value, std::min<size_t>(caller_size, sizeof(T)));
  out->struct_size = caller_size;
}

} // namespace delone
