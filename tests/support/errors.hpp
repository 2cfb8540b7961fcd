#pragma once
// The message of the InputError a call throws, for tests of error messages.

#include <functional>
#include <string>

#include "reachcast/core/error.hpp"

namespace reachcast::testing {

/// What f's InputError says, or "(no InputError)" if it throws none.
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace reachcast::testing
