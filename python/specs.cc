// Robot specs, compiled models and controllers: loaded from a dict, a file
// or a built-in name by the library's readers, their fields read back.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "convert.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/model/model.h"
#include "tetrabot/model/spec_io.h"

namespace tetrabot::python {
namespace {

using model::Vec3;

// N vectors as an N x 3 array
template <size_t N>
py::array_t<double> Rows(const std::array<Vec3, N>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(N), py::ssize_t{3}});
  auto r = a.mutable_unchecked<2>();
  for (size_t i = 0; i < N; ++i) {
    for (int k = 0; k < 3; ++k) r(i, k) = v[i][k];
  }
  return a;
}
template <size_t N>
py::array_t<double> Values(const std::array<double, N>& v) {
  return ToArray(std::vector<double>(v.begin(), v.end()));
}

py::dict EquilibriumDict(const model::Equilibrium& e) {
  py::dict d;
  d["sphere_offset"] = e.sphere_offset;
  d["sag"] = e.sag;
  d["spring_length"] = Values(e.spring_length);
  d["spring_tension"] = Values(e.spring_tension);
  d["residual_torque"] = e.residual_torque;
  d["stiffness"] = e.stiffness;
  d["frequencies_hz"] = e.frequencies_hz;
  d["floor_clearance"] = e.floor_clearance;
  d["frame_height"] = e.frame_height;
  d["contact_compression"] = e.contact_compression;
  return d;
}

py::list MountList(const model::Model& m) {
  py::list l;
  for (const model::Mount& mount : m.mounts) {
    py::dict d;
    d["centre"] = mount.centre;
    d["u"] = mount.u;
    d["w"] = mount.w;
    d["radius"] = mount.radius;
    l.append(d);
  }
  return l;
}

// the spec's real-valued fields (its field table's), by YAML path
py::dict SpecFields(const model::RobotSpec& spec, bool units) {
  model::RobotSpec s = spec;
  py::dict d;
  for (const std::string& path : model::NumberFieldPaths()) {
    const model::NumberField f = *model::FindNumberField(s, path);
    d[py::str(path)] = units ? py::object(py::str(f.unit)) : py::object(py::float_(*f.value));
  }
  return d;
}

}  // namespace

void AddSpecs(py::module_& m) {
  py::class_<model::RobotSpec>(m, "RobotSpec",
                               "An editable robot spec, validated (tetrabot.load_robot). Its "
                               "fields: to_yaml() (all of them), fields and units (the real-valued "
                               "ones by YAML path).")
      .def_readonly("name", &model::RobotSpec::name, "the robot's name")
      .def_property_readonly(
          "fields", [](const model::RobotSpec& s) { return SpecFields(s, false); },
          "the real-valued fields by YAML path ('contact.mu': 5.0), in the spec's order")
      .def_property_readonly(
          "units", [](const model::RobotSpec& s) { return SpecFields(s, true); },
          "each real-valued field's unit by YAML path")
      .def("to_yaml", &model::ToYaml,
           "the spec as complete YAML with a comment on every field (reads back bit for bit)")
      .def("__repr__",
           [](const model::RobotSpec& s) { return "<tetrabot.RobotSpec '" + s.name + "'>"; });

  m.def(
      "load_robot", [](py::handle robot) { return SpecOf(robot); }, py::arg("robot") = "default",
      "A robot spec from a dict (a robot file's fields: format, version, then every field or "
      "'extends' and the changed ones), a YAML file or a built-in robot's name "
      "(tetrabot.robot_names()). Raises ValueError with the CLI's message for a bad spec.");
  m.def("robot_names", &model::BuiltinRobotNames, "the built-in robots' names, 'default' first");

  py::class_<model::Model, std::shared_ptr<model::Model>>(
      m, "Model",
      "A compiled robot (tetrabot.compile): immutable; SI units (kg, m, s, N, rad), vectors in "
      "the frame's body frame (z up, vertex 0 on top)")
      .def_property_readonly("spec", [](const model::Model& x) { return x.spec; },
                             "the spec it was compiled from")
      .def_readonly("frame_mass", &model::Model::frame_mass, "kg")
      .def_readonly("frame_inertia", &model::Model::frame_inertia,
                    "kg*m^2, about the centroid, body frame (3 x 3)")
      .def_property_readonly("vertices", [](const model::Model& x) { return Rows(x.vertices); },
                             "m, vertex centres, body frame (4 x 3)")
      .def_readonly("edges", &model::Model::edges, "vertex indices of each tube (6 pairs)")
      .def_readonly("centroid_to_vertex", &model::Model::centroid_to_vertex, "m")
      .def_readonly("vertex_mass", &model::Model::vertex_mass, "kg, each vertex sphere")
      .def_readonly("tube_mass", &model::Model::tube_mass, "kg, each tube")
      .def_readonly("sphere_mass", &model::Model::sphere_mass, "kg")
      .def_readonly("sphere_inertia", &model::Model::sphere_inertia, "kg*m^2 (3 x 3)")
      .def_property_readonly("mounts", &MountList,
                             "each spring's mount disk: centre (m), u, w (unit), radius (m)")
      .def_readonly("spring_stiffness", &model::Model::spring_stiffness, "N/m")
      .def_readonly("spring_rest_length", &model::Model::spring_rest_length, "m")
      .def_readonly("spring_damping", &model::Model::spring_damping, "N*s/m")
      .def_readonly("spring_length_centred", &model::Model::spring_length_centred,
                    "m, with the sphere centred, motors at 0")
      .def_property_readonly(
          "equilibrium", [](const model::Model& x) { return EquilibriumDict(x.equilibrium); },
          "the static equilibrium at rest: sphere_offset (m), sag (m), spring_length (m), "
          "spring_tension (N), residual_torque (N*m), stiffness (N/m, 3 x 3), frequencies_hz "
          "(Hz), floor_clearance (m), frame_height (m), contact_compression (m)")
      .def_readonly("free_stiffness", &model::Model::free_stiffness,
                    "N/m, the sphere's, frame fixed, no gravity")
      .def_readonly("free_frequency_hz", &model::Model::free_frequency_hz, "Hz")
      .def_readonly("eq4_sphere_hz", &model::Model::eq4_sphere_hz,
                    "Hz, the paper's equation (4), sqrt(4k/m_s)")
      .def_readonly("eq4_frame_hz", &model::Model::eq4_frame_hz,
                    "Hz, the paper's equation (4), sqrt(4k/m_f)")
      .def("__repr__", [](const model::Model& x) {
        return "<tetrabot.Model of '" + x.spec.name + "'>";
      });

  m.def(
      "compile",
      [](py::handle robot) {
        const model::RobotSpec spec = SpecOf(robot);
        const std::string source = SpecSource(robot);
        py::gil_scoped_release release;
        return std::make_shared<model::Model>(model::Compile(spec, source));
      },
      py::arg("robot") = "default",
      "The compiled model of a robot (a RobotSpec or what load_robot takes).");

  py::class_<control::Controller>(
      m, "Controller",
      "A sine-sum controller (equation 5): genome in control/controller.h's layout, "
      "gene[(motor * n + term) * 4 + param], param A offset (rad), B amplitude (rad), "
      "C frequency (rad/s), D phase (rad)")
      .def_readonly("sines_per_motor", &control::Controller::sines_per_motor)
      .def_property_readonly("genome",
                             [](const control::Controller& c) { return ToArray(c.genome); })
      .def_readonly("permutation", &control::Controller::permutation,
                    "motor i is driven by channel permutation[i]")
      .def("to_json", &control::ToJson,
           "the controller file's JSON (tetrabot simulate --controller reads it; exact)")
      .def("__repr__", [](const control::Controller& c) {
        return "<tetrabot.Controller, " + std::to_string(c.sines_per_motor) + " sines per motor>";
      });

  m.def(
      "load_controller",
      [](py::handle controller) {
        std::string source;
        return ControllerOf(controller, "controller", source);
      },
      py::arg("controller"),
      "A controller from a dict (a controller file's fields), a JSON file (an evolve run's "
      "best.json), a built-in name ('demo') or a genome (an array of 16 n numbers).");

  m.def(
      "genome_bounds",
      [](py::handle robot, py::object sines_per_motor) {
        const model::RobotSpec spec = SpecOf(robot);
        const int n = sines_per_motor.is_none() ? spec.genome.sines_per_motor
                                                : sines_per_motor.cast<int>();
        // (the library's check of a controller's sines per motor)
        control::Validate(control::ZeroController(n), "genome_bounds");
        const control::GenomeBounds b = control::Bounds(spec.genome, n);
        return py::make_tuple(ToArray(b.lower), ToArray(b.upper));
      },
      py::arg("robot") = "default", py::arg("sines_per_motor") = py::none(),
      "(lower, upper): each gene's bounds from the robot's genome section, for n sines per "
      "motor (default: the spec's genome.sines_per_motor), the search space of evolve.");
}

}  // namespace tetrabot::python
