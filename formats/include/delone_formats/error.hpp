// Typed errors used inside Delone's C++ code; converted to delone_status at every C boundary.
#pragma once

#include <delone/delone.h>

#include <stdexcept>
#include <string>

namespace delone {

class Error : public std::runtime_error {
public:
  Error(delone_status status, const std::string& message) : std::runtime_error(message), status_(status) {}
  delone_status status() const noexcept { return status_; }

private:
  delone_status status_;
};

[[noreturn]] inline void fail(delone_status status, const std::string& message) {
  throw Error(status, message);
}

} // namespace delone
