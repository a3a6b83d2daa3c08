// The file readers under fuzzing (fuzz/NAME_fuzzer.cc) and the contract each
// is held to: given any bytes, a reader returns a value or throws
// io::InputError whose message is one line. Any other exception, or a
// message of several lines, is a bug. Where the value can be written back,
// the written text must read again without any error (the round trip).
// Shared by the harnesses and by tests/io/fuzz_regression_test.cc, which
// replays fuzz/regressions/NAME/* in the normal build.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace tetrabot::fuzz {

// A value that read but whose written text did not read back: a bug.
class RoundTripError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// The names of the readers, one per harness and regression folder:
// robot_spec, evolve_config, experiment, conditions, controller, replay,
// checkpoint, run_result, experiment_result, robustness.
const std::vector<std::string>& ReaderNames();

// Reads `text` with the reader `name` (and writes back and reads again,
// where the reader's value has a writer). Throws what the reader throws, and
// RoundTripError. Throws std::invalid_argument for an unknown name.
void Read(const std::string& name, const std::string& text);

// The harnesses' body: Read, then abort() (so that libFuzzer records the
// input) with the exception's type and message on stderr when it breaks the
// contract. Returns 0.
int CheckContract(const std::string& name, const uint8_t* data, size_t size);

}  // namespace tetrabot::fuzz
