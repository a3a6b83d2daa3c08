// YAML reading and writing of RobotSpec, driven by the field table.
#include <type_traits>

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
    const std::string base = extends.IsScalar() && !extends.IsNull() ? extends.Scalar() : "";
    bool known = false;
    std::string names;
    for (const std::string& n : BuiltinRobotNames()) {
      known = known || n == base;
      names += (names.empty() ? "" : ", ") + n;
    }
    if (!known) {
      throw InputError(io::yaml::At(source, extends) + ": field 'extends': '" + base +
                       "' is not a built-in robot, allowed " + names);
    }
    spec = Builtin(base, depth);
  }
  if (const YAML::Node name = in["name"]) {
    // a name is text: a list, a map or null would be dropped silently
    if (!name.IsScalar() || name.IsNull() || name.Scalar().empty()) {
      throw InputError(io::yaml::At(source, name) +
                       ": field 'name': expected a text of one or more characters");
    }
    spec.name = name.Scalar();
  }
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

namespace {

// Writes one Markdown row a field.
struct RangeRows {
  std::ostringstream& out;
  void Section(const char*, const char*) {}
  void Row(const char* path, const std::string& unit, const std::string& value,
           const std::string& allowed, const char* basis) {
    out << "| `" << path << "` | " << unit << " | " << value << " | " << allowed << " | "
        << basis << " |\n";
  }
  template <class T>
  void Field(const char* path, const T& x, io::yaml::Range r, const char* unit, const char*) {
    const std::string value = std::is_same_v<T, double> ? io::yaml::Shortest(static_cast<double>(x))
                                                        : std::to_string(x);
    std::string allowed = io::yaml::RangeText(r, "");
    allowed.pop_back();  // RangeText's space before the (empty) unit
    Row(path, unit, value, allowed, r.basis);
  }
  void Choice(const char* path, const std::string& x, std::initializer_list<const char*> choices,
              const char*) {
    Row(path, "-", x, "one of " + io::yaml::ChoicesText(choices), "the names this program knows");
  }
};

}  // namespace

std::string RangesMarkdown() {
  std::ostringstream out;
  out << "# Robot spec fields: allowed ranges and where they come from\n\n"
      << "Made by `tetrabot robot ranges` from the spec's field table "
         "(src/model/spec_fields.h); a test keeps this file equal to it. A value out of its "
         "range is refused with one line naming the file, the field and the range (exit 2).\n\n"
      << "Where the physics gives no bound, a scale rule: robots of this kind from a tenth "
         "to ten times the prototype's size, a hundredth to a hundred times its masses.\n\n"
      << "| field | unit | default | allowed | why this range |\n"
      << "|---|---|---|---|---|\n";
  RangeRows rows{out};
  RobotSpec spec;
  detail::VisitSpecFields(rows, spec);
  out << "\n## Rules between fields (model::Validate, model::CheckTimeStep)\n\n"
      << "- The parts fit: `frame.vertex_radius` < half the side; `frame.tube_radius` <= "
         "`frame.vertex_radius`; the sphere inside the edges; `actuator.disk_offset` + "
         "`actuator.disk_radius` < the centre-to-vertex distance; `spring.rest_length` < the "
         "spring's length with the sphere centred (a slack spring cannot hold it).\n"
      << "- The servo's range holds its rest angle: `actuator.angle_min` <= 0 <= "
         "`actuator.angle_max`, and min < max.\n"
      << "- Every gene's bounds leave a range to search: `genome.*_min` < `genome.*_max`.\n"
      << "- `spring.damping` <= sqrt(3 k m_r), critical damping of the sphere against the "
         "frame (reduced mass m_r) on four springs, which give 4k/3 along any axis: past it "
         "the springs are dashpots.\n"
      << "- `health.max_penetration` > twice the static contact compression (m g / 3 per "
         "vertex over `contact.stiffness`): the robot stands at the static depth, the margin "
         "is for a gait's dynamic loads.\n"
      << "- The dc servo's datasheet conserves energy: `stall_torque` x `no_load_speed` <= "
         "`rated_voltage` x `stall_current` (a motor's torque constant cannot exceed its "
         "back-EMF constant).\n"
      << "- The time step (`simulation.dt`, and `simulate --dt`) is refused, not warned "
         "about, when an explicit step would be unstable or unresolved. A mass m on a spring k "
         "and damper c, stepped by semi-implicit Euler, is stable while (w dt)^2 + 2 (c/m) dt "
         "< 4 (w^2 = k/m); the rule asks <= 1, a margin of 4. It is applied to the contact "
         "(four vertices' stiffness and damping on the frame's mass; ODE and MuJoCo solve the "
         "contact implicitly, the native engine does not, and a spec means the same in every "
         "engine) and the "
         "springs (four, on the reduced mass). And each sine of `genome.frequency_max` must "
         "take 8 steps a period (frequency_max dt <= pi/4).\n"
      << "- An episode takes 1 to 1e7 steps: a duration shorter than one step, or longer "
         "than ten million, is refused wherever a duration is given (simulate, evolve configs, "
         "experiment settings, the analyses).\n";
  return out.str();
}

}  // namespace tetrabot::model
