// Test helper: the message of the io::InputError a callable throws.
#pragma once

#include <string>

#include "tetrabot/io/error.h"

namespace tetrabot::testing {

// The InputError message thrown by f(), or "" if f() throws none.
template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace tetrabot::testing
