// The result objects: attribute access to a record's fields (r.distance_cm),
// with their units and meanings beside (r.units['distance_cm'] == 'cm').
#include "bindings.h"
#include "results.h"

namespace tetrabot::python {
namespace {

// a field's value; an attribute error (r.name) or a key error (r["name"]) naming the fields
template <class Error>
py::object Field(const Record& r, const std::string& name) {
  const py::str key(name);
  if (!r.values.contains(key)) {
    throw Error("no field '" + name + "' (fields: " +
                py::str(", ").attr("join")(r.values).cast<std::string>() + ")");
  }
  return r.values[key];
}

std::string Repr(const char* type, const Record& r) {
  std::string out = std::string("<tetrabot.") + type;
  for (const auto& [key, value] : r.values) {
    const std::string unit = r.units[key].cast<std::string>();
    const std::string text = py::isinstance<py::array>(value)
                                 ? "array" + py::str(value.attr("shape")).cast<std::string>()
                                 : py::repr(value).cast<std::string>();
    out += " " + key.cast<std::string>() + "=" + text + (unit.empty() || unit == "1" ? "" : " " + unit);
  }
  return out + ">";
}

}  // namespace

void AddRecords(py::module_& m) {
  py::class_<Record>(m, "Record",
                     "A result record: each field by name as an attribute or item, with its unit "
                     "(units) and meaning (meanings), as the library's field table has them")
      .def_readonly("values", &Record::values, "every field's value by name, in the table's order")
      .def_readonly("units", &Record::units, "every field's unit by name ('1': a count or share)")
      .def_readonly("meanings", &Record::meanings, "every field's meaning by name")
      .def("__getattr__", &Field<py::attribute_error>)
      .def("__getitem__", &Field<py::key_error>)
      .def("__contains__", [](const Record& r, const std::string& k) { return r.values.contains(k); })
      .def("__iter__", [](const Record& r) { return r.values.attr("__iter__")(); })
      .def("__len__", [](const Record& r) { return py::len(r.values); })
      .def("keys", [](const Record& r) { return r.values.attr("keys")(); })
      .def("as_dict", [](const Record& r) { return py::dict(r.values); }, "a copy of values")
      .def("__dir__", [](const Record& r) { return py::list(r.values); })
      .def("__repr__", [](const Record& r) { return Repr("Record", r); });

  py::class_<SimulationResult, Record>(
      m, "SimulationResult",
      "One episode (tetrabot.simulate): every field of `tetrabot simulate --json`'s record "
      "(distance_cm, speed_m_per_min, healthy, status, ...) with its unit, the engine, the "
      "controller, and with trajectory=True the trajectory: a Record of NumPy arrays, one row a "
      "recorded step")
      .def_readonly("engine", &SimulationResult::engine)
      .def_readonly("controller", &SimulationResult::controller)
      .def_readonly("trajectory", &SimulationResult::trajectory)
      .def("__repr__", [](const SimulationResult& r) { return Repr("SimulationResult", r); });

  py::class_<EvolveResult, Record>(
      m, "EvolveResult",
      "How an evolve run ended (tetrabot.evolve, tetrabot.resume): every field of its "
      "result.json (reason, finished, generations, counts, best_fitness_cm, ...) with its unit, "
      "its directory and the best genome")
      .def_readonly("dir", &EvolveResult::dir, "the run directory (resume it with tetrabot.resume)")
      .def_readonly("best_genome", &EvolveResult::best_genome,
                    "the best controller's genome (also in dir/best.json)")
      .def("__repr__", [](const EvolveResult& r) { return Repr("EvolveResult", r); });
}

}  // namespace tetrabot::python
