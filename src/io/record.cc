#include "tetrabot/io/record.h"

namespace tetrabot::io {

std::string CsvCell(const Json& v) {
  if (v.is_null()) return "inf";
  if (!v.is_string()) return v.dump();
  const std::string s = v.get<std::string>();
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

}  // namespace tetrabot::io
