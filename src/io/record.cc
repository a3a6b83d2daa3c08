#include "tetrabot/io/record.h"

#include <algorithm>

#include "tetrabot/io/json.h"

namespace tetrabot::io {

Json ParseRecordFile(const std::string& text, const std::string& file, const std::string& format) {
  Json j;
  try {
    j = ParseJson<Json>(text, file);
  } catch (const Json::exception& e) {
    throw InputError(file + ": malformed: " + std::string(e.what()));
  }
  if (!j.is_object()) throw InputError(file + ": malformed: expected a JSON object");
  if (!format.empty()) {
    const auto it = j.find("format");
    if (it == j.end() || !it->is_string() || it->get<std::string>() != format) {
      throw InputError(file + ": format: expected '" + format + "'");
    }
  }
  return j;
}

void RefuseUnknownKeys(const Json& j, const std::vector<std::string>& known, const Where& where) {
  if (!j.is_object()) return;
  for (const auto& [key, value] : j.items()) {
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    where.At(key).Fail("unknown field, allowed " + list);
  }
}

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
