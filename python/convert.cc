#include "convert.h"

#include <climits>

#include "tetrabot/control/controller_io.h"
#include "tetrabot/model/spec_io.h"

namespace tetrabot::python {

py::object ToPython(const io::Json& j) {
  switch (j.type()) {
    case io::Json::value_t::object: {
      py::dict d;
      for (const auto& [key, value] : j.items()) d[py::str(key)] = ToPython(value);
      return d;
    }
    case io::Json::value_t::array: {
      py::list l;
      for (const io::Json& value : j) l.append(ToPython(value));
      return l;
    }
    case io::Json::value_t::string:
      return py::str(j.get<std::string>());
    case io::Json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case io::Json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case io::Json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case io::Json::value_t::number_float:
      return py::float_(j.get<double>());
    default:  // null (a non-finite number in a record), and what files never hold
      return py::none();
  }
}

io::Json ToJson(py::handle value, const std::string& where) {
  if (value.is_none()) return nullptr;
  // (bool before int: True is an int in Python)
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::int_>(value)) {
    int overflow = 0;
    const long long i = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
    if (overflow != 0) {
      throw py::value_error(where + ": the integer " + py::str(value).cast<std::string>() +
                            " does not fit 64 bits");
    }
    return i;
  }
  if (py::isinstance<py::float_>(value)) return value.cast<double>();
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::dict>(value)) {
    io::Json j = io::Json::object();
    for (const auto& [key, item] : value.cast<py::dict>()) {
      if (!py::isinstance<py::str>(key)) {
        throw py::type_error(where + ": the key " + py::repr(key).cast<std::string>() +
                             " is not text");
      }
      const std::string k = key.cast<std::string>();
      j[k] = ToJson(item, where + "." + k);
    }
    return j;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    io::Json j = io::Json::array();
    size_t i = 0;
    for (const py::handle item : value) j.push_back(ToJson(item, where + "[" + std::to_string(i++) + "]"));
    return j;
  }
  // NumPy arrays and scalars: their Python values
  if (py::hasattr(value, "tolist") && py::hasattr(value, "dtype")) {
    return ToJson(value.attr("tolist")(), where);
  }
  throw py::type_error(where + ": a " + py::str(value.get_type().attr("__name__")).cast<std::string>() +
                       " is not a value of a file (allowed: dict, list, tuple, number, str, bool, "
                       "None, NumPy arrays)");
}

py::array_t<double> ToArray(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

std::vector<std::vector<double>> RowsOf(py::handle array, const std::string& where) {
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  const Array a = Array::ensure(array);
  if (!a) throw py::type_error(where + ": expected a 2-D array of numbers (one genome a row)");
  if (a.ndim() != 2) {
    throw py::value_error(where + ": expected a 2-D array (one genome a row), got " +
                          std::to_string(a.ndim()) + " dimensions");
  }
  const auto rows = a.shape(0), cols = a.shape(1);
  std::vector<std::vector<double>> out(rows);
  for (py::ssize_t i = 0; i < rows; ++i) out[i].assign(a.data(i, 0), a.data(i, 0) + cols);
  return out;
}

bool IsPath(py::handle value) {
  return py::isinstance<py::str>(value) ||
         py::isinstance(value, py::module_::import("os").attr("PathLike"));
}

std::string PathOf(py::handle value) {
  return py::str(py::module_::import("os").attr("fspath")(value)).cast<std::string>();
}

model::RobotSpec SpecOf(py::handle robot, const std::string& name) {
  if (py::isinstance<model::RobotSpec>(robot)) return robot.cast<model::RobotSpec>();
  if (py::isinstance<py::dict>(robot)) return model::ParseRobotSpec(ToJson(robot, name).dump(), name);
  if (IsPath(robot)) return model::ResolveRobotSpec(PathOf(robot));
  throw py::type_error(name + ": expected a RobotSpec, a dict, a YAML file or a built-in robot's name");
}

std::string SpecSource(py::handle robot, const std::string& name) {
  return IsPath(robot) ? PathOf(robot) : name;
}

control::Controller ControllerOf(py::handle controller, const std::string& name,
                                 std::string& source) {
  source = name;
  if (py::isinstance<control::Controller>(controller)) return controller.cast<control::Controller>();
  if (py::isinstance<py::dict>(controller)) {
    return control::ParseController(ToJson(controller, name).dump(), name);
  }
  if (IsPath(controller)) {
    source = PathOf(controller);
    return control::ResolveController(source);
  }
  // a genome: a 1-D array or a list of numbers
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  const Array a = Array::ensure(controller);
  if (!a || a.ndim() != 1) {
    throw py::type_error(name + ": expected a Controller, a dict, a JSON file, a built-in "
                                "controller's name or a genome (a 1-D array of numbers)");
  }
  return control::ControllerOfGenome(std::vector<double>(a.data(), a.data() + a.size()), name);
}

}  // namespace tetrabot::python
