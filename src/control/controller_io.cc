#include "tetrabot/control/controller_io.h"

#include <nlohmann/json.hpp>
#include <set>

#include "tetrabot/io/error.h"
#include "tetrabot/io/json.h"
#include "tetrabot/io/files.h"
#include "tetrabot/scenarios/scenarios.h"

namespace tetrabot::control {
namespace {

using io::InputError;
using nlohmann::json;

const char* kParamNames[kParamsPerTerm] = {"offset", "amplitude", "frequency", "phase"};
const char* kParamUnits[kParamsPerTerm] = {"rad", "rad", "rad/s", "rad"};

const json& Need(const json& obj, const char* key, const std::string& source,
                 const std::string& path, const char* what) {
  if (!obj.contains(key)) {
    throw InputError(source + ": field '" + path + "' is missing (" + what + ")");
  }
  return obj.at(key);
}

double Number(const json& j, const std::string& source, const std::string& path,
              const char* unit) {
  if (!j.is_number()) {
    throw InputError(source + ": field '" + path + "': expected a number in " + unit + ", got " +
                     j.type_name());
  }
  return j.get<double>();
}

// the keys a controller file may hold, at its top level and in a term; the
// last five are notes for people that the reader skips (evolve's best.json
// records where and how well it was found, a built-in names its source)
const std::set<std::string> kTopKeys{"format",     "version", "type",       "motors",
                                     "sines_per_motor", "units", "terms",   "genome",
                                     "permutation", "fitness_cm", "healthy", "generation",
                                     "episode",    "source"};
const std::set<std::string> kTermKeys{kParamNames, kParamNames + kParamsPerTerm};

std::string List(const std::set<std::string>& keys) {
  std::string out;
  for (const std::string& k : keys) out += (out.empty() ? "" : ", ") + k;
  return out;
}

// a misspelt or unknown field is refused, not ignored (a typo would silently
// leave a parameter out)
void RefuseUnknownKeys(const json& obj, const std::set<std::string>& allowed,
                       const std::string& source, const std::string& path) {
  for (const auto& [key, value] : obj.items()) {
    if (!allowed.count(key)) {
      throw InputError(source + ": field '" + (path.empty() ? key : path + "." + key) +
                       "': unknown field, allowed " + List(allowed));
    }
  }
}

int Integer(const json& j, const std::string& source, const std::string& path, int lo, int hi) {
  if (!j.is_number_integer() || j.get<long long>() < lo || j.get<long long>() > hi) {
    throw InputError(source + ": field '" + path + "': expected an integer in [" +
                     std::to_string(lo) + ", " + std::to_string(hi) + "], got " + j.dump());
  }
  return j.get<int>();
}

}  // namespace

Controller ParseController(const std::string& text, const std::string& source) {
  json root;
  try {
    root = io::ParseJson(text, source);
  } catch (const json::exception& e) {
    // (a parse error, or a number too large for a double: out_of_range)
    std::string what = e.what();
    const auto at = what.find(']');
    throw InputError(source + ": malformed JSON: " +
                     (at == std::string::npos ? what : what.substr(at + 2)));
  }
  if (!root.is_object()) throw InputError(source + ": malformed controller: expected a JSON object");
  RefuseUnknownKeys(root, kTopKeys, source, "");
  const json& format = Need(root, "format", source, "format", kControllerFormat);
  if (!format.is_string() || format.get<std::string>() != kControllerFormat) {
    throw InputError(source + ": field 'format': expected \"" + std::string(kControllerFormat) +
                     "\", got " + format.dump());
  }
  const json& version = Need(root, "version", source, "version", "1");
  if (!version.is_number_integer() || version.get<long long>() != kControllerFormatVersion) {
    throw InputError(source + ": field 'version': this program reads version " +
                     std::to_string(kControllerFormatVersion) + ", got " + version.dump());
  }
  const json& type = Need(root, "type", source, "type", "\"sine-sum\"");
  if (!type.is_string() || type.get<std::string>() != "sine-sum") {
    throw InputError(source + ": field 'type': expected \"sine-sum\", got " + type.dump());
  }
  if (root.contains("motors")) Integer(root["motors"], source, "motors", model::kMotors, model::kMotors);
  // the units, when given, are those the numbers are read in (a file in Hz
  // or degrees is refused, not misread)
  if (root.contains("units")) {
    const json want = {{"offset", "rad"}, {"amplitude", "rad"}, {"frequency", "rad/s"}, {"phase", "rad"}};
    if (root["units"] != want) {
      throw InputError(source + ": field 'units': must be " + want.dump() + " (the units read), got " +
                       root["units"].dump());
    }
  }

  Controller c;
  c.sines_per_motor = Integer(Need(root, "sines_per_motor", source, "sines_per_motor", "n of equation 5"),
                              source, "sines_per_motor", 1, 64);
  const int n = c.sines_per_motor;
  const bool has_terms = root.contains("terms");
  const bool has_genome = root.contains("genome");
  if (has_terms == has_genome) {
    throw InputError(source + ": give exactly one of the fields 'terms' and 'genome'");
  }
  if (has_genome) {
    const json& g = root["genome"];
    if (!g.is_array()) throw InputError(source + ": field 'genome': expected an array of numbers");
    if (static_cast<int>(g.size()) != GenomeLength(n)) {
      throw InputError(source + ": field 'genome': length " + std::to_string(g.size()) +
                       ", expected " + std::to_string(GenomeLength(n)) +
                       " (4 params x 4 motors x " + std::to_string(n) + " sines)");
    }
    for (size_t i = 0; i < g.size(); ++i) {
      c.genome.push_back(Number(g[i], source, "genome[" + std::to_string(i) + "]",
                                kParamUnits[i % kParamsPerTerm]));
    }
  } else {
    const json& terms = root["terms"];
    if (!terms.is_array() || terms.size() != static_cast<size_t>(model::kMotors)) {
      throw InputError(source + ": field 'terms': expected an array of 4 motors");
    }
    c.genome.assign(GenomeLength(n), 0.0);
    for (int m = 0; m < model::kMotors; ++m) {
      const json& motor = terms[m];
      const std::string mpath = "terms[" + std::to_string(m) + "]";
      if (!motor.is_array() || motor.size() != static_cast<size_t>(n)) {
        throw InputError(source + ": field '" + mpath + "': expected an array of " +
                         std::to_string(n) + " terms (sines_per_motor)");
      }
      for (int i = 0; i < n; ++i) {
        const json& term = motor[i];
        const std::string tpath = mpath + "[" + std::to_string(i) + "]";
        if (!term.is_object()) throw InputError(source + ": field '" + tpath + "': expected an object");
        RefuseUnknownKeys(term, kTermKeys, source, tpath);
        for (int p = 0; p < kParamsPerTerm; ++p) {
          const std::string ppath = tpath + "." + kParamNames[p];
          c.genome[GeneIndex(n, m, i, p)] =
              Number(Need(term, kParamNames[p], source, ppath, kParamUnits[p]), source, ppath,
                     kParamUnits[p]);
        }
      }
    }
  }
  if (root.contains("permutation")) {
    const json& p = root["permutation"];
    if (!p.is_array() || p.size() != static_cast<size_t>(model::kMotors)) {
      throw InputError(source + ": field 'permutation': must be a permutation of 0, 1, 2, 3");
    }
    for (int m = 0; m < model::kMotors; ++m) {
      c.permutation[m] = Integer(p[m], source, "permutation[" + std::to_string(m) + "]", 0, 3);
    }
  }
  Validate(c, source);
  return c;
}

Controller LoadController(const std::string& path) {
  return ParseController(io::ReadTextFile(path), path);
}

Controller ResolveController(const std::string& name_or_path) {
  if (name_or_path.find('/') == std::string::npos) {
    if (auto text = scenarios::Find(name_or_path + ".controller.json")) {
      return ParseController(std::string(*text), "builtin:" + name_or_path);
    }
  }
  return LoadController(name_or_path);
}

std::string ToJson(const Controller& c) {
  nlohmann::ordered_json j;
  j["format"] = kControllerFormat;
  j["version"] = kControllerFormatVersion;
  j["type"] = "sine-sum";
  j["motors"] = model::kMotors;
  j["sines_per_motor"] = c.sines_per_motor;
  j["units"] = {{"offset", "rad"}, {"amplitude", "rad"}, {"frequency", "rad/s"}, {"phase", "rad"}};
  nlohmann::ordered_json terms = nlohmann::ordered_json::array();
  for (int m = 0; m < model::kMotors; ++m) {
    nlohmann::ordered_json motor = nlohmann::ordered_json::array();
    for (int i = 0; i < c.sines_per_motor; ++i) {
      nlohmann::ordered_json term;
      for (int p = 0; p < kParamsPerTerm; ++p) {
        term[kParamNames[p]] = c.genome[GeneIndex(c.sines_per_motor, m, i, p)];
      }
      motor.push_back(term);
    }
    terms.push_back(motor);
  }
  j["terms"] = terms;
  if (c.permutation != kIdentityPermutation) j["permutation"] = c.permutation;
  return j.dump(2) + "\n";
}

}  // namespace tetrabot::control
