// YAML reading and writing of RobotSpec, driven by the field table.
#include <yaml-cpp/yaml.h>

#include <charconv>
#include <set>
#include <sstream>

#include "spec_fields.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/scenarios/scenarios.h"

namespace tetrabot::model {
namespace {

using io::InputError;

// shortest text that reads back to the same double
std::string Shortest(double x) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

std::string At(const std::string& source, const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  if (m.line < 0) return source;
  return source + ":" + std::to_string(m.line + 1);
}

std::pair<std::string, std::string> SplitPath(const char* path) {
  std::string p(path);
  const auto dot = p.find('.');
  return {p.substr(0, dot), p.substr(dot + 1)};
}

// Collects the known section and field names.
struct KeyCollector {
  std::set<std::string> sections;
  std::set<std::string> fields;
  void Section(const char* name, const char*) { sections.insert(name); }
  template <class T>
  void Field(const char* path, T&, detail::Range, const char*, const char*) {
    fields.insert(path);
  }
};

// Reads fields from a YAML tree into a spec.
struct Reader {
  const YAML::Node& root;
  const std::string& source;
  bool required;

  void Section(const char*, const char*) {}

  template <class T>
  void Field(const char* path, T& x, detail::Range, const char* unit, const char*) {
    const auto [section, key] = SplitPath(path);
    const YAML::Node sec = root[section];
    const bool present = sec && sec.IsMap() && sec[key];
    const YAML::Node node = present ? sec[key] : YAML::Node();
    if (!present) {
      if (required) {
        throw InputError(At(source, sec ? sec : root) + ": field '" + path +
                         "' is missing (unit " + unit +
                         "); give it, or start the file with 'extends: default'");
      }
      return;
    }
    const char* kind = std::is_same_v<T, int> ? "an integer" : "a number";
    if (!node.IsScalar()) {
      throw InputError(At(source, node) + ": field '" + path + "': expected " + kind + " in " +
                       unit + ", got a " + (node.IsMap() ? "map" : "list"));
    }
    try {
      x = node.as<T>();
    } catch (const YAML::Exception&) {
      throw InputError(At(source, node) + ": field '" + path + "': expected " + kind + " in " +
                       unit + ", got '" + node.Scalar() + "'");
    }
  }
};

// Writes the spec as commented YAML.
struct Writer {
  std::ostringstream& out;
  std::string current;
  void Section(const char* name, const char* comment) {
    out << "\n# " << comment << "\n" << name << ":\n";
    current = name;
  }
  void Line(const char* path, const std::string& value, const char* unit, const char* source) {
    const std::string key = SplitPath(path).second;
    std::string text = "  " + key + ": " + value;
    if (text.size() < 32) text.resize(32, ' ');
    out << text << "  # " << unit << "; " << source << "\n";
  }
  void Field(const char* path, const double& x, detail::Range, const char* unit,
             const char* source) {
    Line(path, Shortest(x), unit, source);
  }
  void Field(const char* path, const int& x, detail::Range, const char* unit, const char* source) {
    Line(path, std::to_string(x), unit, source);
  }
};

std::string ScalarOr(const YAML::Node& n, const std::string& fallback) {
  return n && n.IsScalar() ? n.Scalar() : fallback;
}

RobotSpec ParseWithDepth(const std::string& text, const std::string& source, int depth);

RobotSpec Builtin(const std::string& name, int depth) {
  if (name == "default") return RobotSpec{};
  const std::string file = name + ".robot.yaml";
  const auto text = scenarios::Find(file);
  if (!text || name.find('/') != std::string::npos) {
    throw InputError("no built-in robot '" + name + "'");
  }
  return ParseWithDepth(std::string(*text), "builtin:" + name, depth + 1);
}

RobotSpec ParseWithDepth(const std::string& text, const std::string& source, int depth) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": malformed YAML: " + e.msg);
  }
  if (!root.IsMap()) {
    throw InputError(source + ": malformed robot spec: expected a YAML map with 'format: " +
                     std::string(kRobotFormat) + "'");
  }
  const std::string format = ScalarOr(root["format"], "");
  if (format != kRobotFormat) {
    throw InputError(source + ": field 'format': expected '" + std::string(kRobotFormat) +
                     "', got '" + format + "'");
  }
  const std::string version = ScalarOr(root["version"], "");
  if (version != std::to_string(kRobotFormatVersion)) {
    throw InputError(source + ": field 'version': this program reads version " +
                     std::to_string(kRobotFormatVersion) + ", got '" + version + "'");
  }

  // unknown keys are errors: they are usually typos
  KeyCollector known;
  RobotSpec names_only;
  detail::VisitSpecFields(known, names_only);
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key == "format" || key == "version" || key == "name" || key == "extends") continue;
    if (!known.sections.count(key)) {
      throw InputError(At(source, kv.first) + ": unknown field '" + key + "'");
    }
    if (!kv.second.IsMap()) {
      throw InputError(At(source, kv.second) + ": field '" + key + "': expected a map of fields");
    }
    for (const auto& f : kv.second) {
      const std::string path = key + "." + f.first.as<std::string>();
      if (!known.fields.count(path)) {
        throw InputError(At(source, f.first) + ": unknown field '" + path + "'");
      }
    }
  }

  RobotSpec spec;
  const YAML::Node extends = root["extends"];
  if (extends) {
    if (depth > 4) throw InputError(source + ": field 'extends': too deeply nested");
    spec = Builtin(ScalarOr(extends, ""), depth);
  }
  if (root["name"]) spec.name = ScalarOr(root["name"], spec.name);
  Reader reader{root, source, !extends};
  detail::VisitSpecFields(reader, spec);
  Validate(spec, source);
  return spec;
}

}  // namespace

RobotSpec ParseRobotSpec(const std::string& yaml_text, const std::string& source) {
  return ParseWithDepth(yaml_text, source, 0);
}

RobotSpec LoadRobotSpec(const std::string& path) {
  return ParseRobotSpec(io::ReadTextFile(path), path);
}

std::vector<std::string> BuiltinRobotNames() {
  std::vector<std::string> names{"default"};
  for (const auto& file : scenarios::List()) {
    constexpr std::string_view kSuffix = ".robot.yaml";
    if (file.ends_with(kSuffix)) names.push_back(file.substr(0, file.size() - kSuffix.size()));
  }
  return names;
}

RobotSpec ResolveRobotSpec(const std::string& name_or_path) {
  for (const auto& n : BuiltinRobotNames()) {
    if (n == name_or_path) return Builtin(n, 0);
  }
  return LoadRobotSpec(name_or_path);
}

std::string ToYaml(const RobotSpec& spec) {
  std::ostringstream out;
  out << "# Tetrabot robot spec. Every field: value  # unit; source (paper table or assumption).\n"
      << "# Edit a copy, or start a file with 'extends: default' and give only what changes.\n"
      << "format: " << kRobotFormat << "\n"
      << "version: " << kRobotFormatVersion << "\n"
      << "name: " << spec.name << "\n";
  Writer writer{out, ""};
  detail::VisitSpecFields(writer, spec);
  return out.str();
}

}  // namespace tetrabot::model
