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

// A file the program could not write, or a run directory that went away
// while it ran (a full disk, a size limit, a read-only or deleted
// directory): the environment's fault, not the input's. The message is one
// line, "PATH: cannot write: REASON"; the CLI turns it into exit code 4.
// Whatever was written before is intact (writes are atomic), so the run
// resumes once the fault is gone.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tetrabot::io
