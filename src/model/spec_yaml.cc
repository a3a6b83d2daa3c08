// YAML reading and writing of RobotSpec, driven by the field table.
#include "spec_fields.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/scenarios/scenarios.h"

namespace tetrabot::model {
namespace {

using io::InputError;

auto Visit = [](auto& v, auto& s) { detail::VisitSpecFields(v, s); };

RobotSpec ParseWithDepth(const std::string& text, const std::string& source, int depth);

RobotSpec Builtin(const std::string& name, int depth) {
  if (name == "default") return RobotSpec{};
  const auto text = scenarios::Find(name + ".robot.yaml");
  if (!text || name.find('/') != std::string::npos) {
    throw InputError("no built-in robot '" + name + "'");
  }
  return ParseWithDepth(std::string(*text), "builtin:" + name, depth + 1);
}

// The fields new in version 2: the dc servo's, all in the actuator section.
constexpr const char* kNewInVersion2[] = {"servo",         "rated_voltage",    "stall_torque",
                                          "stall_current", "no_load_speed",    "compliance_slope",
                                          "velocity_gain", "rotor_inertia"};

// Version 1 had one servo law, the ideal servo. A version-1 file that gives
// every field gets the new ones at their defaults (servo: ideal), so that it
// reads as the same robot; one that extends a robot keeps the base's. A
// version-1 file that gives a new field is refused, naming it.
void UpgradeFromVersion1(YAML::Node& root, const std::string& source) {
  const YAML::Node& in = root;
  const YAML::Node actuator = in["actuator"];
  for (const char* key : kNewInVersion2) {
    if (actuator && actuator.IsMap() && actuator[key]) {
      throw InputError(io::yaml::At(source, actuator[key]) + ": unknown field 'actuator." + key +
                       "' (new in version 2: give version: 2)");
    }
  }
  if (in["extends"] || !(actuator && actuator.IsMap())) return;  // a missing section: as before
  const YAML::Node defaults = YAML::Load(ToYaml(RobotSpec{}))["actuator"];
  for (const char* key : kNewInVersion2) root["actuator"][key] = defaults[key];
}

RobotSpec ParseWithDepth(const std::string& text, const std::string& source, int depth) {
  YAML::Node root = io::yaml::LoadMap(text, source);
  // the version the file says if this program reads it, else the current one
  // (whose check then names what the file says)
  const YAML::Node& in = root;
  const YAML::Node v = in["version"];
  const int version = v && v.IsScalar() && v.Scalar() == "1" ? 1 : kRobotFormatVersion;
  io::yaml::CheckKeys<RobotSpec>(root, source, kRobotFormat, version, {"name", "extends"}, Visit);
  if (version == 1) UpgradeFromVersion1(root, source);
  RobotSpec spec;
  const YAML::Node extends = in["extends"];
  if (extends) {
    if (depth > 4) throw InputError(source + ": field 'extends': too deeply nested");
    spec = Builtin(extends.IsScalar() ? extends.Scalar() : "", depth);
  }
  if (in["name"] && in["name"].IsScalar()) spec.name = in["name"].Scalar();
  io::yaml::Reader reader{in, source, !extends,
                          "; give it, or start the file with 'extends: default'"};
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
      << "name: ";
  // (quoted where the name needs it, so that "a: b" or "x # y" reads back)
  YAML::Emitter name;
  name << spec.name;
  out << name.c_str() << "\n";
  io::yaml::Writer writer{out};
  detail::VisitSpecFields(writer, spec);
  return out.str();
}

}  // namespace tetrabot::model
