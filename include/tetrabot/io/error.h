// Bad user input: a file or argument the user can fix. The message is one
// line naming the file, the field and the allowed range; the CLI turns it into
// exit code 2. Bugs are assertions, diverging simulations are data
// (sim::Status), never this.
#pragma once

#include <stdexcept>
#include <string>

namespace tetrabot::io {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tetrabot::io
