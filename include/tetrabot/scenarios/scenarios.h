// The files of scenarios/ (built-in robots, demo controllers), embedded in the
// library at build time so that the CLI, the tests and the benchmarks share
// one source of every scene.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tetrabot::scenarios {

// The text of scenarios/FILE, or nullopt if there is no such file.
std::optional<std::string_view> Find(std::string_view file);

// The embedded file names, sorted.
std::vector<std::string> List();

}  // namespace tetrabot::scenarios
