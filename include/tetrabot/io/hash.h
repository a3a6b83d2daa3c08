// FNV-1a, 64 bits: the project's one non-cryptographic hash (identities of
// condition sets, checksums of checkpoints). Not a defence against a forger,
// only against a file edited or damaged by accident.
#pragma once

#include <cstdint>
#include <string_view>

namespace tetrabot::io {

class Fnv1a64 {
 public:
  // one byte
  void Add(std::uint8_t byte) {
    h_ ^= byte;
    h_ *= 0x100000001b3ull;
  }
  // the eight bytes of `x`, least significant first (the same on every host)
  void Add64(std::uint64_t x) {
    for (int b = 0; b < 8; ++b) Add(static_cast<std::uint8_t>((x >> (8 * b)) & 0xff));
  }
  void Add(std::string_view bytes) {
    for (const char c : bytes) Add(static_cast<std::uint8_t>(c));
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ull;  // the offset basis
};

inline std::uint64_t Fnv1a64Of(std::string_view bytes) {
  Fnv1a64 h;
  h.Add(bytes);
  return h.value();
}

}  // namespace tetrabot::io
