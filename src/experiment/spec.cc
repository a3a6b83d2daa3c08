// Reading experiment files: strict, every message one line naming the file
// and the key.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "../io/yaml_fields.h"
#include "tetrabot/experiment/experiment.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/io/number.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/scenarios/scenarios.h"

namespace tetrabot::experiment {

namespace fs = std::filesystem;
using io::InputError;

namespace {

// Whether a file is there; a name the file system cannot even look up (too
// long, say: the fuzzer's) is not there, and the caller's one line says so.
bool ExistsQuietly(const std::string& path) {
  std::error_code ec;
  return fs::exists(path, ec) && !ec;
}


std::string Where(const std::string& file, const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  return m.line < 0 ? file : file + ":" + std::to_string(m.line + 1);
}

std::string Plain(double x) {
  if (x == std::floor(x) && std::fabs(x) < 1e15) return std::to_string(static_cast<long long>(x));
  return io::Shortest(x);
}

std::string Range(double lo, double hi) { return "[" + Plain(lo) + ", " + Plain(hi) + "]"; }

// A file path relative to the experiment file, or a built-in name as it is.
std::string Resolve(const std::string& name, const std::string& file, bool builtin) {
  if (builtin) return name;
  const fs::path p(name);
  if (p.is_absolute()) return name;
  return (fs::path(file).parent_path() / p).lexically_normal().string();
}

ControllerRef ReadController(const YAML::Node& n, const std::string& file, const std::string& key) {
  ControllerRef c;
  if (n.IsScalar()) {
    const std::string s = n.Scalar();
    const bool builtin = scenarios::Find(s + ".controller.json").has_value();
    c.name = Resolve(s, file, builtin);
    if (!builtin && !ExistsQuietly(c.name)) {
      throw InputError(Where(file, n) + ": " + key + ": '" + s +
                       "' is neither a built-in controller nor a file (looked for " + c.name + ")");
    }
    return c;
  }
  if (!n.IsMap()) {
    throw InputError(Where(file, n) + ": " + key +
                     ": expected a controller name or {best_of: EXPERIMENT, sines: N}");
  }
  for (const auto& kv : n) {
    const std::string k = kv.first.Scalar();
    if (k != "best_of" && k != "sines") {
      throw InputError(Where(file, kv.first) + ": " + key + "." + k +
                       ": unknown key, allowed best_of, sines");
    }
  }
  if (!n["best_of"] || !n["best_of"].IsScalar()) {
    throw InputError(Where(file, n) + ": " + key + ".best_of: missing (an experiment name)");
  }
  c.best_of = n["best_of"].Scalar();
  if (n["sines"]) {
    try {
      c.sines = n["sines"].as<int>();
    } catch (const YAML::Exception&) {
      c.sines = -1;
    }
    if (c.sines < 1 || c.sines > 64) {
      throw InputError(Where(file, n["sines"]) + ": " + key +
                       ".sines: expected an integer in [1, 64]");
    }
  }
  return c;
}

Value ReadValue(const YAML::Node& n, const std::string& file, const std::string& key) {
  Value v;
  v.key_path = key;
  // a key named `algorithms` holds names (optimisers), checked by the kind
  if (key.ends_with(".algorithms")) {
    auto name = [&](const YAML::Node& x, const std::string& k) {
      if (!x.IsScalar()) throw InputError(Where(file, x) + ": " + k + ": expected a name");
      v.names.push_back(x.Scalar());
      v.name_wheres.push_back(Where(file, x) + ": " + k);
    };
    if (n.IsSequence()) {
      v.is_list = true;
      if (n.size() == 0) throw InputError(Where(file, n) + ": " + key + ": an empty list");
      for (size_t i = 0; i < n.size(); ++i) name(n[i], key + "[" + std::to_string(i) + "]");
    } else {
      name(n, key);
    }
    return v;
  }
  const bool controllers = key.find("controller") != std::string::npos;
  if (controllers) {
    if (n.IsSequence()) {
      v.is_list = true;
      for (size_t i = 0; i < n.size(); ++i) {
        v.controllers.push_back(ReadController(n[i], file, key + "[" + std::to_string(i) + "]"));
      }
    } else {
      v.controllers.push_back(ReadController(n, file, key));
    }
    return v;
  }
  auto number = [&](const YAML::Node& x, const std::string& k) {
    if (!x.IsScalar()) throw InputError(Where(file, x) + ": " + k + ": expected a number");
    try {
      const double d = x.as<double>();
      if (!std::isfinite(d)) throw YAML::Exception(x.Mark(), "");
      return d;
    } catch (const YAML::Exception&) {
      throw InputError(Where(file, x) + ": " + k + ": expected a number, got '" + x.Scalar() + "'");
    }
  };
  if (n.IsSequence()) {
    v.is_list = true;
    if (n.size() == 0) throw InputError(Where(file, n) + ": " + key + ": an empty list");
    for (size_t i = 0; i < n.size(); ++i) {
      v.numbers.push_back(number(n[i], key + "[" + std::to_string(i) + "]"));
    }
    return v;
  }
  if (n.IsMap()) throw InputError(Where(file, n) + ": " + key + ": expected a number or a list");
  v.numbers.push_back(number(n, key));
  return v;
}

std::string Scalar(const YAML::Node& root, const std::string& key, const std::string& file,
                   bool required) {
  const YAML::Node n = root[key];
  if (!n) {
    if (required) throw InputError(Where(file, root) + ": " + key + ": missing");
    return "";
  }
  if (!n.IsScalar()) throw InputError(Where(file, n) + ": " + key + ": expected a string");
  return n.Scalar();
}

}  // namespace

std::string ControllerRef::Label() const {
  if (best_of.empty()) return name;
  return "best of " + best_of + (sines > 0 ? " (" + std::to_string(sines) + " sines)" : "");
}

Experiment ParseExperiment(const std::string& text, const std::string& path,
                           const std::string& scale) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(path + ": expected a map of keys (an experiment file)");
  io::yaml::RefuseDuplicateKeys(root, path);
  const std::set<std::string> allowed{"format", "version",  "name",   "kind",      "title",
                                      "description", "robot", "settings", "scales", "conditions"};
  for (const auto& kv : root) {
    const std::string k = kv.first.Scalar();
    if (!allowed.count(k)) {
      throw InputError(Where(path, kv.first) + ": " + k +
                       ": unknown key, allowed format, version, name, kind, title, description, "
                       "robot, settings, scales, conditions");
    }
  }
  Experiment e;
  e.file = path;
  e.text = text;
  if (Scalar(root, "format", path, true) != kExperimentFormat) {
    throw InputError(Where(path, root["format"]) + ": format: expected '" +
                     std::string(kExperimentFormat) + "'");
  }
  const std::string version = Scalar(root, "version", path, true);
  if (version != std::to_string(kExperimentFormatVersion)) {
    throw InputError(Where(path, root["version"]) + ": version: " + version +
                     " is not supported, allowed 1");
  }
  e.name = Scalar(root, "name", path, true);
  if (e.name.empty() || e.name.size() > 64 ||
      !std::all_of(e.name.begin(), e.name.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-';
      })) {
    throw InputError(Where(path, root["name"]) + ": name: '" + e.name +
                     "' is not allowed: 1 to 64 of a-z, 0-9 and -");
  }
  const std::string kind = Scalar(root, "kind", path, true);
  const std::optional<Kind> k = kKindNames.Parse(kind);
  if (!k) {
    throw InputError(Where(path, root["kind"]) + ": kind: '" + kind + "' is not allowed, allowed " +
                     kKindNames.List());
  }
  e.kind = *k;
  e.title = Scalar(root, "title", path, true);
  e.description = Scalar(root, "description", path, false);
  const std::string robot = Scalar(root, "robot", path, true);
  const auto names = model::BuiltinRobotNames();
  const bool builtin = std::find(names.begin(), names.end(), robot) != names.end();
  e.robot = Resolve(robot, path, builtin);
  if (!builtin && !ExistsQuietly(e.robot)) {
    throw InputError(Where(path, root["robot"]) + ": robot: '" + robot +
                     "' is neither a built-in robot nor a file (looked for " + e.robot + ")");
  }

  if (const YAML::Node cond = root["conditions"]) {
    if (e.kind != Kind::kRobust && e.kind != Kind::kSteering) {
      throw InputError(Where(path, cond) + ": conditions: kind " + ToString(e.kind) +
                       " does not use them (only kinds robust and steering)");
    }
    e.conditions = robust::ParseConditions(cond, path, "conditions");
  }
  const YAML::Node settings = root["settings"];
  if (!settings || !settings.IsMap()) {
    throw InputError(Where(path, settings ? settings : root) + ": settings: missing (a map)");
  }
  for (const auto& kv : settings) {
    const std::string k = kv.first.Scalar();
    e.settings[k] = ReadValue(kv.second, path, "settings." + k);
  }
  const YAML::Node scales = root["scales"];
  if (!scales || !scales.IsMap()) {
    throw InputError(Where(path, scales ? scales : root) + ": scales: missing (a map)");
  }
  for (const auto& kv : scales) {
    const std::string s = kv.first.Scalar();
    e.scales.push_back(s);
    if (!kv.second.IsMap() && !kv.second.IsNull()) {
      throw InputError(Where(path, kv.second) + ": scales." + s + ": expected a map of settings");
    }
    if (kv.second.IsNull()) continue;
    for (const auto& o : kv.second) {
      const std::string k = o.first.Scalar();
      if (!e.settings.count(k)) {
        throw InputError(Where(path, o.first) + ": scales." + s + "." + k +
                         ": not a key of settings");
      }
      const Value v = ReadValue(o.second, path, "scales." + s + "." + k);
      if (s == scale) e.settings[k] = v;
    }
  }
  for (const char* required : {"quick", "paper"}) {
    if (std::find(e.scales.begin(), e.scales.end(), required) == e.scales.end()) {
      throw InputError(Where(path, scales) + ": scales." + required + ": missing");
    }
  }
  if (std::find(e.scales.begin(), e.scales.end(), scale) == e.scales.end()) {
    std::string names;
    for (const auto& s : e.scales) names += (names.empty() ? "" : ", ") + s;
    throw InputError(path + ": scales: no scale '" + scale + "', allowed " + names);
  }
  e.scale = scale;
  for (const auto& [k, v] : e.settings) {
    for (const ControllerRef& c : v.controllers) {
      if (!c.best_of.empty() &&
          std::find(e.depends.begin(), e.depends.end(), c.best_of) == e.depends.end()) {
        if (c.best_of == e.name) {
          throw InputError(path + ": " + v.key_path + ".best_of: the experiment itself");
        }
        e.depends.push_back(c.best_of);
      }
    }
  }
  return e;
}

void Experiment::CheckAllUsed() const {
  std::string allowed;
  for (const auto& k : used_) allowed += (allowed.empty() ? "" : ", ") + k;
  for (const auto& [k, v] : settings) {
    if (!used_.count(k)) {
      throw InputError(file + ": settings." + k + ": unknown key for kind " + ToString(kind) +
                       ", allowed " + allowed);
    }
  }
}

Experiment LoadExperiment(const std::string& path, const std::string& scale) {
  return ParseExperiment(io::ReadTextFile(path), path, scale);
}

// ---------------------------------------------------------------- typed access

const Value& Get(const Experiment& e, const std::string& key) {
  e.used_.insert(key);
  const auto it = e.settings.find(key);
  if (it == e.settings.end()) {
    throw InputError(e.file + ": settings." + key + ": missing (needed by kind " +
                     ToString(e.kind) + ")");
  }
  return it->second;
}

namespace {

double Checked(const Experiment& e, const Value& v, double x, double lo, double hi) {
  if (!(x >= lo && x <= hi)) {
    throw InputError(e.file + ": " + v.key_path + ": " + Plain(x) + " is out of range, allowed " +
                     Range(lo, hi));
  }
  return x;
}

}  // namespace

double Experiment::Number(const std::string& key, double lo, double hi) const {
  const Value& v = Get(*this, key);
  if (v.is_list || v.numbers.size() != 1)
    throw InputError(file + ": " + v.key_path + ": expected one number");
  return Checked(*this, v, v.numbers[0], lo, hi);
}

int Experiment::Integer(const std::string& key, int lo, int hi) const {
  const Value& v = Get(*this, key);
  const double x = Number(key, lo, hi);
  if (x != std::floor(x)) throw InputError(file + ": " + v.key_path + ": expected an integer");
  return static_cast<int>(x);
}

std::vector<double> Experiment::Numbers(const std::string& key, double lo, double hi) const {
  const Value& v = Get(*this, key);
  if (v.numbers.empty()) throw InputError(file + ": " + v.key_path + ": expected numbers");
  for (double x : v.numbers) Checked(*this, v, x, lo, hi);
  return v.numbers;
}

std::vector<int> Experiment::Integers(const std::string& key, int lo, int hi) const {
  const Value& v = Get(*this, key);
  std::vector<int> out;
  for (double x : Numbers(key, lo, hi)) {
    if (x != std::floor(x)) throw InputError(file + ": " + v.key_path + ": expected integers");
    out.push_back(static_cast<int>(x));
  }
  return out;
}

std::vector<optimise::Algorithm> Experiment::Algorithms(const std::string& key) const {
  const Value& v = Get(*this, key);
  if (v.names.empty()) throw InputError(file + ": " + v.key_path + ": expected algorithm names");
  std::vector<optimise::Algorithm> out;
  for (size_t i = 0; i < v.names.size(); ++i) {
    const optimise::Algorithm a = optimise::ParseAlgorithm(v.names[i], v.name_wheres[i]);
    if (std::find(out.begin(), out.end(), a) != out.end()) {
      throw InputError(v.name_wheres[i] + ": '" + v.names[i] +
                       "' is given twice, allowed each algorithm once");
    }
    out.push_back(a);
  }
  return out;
}

ControllerRef Experiment::Controller(const std::string& key) const {
  const Value& v = Get(*this, key);
  if (v.controllers.size() != 1 || v.is_list) {
    throw InputError(file + ": " + v.key_path + ": expected one controller");
  }
  return v.controllers[0];
}

std::vector<ControllerRef> Experiment::Controllers(const std::string& key) const {
  const Value& v = Get(*this, key);
  if (v.controllers.empty()) throw InputError(file + ": " + v.key_path + ": expected controllers");
  return v.controllers;
}

}  // namespace tetrabot::experiment
