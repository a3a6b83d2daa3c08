// Reading and writing robot specs as YAML.
//
// A spec file starts with `format: tetrabot-robot` and `version: 2` (or 1, see
// kRobotFormatVersion). It either
// gives every field (a missing one is an error, so that a typo or an omission
// never silently falls back to a default), or it starts with
// `extends: NAME` (a built-in robot, e.g. `default`) and gives only the fields
// it changes. Unknown fields are errors.
#pragma once

#include <string>
#include <vector>

#include "tetrabot/model/spec.h"

namespace tetrabot::model {

inline constexpr const char* kRobotFormat = "tetrabot-robot";
// Version 2 added the dc servo (actuator.servo and its fields); version-1
// files still read, as the ideal servo's robot they always described.
inline constexpr int kRobotFormatVersion = 2;

// Parses YAML text; `source` names the file in error messages. Validates.
// Throws io::InputError naming `source` (and the field, where there is one)
// for malformed YAML, a wrong format or version, an unknown, duplicate or
// missing field, a value that is not a number, an unknown or too deeply
// nested `extends`, and anything Validate refuses.
RobotSpec ParseRobotSpec(const std::string& yaml_text, const std::string& source);

// Reads and parses a spec file. Throws io::InputError for a file that cannot
// be read, and as ParseRobotSpec.
RobotSpec LoadRobotSpec(const std::string& path);

// A built-in robot by name ("default", "paper-literal-servo"), or a file path
// when `name_or_path` is not a built-in name. Throws as LoadRobotSpec.
RobotSpec ResolveRobotSpec(const std::string& name_or_path);

// Names of the built-in robots, "default" first. Throws nothing.
std::vector<std::string> BuiltinRobotNames();

// The spec as complete YAML with a comment on every field (unit and source);
// ParseRobotSpec gives the same spec back, bit for bit. Throws nothing.
std::string ToYaml(const RobotSpec& spec);

// Every field of the spec's table as a Markdown table: its path, unit,
// default, allowed range and where the range comes from, then the rules
// between fields that Validate and CheckTimeStep apply. docs/robot-ranges.md
// is this text (a test keeps them equal). Throws nothing.
std::string RangesMarkdown();

}  // namespace tetrabot::model
