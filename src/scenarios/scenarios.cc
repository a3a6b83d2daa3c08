#include "tetrabot/scenarios/scenarios.h"

#include <map>

namespace tetrabot::scenarios {
namespace detail {
const std::map<std::string, std::string_view, std::less<>>& Embedded();  // generated
}

std::optional<std::string_view> Find(std::string_view file) {
  const auto& files = detail::Embedded();
  const auto it = files.find(file);
  if (it == files.end()) return std::nullopt;
  return it->second;
}

std::vector<std::string> List() {
  std::vector<std::string> names;
  for (const auto& [name, text] : detail::Embedded()) names.push_back(name);
  return names;
}

}  // namespace tetrabot::scenarios
