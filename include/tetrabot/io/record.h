// Result records: a plain struct and one field table that says, once, each
// field's name in files (with its unit in the name: distance_cm, never a bare
// distance), its unit and its meaning. The table drives the JSON writer, the
// CSV writer and the typed reader, so a field renamed in the table is renamed
// in every file and every reader, and a reader meeting a file without a field
// fails with one line naming the file and the field.
//
//   struct Point { double x_m = 0; int hits = 0; };
//   const io::Table<Point>& PointFields() {
//     static const io::Table<Point> t{io::Member("x_m", "m", "position", &Point::x_m),
//                                     io::Member("hits", "1", "contacts", &Point::hits)};
//     return t;
//   }
//   io::Json j = io::Write(p, PointFields());
//   Point q = io::Read<Point>(j, PointFields(), io::Where{"result.json", "point"});
//
// The tables are for records written once per result, not for the
// simulation's inner loop: fields are reached through std::function.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "tetrabot/io/error.h"

namespace tetrabot::io {

// Key order is kept as the table gives it.
using Json = nlohmann::ordered_json;

// Where a value is read from, for messages: the file and the path of the
// field inside it ("episode.distance_cm", "runs[3].seed").
struct Where {
  std::string file;
  std::string path;

  Where At(const std::string& key) const { return {file, path.empty() ? key : path + "." + key}; }
  Where At(size_t index) const { return {file, path + "[" + std::to_string(index) + "]"}; }
  // Throws io::InputError "FILE: field 'PATH': WHAT".
  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(file + ": field '" + path + "': " + what);
  }
};

// One field of record R.
template <class R>
struct Field {
  std::string name;     // key in JSON, column in CSV; ends in its unit where it has one
  std::string unit;     // "m", "cm", "deg", "1" (a share or a count), "" (text, flags)
  std::string meaning;  // one line, for the documentation and the commented output
  std::function<Json(const R&)> write;
  // reads the field from its value; absent when the field is derived (written only)
  std::function<void(R&, const Json&, const Where&)> read;
  // written only when this says so (optional parts of a record); absent: always
  std::function<bool(const R&)> present;
  bool scalar = true;  // a number, flag or text: a CSV column
};

template <class R>
using Table = std::vector<Field<R>>;

namespace detail {

// Values of type T in JSON: numbers (a non-finite one written as null, which
// only a field made with MemberOrInfinite reads back, as +infinity), flags,
// text, and lists of them.
template <class T>
Json ToJsonValue(const T& v) {
  if constexpr (std::is_floating_point_v<T>) {
    return std::isfinite(v) ? Json(v) : Json(nullptr);
  } else {
    return Json(v);
  }
}

template <class T>
T FromJsonValue(const Json& j, const Where& w) {
  if constexpr (std::is_same_v<T, bool>) {
    if (!j.is_boolean()) w.Fail("expected true or false");
    return j.get<bool>();
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!j.is_number()) w.Fail("expected a number");
    return j.get<T>();
  } else if constexpr (std::is_integral_v<T>) {
    if (!j.is_number_integer()) w.Fail("expected an integer");
    // within T's range: a larger number is refused, not truncated
    const bool fits =
        j.is_number_unsigned()
            ? j.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<T>::max())
            : j.get<std::int64_t>() >= static_cast<std::int64_t>(std::numeric_limits<T>::min()) &&
                  j.get<std::int64_t>() <= static_cast<std::int64_t>(std::numeric_limits<T>::max());
    if (!fits) w.Fail("out of range of an integer of " + std::to_string(sizeof(T) * 8) + " bits");
    return j.get<T>();
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!j.is_string()) w.Fail("expected text");
    return j.get<std::string>();
  } else {
    // a list or an array of the above
    if (!j.is_array()) w.Fail("expected a list");
    T out{};
    using E = typename T::value_type;
    if constexpr (requires(T t) { t.push_back(E{}); }) {
      for (size_t i = 0; i < j.size(); ++i) out.push_back(FromJsonValue<E>(j[i], w.At(i)));
    } else {
      if (j.size() != out.size()) w.Fail("expected " + std::to_string(out.size()) + " values");
      for (size_t i = 0; i < out.size(); ++i) out[i] = FromJsonValue<E>(j[i], w.At(i));
    }
    return out;
  }
}

template <class T>
constexpr bool kIsScalar = std::is_arithmetic_v<T> || std::is_same_v<T, std::string>;

// The range a field's name and unit give it: an integer in unit "1" (a
// count, a seed) is >= 0, a share (unit "1", named *_fraction or share_*) is
// in [0, 1]; in a list, each of its values.
template <class T>
void CheckRange(const T& v, const std::string& name, const std::string& unit, const Where& w) {
  if (unit != "1") return;
  if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    if constexpr (std::is_signed_v<T>) {
      if (v < 0) w.Fail("must be an integer >= 0, is " + std::to_string(v));
    }
  } else if constexpr (std::is_floating_point_v<T>) {
    const bool share = name.starts_with("share_") || name.ends_with("_fraction");
    if (share && !(v >= 0 && v <= 1)) w.Fail("a share, must be in [0, 1], is " + Json(v).dump());
  } else if constexpr (requires { typename T::value_type; } && !std::is_same_v<T, std::string>) {
    for (size_t i = 0; i < v.size(); ++i) CheckRange(v[i], name, unit, w.At(i));  // a list of them
  }
}

}  // namespace detail

// A member written as it is. Read back within the range its name and unit
// give it (detail::CheckRange).
template <class R, class T>
Field<R> Member(std::string name, std::string unit, std::string meaning, T R::*m) {
  Field<R> f{std::move(name),     std::move(unit), std::move(meaning), {}, {}, {},
             detail::kIsScalar<T>};
  f.write = [m](const R& r) { return detail::ToJsonValue(r.*m); };
  f.read = [m, name = f.name, unit = f.unit](R& r, const Json& j, const Where& w) {
    r.*m = detail::FromJsonValue<T>(j, w);
    detail::CheckRange(r.*m, name, unit, w);
  };
  return f;
}

// A number that may be infinite (the cost of transport of a robot that does
// not move): null in files means +infinity here. Every other number field
// refuses null.
template <class R>
Field<R> MemberOrInfinite(std::string name, std::string unit, std::string meaning, double R::*m) {
  Field<R> f{std::move(name), std::move(unit), std::move(meaning), {}, {}, {}, true};
  f.write = [m](const R& r) { return detail::ToJsonValue(r.*m); };
  f.read = [m](R& r, const Json& j, const Where& w) {
    r.*m =
        j.is_null() ? std::numeric_limits<double>::infinity() : detail::FromJsonValue<double>(j, w);
  };
  return f;
}

// A member in other units in files: file value = member * scale (a distance
// in m written in cm has scale 100).
template <class R>
Field<R> Scaled(std::string name, std::string unit, std::string meaning, double R::*m,
                double scale) {
  Field<R> f{std::move(name), std::move(unit), std::move(meaning), {}, {}, {}, true};
  f.write = [m, scale](const R& r) { return detail::ToJsonValue(r.*m * scale); };
  f.read = [m, scale](R& r, const Json& j, const Where& w) {
    r.*m = detail::FromJsonValue<double>(j, w) / scale;
  };
  return f;
}

// A value derived from the record (written, never read back).
template <class R>
Field<R> Derived(std::string name, std::string unit, std::string meaning,
                 std::function<Json(const R&)> write) {
  return Field<R>{
      std::move(name), std::move(unit), std::move(meaning), std::move(write), {}, {}, true};
}

// A field read and written by hand (an enum by its name, a vector as x, y, z).
template <class R>
Field<R> Custom(std::string name, std::string unit, std::string meaning,
                std::function<Json(const R&)> write,
                std::function<void(R&, const Json&, const Where&)> read, bool scalar = true) {
  return Field<R>{
      std::move(name), std::move(unit), std::move(meaning), std::move(write), std::move(read), {},
      scalar};
}

// An enum member written as its name in `names` (a NameTable, which must
// outlive the table); a name not in it is refused "<refusal>, allowed a, b".
template <class R, class E, class Names>
Field<R> NamedMember(std::string name, std::string meaning, E R::*m, const Names& names,
                     std::string refusal = "not allowed") {
  return Custom<R>(
      std::move(name), "", std::move(meaning), [m, &names](const R& r) { return Json(names(r.*m)); },
      [m, &names, refusal](R& r, const Json& j, const Where& w) {
        const auto e = names.Parse(detail::FromJsonValue<std::string>(j, w));
        if (!e) w.Fail(refusal + ", allowed " + names.List());
        r.*m = *e;
      });
}

// A std::optional member: written when it holds a value, read when the file
// has it.
template <class R, class T>
Field<R> OptionalMember(std::string name, std::string unit, std::string meaning,
                        std::optional<T> R::*m) {
  Field<R> f{std::move(name),     std::move(unit), std::move(meaning), {}, {}, {},
             detail::kIsScalar<T>};
  f.write = [m](const R& r) { return detail::ToJsonValue(*(r.*m)); };
  f.read = [m](R& r, const Json& j, const Where& w) { r.*m = detail::FromJsonValue<T>(j, w); };
  f.present = [m](const R& r) { return (r.*m).has_value(); };
  return f;
}

// A count that is at least 1 (a population, sines per motor): 0 refused too.
// For a list, each of its values.
template <class R>
Field<R> AtLeastOne(Field<R> f) {
  f.read = [read = std::move(f.read)](R& r, const Json& j, const Where& w) {
    const auto check = [](const Json& v, const Where& at) {
      if (v.is_number() && !(v.get<double>() >= 1)) at.Fail("must be >= 1, is " + v.dump());
    };
    if (j.is_array()) {
      for (size_t i = 0; i < j.size(); ++i) check(j[i], w.At(i));
    } else {
      check(j, w);
    }
    read(r, j, w);
  };
  return f;
}

// The field, then `check` on the record read so far (the fields before it
// in the table and this one): for what ties fields together (as many
// distances as values). `check` calls Where::Fail, given the field's place.
template <class R>
Field<R> Checked(Field<R> f, std::function<void(const R&, const Where&)> check) {
  f.read = [read = std::move(f.read), check = std::move(check)](R& r, const Json& j,
                                                                const Where& w) {
    read(r, j, w);
    check(r, w);
  };
  return f;
}

// The field only where `present` says so; a file without it leaves the
// member as it is.
template <class R>
Field<R> Optional(Field<R> f, std::type_identity_t<std::function<bool(const R&)>> present) {
  f.present = std::move(present);
  return f;
}

template <class R>
Json Write(const R& r, const Table<R>& table) {
  Json j = Json::object();
  for (const Field<R>& f : table) {
    if (f.present && !f.present(r)) continue;
    j[f.name] = f.write(r);
  }
  return j;
}

// The names of a table's fields (what a file may hold for it).
template <class R>
void AddNames(std::vector<std::string>& names, const Table<R>& table) {
  for (const Field<R>& f : table) names.push_back(f.name);
}

// Throws io::InputError "FILE: field 'PATH.KEY': unknown field, allowed ..."
// for a key of the object `j` not in `known`: a misspelt field is refused,
// never skipped.
void RefuseUnknownKeys(const Json& j, const std::vector<std::string>& known, const Where& where);

// Reads the fields of `table` from `j`, ignoring its other keys (for an
// object that holds several tables' fields; its reader refuses the rest
// with RefuseUnknownKeys). Throws as Read.
template <class R>
R ReadFields(const Json& j, const Table<R>& table, const Where& where, R r = R{}) {
  if (!j.is_object()) where.Fail("expected an object");
  for (const Field<R>& f : table) {
    if (!f.read) continue;
    const auto it = j.find(f.name);
    if (it == j.end()) {
      // an optional field may be absent only where the fields read before it
      // say it has no place (a healthy record has no reason)
      if (f.present && !f.present(r)) continue;
      where.At(f.name).Fail("missing");
    }
    f.read(r, *it, where.At(f.name));
  }
  // a derived field in the file must be what the record gives (it is not
  // read: a wrong one would otherwise pass unseen)
  for (const Field<R>& f : table) {
    if (f.read || !f.write) continue;
    const auto it = j.find(f.name);
    if (it == j.end() || (f.present && !f.present(r))) continue;
    const Json want = f.write(r);
    if (want != *it) {
      where.At(f.name).Fail("is " + it->dump() + ", the record's other fields give " + want.dump());
    }
  }
  return r;
}

// Throws io::InputError naming the file and the field when a field is
// missing or of the wrong type, out of its range, or not one of the table's,
// or the value is not an object.
template <class R>
R Read(const Json& j, const Table<R>& table, const Where& where, R r = R{}) {
  if (!j.is_object()) where.Fail("expected an object");
  r = ReadFields(j, table, where, std::move(r));
  // (after the fields: a misspelt one is reported as the field missing)
  std::vector<std::string> known;
  AddNames(known, table);
  RefuseUnknownKeys(j, known, where);
  return r;
}

// A record nested in another.
template <class R, class S>
Field<R> Nested(std::string name, std::string meaning, S R::*m, const Table<S>& (*table)()) {
  Field<R> f{std::move(name), "", std::move(meaning), {}, {}, {}, false};
  f.write = [m, table](const R& r) { return Write(r.*m, table()); };
  f.read = [m, table](R& r, const Json& j, const Where& w) { r.*m = Read<S>(j, table(), w); };
  return f;
}

// A list of records.
template <class R, class S>
Field<R> List(std::string name, std::string meaning, std::vector<S> R::*m,
              const Table<S>& (*table)()) {
  Field<R> f{std::move(name), "", std::move(meaning), {}, {}, {}, false};
  f.write = [m, table](const R& r) {
    Json a = Json::array();
    for (const S& s : r.*m) a.push_back(Write(s, table()));
    return a;
  };
  f.read = [m, table](R& r, const Json& j, const Where& w) {
    if (!j.is_array()) w.Fail("expected a list");
    (r.*m).clear();
    for (size_t i = 0; i < j.size(); ++i) (r.*m).push_back(Read<S>(j[i], table(), w.At(i)));
  };
  return f;
}

// A record that may be null in files (e.g. a match that found nothing).
template <class R, class S>
Field<R> NestedOrNull(std::string name, std::string meaning, std::optional<S> R::*m,
                      const Table<S>& (*table)()) {
  Field<R> f{std::move(name), "", std::move(meaning), {}, {}, {}, false};
  f.write = [m, table](const R& r) { return (r.*m) ? Write(*(r.*m), table()) : Json(nullptr); };
  f.read = [m, table](R& r, const Json& j, const Where& w) {
    if (j.is_null()) {
      (r.*m).reset();
    } else {
      r.*m = Read<S>(j, table(), w);
    }
  };
  return f;
}

// ---- CSV: one column per scalar field, in table order

template <class R>
std::string CsvHeader(const Table<R>& table) {
  std::string out;
  for (const Field<R>& f : table) {
    if (!f.scalar) continue;
    out += (out.empty() ? "" : ",") + f.name;
  }
  return out + "\n";
}

// A record file's text as JSON: throws io::InputError "FILE: malformed: ..."
// for text that is not JSON or not an object, and, when `format` is given,
// "FILE: format: expected 'FORMAT'" for a file without that "format".
Json ParseRecordFile(const std::string& text, const std::string& file,
                     const std::string& format = "");

// Numbers as JSON writes them (shortest round trip), text quoted where needed.
std::string CsvCell(const Json& v);

template <class R>
std::string CsvRow(const R& r, const Table<R>& table) {
  std::string out;
  bool first = true;
  for (const Field<R>& f : table) {
    if (!f.scalar) continue;
    out +=
        (first ? "" : ",") + ((f.present && !f.present(r)) ? std::string() : CsvCell(f.write(r)));
    first = false;
  }
  return out + "\n";
}

// The table as Markdown (name, unit, meaning), for documentation.
template <class R>
std::string FieldList(const Table<R>& table) {
  std::string out = "| field | unit | meaning |\n|---|---|---|\n";
  for (const Field<R>& f : table)
    out += "| " + f.name + " | " + f.unit + " | " + f.meaning + " |\n";
  return out;
}

}  // namespace tetrabot::io
