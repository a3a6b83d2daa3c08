// One table of names per enum (algorithm, stop reason, experiment kind,
// episode status, ...): the spellings that config files, checkpoints, result
// files and the command line use, so that each is written once. An enum's
// values are 0, 1, ..., N - 1, in the order of its table.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace tetrabot {

template <class E, std::size_t N>
struct NameTable {
  std::array<const char*, N> names;

  // The name of `e`; "?" for a value outside the enum (a bug).
  constexpr const char* operator()(E e) const {
    const auto i = static_cast<std::size_t>(e);
    return i < N ? names[i] : "?";
  }
  // The value named `name` exactly, or nullopt.
  constexpr std::optional<E> Parse(std::string_view name) const {
    for (std::size_t i = 0; i < N; ++i) {
      if (name == names[i]) return static_cast<E>(i);
    }
    return std::nullopt;
  }
  // "a, b, c": for messages that list what is allowed.
  std::string List() const {
    std::string out;
    for (const char* n : names) out += (out.empty() ? "" : ", ") + std::string(n);
    return out;
  }
  static constexpr std::size_t size() { return N; }
};

}  // namespace tetrabot
