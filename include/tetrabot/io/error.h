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
  // A line break in `message` (from the file's own text that the message
  // quotes: a key, a value, YAML's parser's words) is written as \n or \r, so
  // that the message stays one line.
  explicit InputError(const std::string& message) : std::runtime_error(OneLine(message)) {}
  explicit InputError(const char* message) : InputError(std::string(message)) {}

 private:
  static std::string OneLine(const std::string& message) {
    std::string line;
    line.reserve(message.size());
    for (const char c : message) {
      if (c == '\n') {
        line += "\\n";
      } else if (c == '\r') {
        line += "\\r";
      } else {
        line += c;
      }
    }
    return line;
  }
};

}  // namespace tetrabot::io
