// libFuzzer harness of the experiment reader (fuzz/readers.h: the contract).
#include "fuzz/readers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return tetrabot::fuzz::CheckContract("experiment", data, size);
}
