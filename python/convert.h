// Conversions between the library's values and Python's, shared by the
// module's bindings (python/*.cc): JSON values both ways, a result record
// (a field table's values with their units and meanings), NumPy arrays, and
// the inputs a user may give as a dict, a file or a built-in name. Nothing
// here decides anything: what a value means is the library's.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "tetrabot/control/controller.h"
#include "tetrabot/io/record.h"
#include "tetrabot/model/spec.h"

namespace tetrabot::python {

namespace py = pybind11;

// ---------------------------------------------------------------- JSON
// A JSON value as Python's (objects as dicts in their order, null as None).
py::object ToPython(const io::Json& j);
// A Python value as JSON: dicts (text keys), lists and tuples, numbers,
// text, True/False, None, and NumPy arrays and scalars (as lists and
// numbers). Throws py::type_error naming `where` for anything else.
io::Json ToJson(py::handle value, const std::string& where);

// ---------------------------------------------------------------- records
// The fields of a result record by name (Python: tetrabot.Record): each
// value with its unit and meaning, from the record's field table.
struct Record {
  py::dict values;
  py::dict units;
  py::dict meanings;
};

// The fields of `r` that its table writes (optional parts only when present).
template <class R>
Record RecordOf(const R& r, const io::Table<R>& table) {
  Record out;
  const io::Json j = io::Write(r, table);
  for (const io::Field<R>& f : table) {
    if (!j.contains(f.name)) continue;
    const py::str name(f.name);
    out.values[name] = ToPython(j[f.name]);
    out.units[name] = f.unit;
    out.meanings[name] = f.meaning;
  }
  return out;
}

// ---------------------------------------------------------------- arrays
py::array_t<double> ToArray(const std::vector<double>& v);
// The rows of a 2-D array of numbers (one genome a row). Throws
// py::value_error naming `where` for another shape.
std::vector<std::vector<double>> RowsOf(py::handle array, const std::string& where);

// ---------------------------------------------------------------- inputs
// A str or os.PathLike, as a path or a name.
bool IsPath(py::handle value);
std::string PathOf(py::handle value);

// A robot spec given as a RobotSpec, a dict (the file's fields; `name`
// names it in messages), a YAML file or a built-in robot's name.
model::RobotSpec SpecOf(py::handle robot, const std::string& name = "robot");
// Where a robot spec came from, as the library's messages name it.
std::string SpecSource(py::handle robot, const std::string& name = "robot");

// A controller given as a Controller, a dict (a controller file's fields),
// a JSON file, a built-in controller's name, or a genome (an array of
// numbers in control/controller.h's layout). `source` receives where it came
// from, as the library's messages name it.
control::Controller ControllerOf(py::handle controller, const std::string& name,
                                 std::string& source);

}  // namespace tetrabot::python
