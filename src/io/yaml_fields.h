// Strict YAML reading and commented YAML writing of plain config structs,
// driven by one field table per struct (a "visit" function template).
//
// A field table is a function template
//   template <class V, class S> void Visit(V& v, S& s);
// calling, for each section and field:
//   v.Section("name", "comment");
//   v.Field("section.key", s.member, Range{min, max, open_min}, "unit", "source");
//   v.Choice("section.key", s.string_member, {"a", "b"}, "source");
// Readers refuse unknown keys and wrong types, checkers refuse values out of
// range, writers put the unit and source of every field beside it. Every
// message is one line naming the source, the field and the allowed range.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>

#include "tetrabot/io/error.h"
#include "tetrabot/io/number.h"

namespace tetrabot::io::yaml {

// An allowed interval; `open_min` excludes the lower end. `basis` says where
// the range comes from (a datasheet, a physical law, a stated scale rule);
// the robot spec's table gives one for every field (`tetrabot robot ranges`).
struct Range {
  double min;
  double max;
  bool open_min = false;
  const char* basis = "";
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();

using io::Shortest;

inline std::string Num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

inline std::string RangeText(const Range& r, const char* unit) {
  return std::string(r.open_min ? "(" : "[") + Num(r.min) + ", " + Num(r.max) + "] " + unit;
}

// The allowed range and why, for a refusal: "[0.01, 100] kg (scale: ...)".
inline std::string RangeWithBasis(const Range& r, const char* unit) {
  std::string out = RangeText(r, unit);
  if (r.basis != nullptr && *r.basis != '\0') out += std::string(" (") + r.basis + ")";
  return out;
}

inline std::string At(const std::string& source, const YAML::Node& node) {
  const YAML::Mark m = node.Mark();
  if (m.line < 0) return source;
  return source + ":" + std::to_string(m.line + 1);
}

inline std::pair<std::string, std::string> SplitPath(const char* path) {
  std::string p(path);
  const auto dot = p.find('.');
  if (dot == std::string::npos) return {"", p};
  return {p.substr(0, dot), p.substr(dot + 1)};
}

inline std::string ChoicesText(std::initializer_list<const char*> choices) {
  std::string out;
  for (const char* c : choices) out += (out.empty() ? "" : ", ") + std::string(c);
  return out;
}

// Collects the known section and field names.
struct KeyCollector {
  std::set<std::string> sections;
  std::set<std::string> fields;
  void Section(const char* name, const char*) { sections.insert(name); }
  template <class T>
  void Field(const char* path, T&, Range, const char*, const char*) {
    fields.insert(path);
  }
  void Choice(const char* path, std::string&, std::initializer_list<const char*>, const char*) {
    fields.insert(path);
  }
};

// Reads fields from a YAML tree; a missing field is an error when `required`.
struct Reader {
  const YAML::Node& root;
  const std::string& source;
  bool required;
  const char* missing_hint;

  void Section(const char*, const char*) {}

  YAML::Node Find(const char* path, bool& present) const {
    const auto [section, key] = SplitPath(path);
    if (section.empty()) {
      present = static_cast<bool>(root[key]);
      return present ? root[key] : YAML::Node();
    }
    const YAML::Node sec = root[section];
    present = sec && sec.IsMap() && sec[key];
    return present ? sec[key] : YAML::Node();
  }

  void Missing(const char* path, const char* what) const {
    if (required) {
      throw InputError(At(source, root) + ": field '" + path + "' is missing (" + what + ")" +
                       missing_hint);
    }
  }

  template <class T>
  void Field(const char* path, T& x, Range, const char* unit, const char*) {
    bool present = false;
    const YAML::Node node = Find(path, present);
    if (!present) return Missing(path, (std::string("unit ") + unit).c_str());
    const char* kind = std::is_same_v<T, double> ? "a number" : "an integer";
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

  void Choice(const char* path, std::string& x, std::initializer_list<const char*> choices,
              const char*) {
    bool present = false;
    const YAML::Node node = Find(path, present);
    if (!present) return Missing(path, ("one of " + ChoicesText(choices)).c_str());
    const std::string value = node.IsScalar() ? node.Scalar() : std::string("a non-scalar");
    for (const char* c : choices) {
      if (value == c) {
        x = value;
        return;
      }
    }
    throw InputError(At(source, node) + ": field '" + path + "': '" + value +
                     "' is not allowed, allowed " + ChoicesText(choices));
  }
};

// Checks every field against its range.
struct RangeChecker {
  const std::string& source;
  void Section(const char*, const char*) {}
  void Check(const char* path, double x, const Range& r, const char* unit) const {
    const bool ok = std::isfinite(x) && (r.open_min ? x > r.min : x >= r.min) && x <= r.max;
    if (!ok) {
      throw InputError(source + ": field '" + path + "': " + Num(x) +
                       " is out of range, allowed " + RangeWithBasis(r, unit));
    }
  }
  template <class T>
  void Field(const char* path, const T& x, Range r, const char* unit, const char*) {
    Check(path, static_cast<double>(x), r, unit);
  }
  void Choice(const char* path, const std::string& x, std::initializer_list<const char*> choices,
              const char*) {
    for (const char* c : choices) {
      if (x == c) return;
    }
    throw InputError(source + ": field '" + path + "': '" + x + "' is not allowed, allowed " +
                     ChoicesText(choices));
  }
};

// Writes the fields as commented YAML.
struct Writer {
  std::ostringstream& out;
  void Section(const char* name, const char* comment) {
    out << "\n# " << comment << "\n" << name << ":\n";
  }
  void Line(const char* path, const std::string& value, const std::string& unit,
            const char* source) {
    const auto [section, key] = SplitPath(path);
    std::string text = (section.empty() ? "" : "  ") + key + ": " + value;
    if (text.size() < 32) text.resize(32, ' ');
    out << text << "  # " << unit << "; " << source << "\n";
  }
  void Field(const char* path, const double& x, Range, const char* unit, const char* source) {
    Line(path, Shortest(x), unit, source);
  }
  template <class T>
  void Field(const char* path, const T& x, Range, const char* unit, const char* source) {
    Line(path, std::to_string(x), unit, source);
  }
  void Choice(const char* path, const std::string& x, std::initializer_list<const char*> choices,
              const char* source) {
    Line(path, x, "one of " + ChoicesText(choices), source);
  }
};

// An enum field of a field table as a choice of the names in its table,
// e.g. EnumChoice(v, "ga.mutation", c.ga.mutation, kMutationNames, "...")
// (a NameTable, common/names.h).
template <class V, class E, class Table, std::size_t... I>
void EnumChoice(V& v, const char* path, E& x, const Table& names, const char* source,
                std::index_sequence<I...>) {
  std::string name = names(x);
  v.Choice(path, name, {names.names[I]...}, source);
  if constexpr (!std::is_const_v<E>) {
    if (const auto parsed = names.Parse(name)) x = *parsed;
  }
}
template <class V, class E, class Table>
void EnumChoice(V& v, const char* path, E& x, const Table& names, const char* source) {
  EnumChoice(v, path, x, names, source, std::make_index_sequence<Table::size()>());
}

// Parses text to a YAML map; malformed YAML is an InputError with line and column.
// Refuses a key written twice in any map under `node` (yaml-cpp keeps both
// pairs and answers node["k"] with the first, dropping the other silently):
// "SOURCE:LINE: key 'k' appears twice (in 'a.b')".
inline void RefuseDuplicateKeys(const YAML::Node& node, const std::string& source,
                                const std::string& path = "") {
  if (node.IsMap()) {
    std::set<std::string> keys;
    for (const auto& kv : node) {
      const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "";
      if (!keys.insert(k).second) {
        throw InputError(At(source, kv.first) + ": key '" + k + "' appears twice" +
                         (path.empty() ? std::string() : " (in '" + path + "')"));
      }
      RefuseDuplicateKeys(kv.second, source, path.empty() ? k : path + "." + k);
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) RefuseDuplicateKeys(item, source, path + "[]");
  }
}

inline YAML::Node LoadMap(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": malformed YAML: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(source + ": malformed file: expected a YAML map");
  RefuseDuplicateKeys(root, source);
  return root;
}

// Checks `format` and `version`, and that every key is a known section,
// field or one of `extra_keys`.
template <class S, class VisitFn>
void CheckKeys(const YAML::Node& root, const std::string& source, const std::string& format,
               int version, std::initializer_list<const char*> extra_keys, VisitFn visit) {
  const YAML::Node f = root["format"];
  const std::string got = f && f.IsScalar() ? f.Scalar() : "";
  if (got != format) {
    throw InputError(source + ": field 'format': expected '" + format + "', got '" + got + "'");
  }
  const YAML::Node v = root["version"];
  const std::string vgot = v && v.IsScalar() ? v.Scalar() : "";
  if (vgot != std::to_string(version)) {
    throw InputError(source + ": field 'version': this program reads version " +
                     std::to_string(version) + ", got '" + vgot + "'");
  }
  KeyCollector known;
  S names_only{};
  visit(known, names_only);
  for (const auto& kv : root) {
    // (a key that is a map or a list, `? {a: 1}`, is no field: named '')
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
    if (key == "format" || key == "version") continue;
    bool extra = false;
    for (const char* e : extra_keys) extra = extra || key == e;
    if (extra || known.fields.count(key)) continue;
    if (!known.sections.count(key)) {
      throw InputError(At(source, kv.first) + ": unknown field '" + key + "'");
    }
    if (!kv.second.IsMap()) {
      throw InputError(At(source, kv.second) + ": field '" + key + "': expected a map of fields");
    }
    for (const auto& f2 : kv.second) {
      const std::string path = key + "." + (f2.first.IsScalar() ? f2.first.Scalar() : "");
      if (!known.fields.count(path)) {
        throw InputError(At(source, f2.first) + ": unknown field '" + path + "'");
      }
    }
  }
}

}  // namespace tetrabot::io::yaml
