// Numbers as text for files read back later: the shortest decimal form that
// reads back to the same double (std::to_chars), so files round-trip exactly.
#pragma once

#include <charconv>
#include <string>

namespace tetrabot::io {

inline void AppendShortest(std::string& out, double x) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, res.ptr);
}

inline std::string Shortest(double x) {
  std::string s;
  AppendShortest(s, x);
  return s;
}

}  // namespace tetrabot::io
