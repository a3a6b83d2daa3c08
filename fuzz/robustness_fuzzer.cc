// libFuzzer harness of the robustness reader (fuzz/readers.h: the contract).
#include "fuzz/readers.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return tetrabot::fuzz::CheckContract("robustness", data, size);
}
