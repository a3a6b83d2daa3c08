// tetrabot robot show | default: the compiled model, and the default spec as YAML.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "tetrabot/model/model.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/sim/mujoco/contact.h"
#include "tetrabot/sim/ode/contact.h"

namespace tetrabot::cli {
namespace {

nlohmann::ordered_json Vec(const model::Vec3& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::ordered_json Mat(const model::Mat3& m) {
  return {Vec(m.row(0).transpose()), Vec(m.row(1).transpose()), Vec(m.row(2).transpose())};
}

int Show(const std::string& robot, bool json) {
  const model::RobotSpec spec = model::ResolveRobotSpec(robot);
  const model::Model m = model::Compile(spec, robot);
  const model::Equilibrium& eq = m.equilibrium;
  const sim::ode::SoftContact ec = sim::ode::ContactSoftness(spec.contact, spec.simulation.dt);
  const sim::mujoco::Contacts mc = sim::mujoco::ContactsFor(m, spec.simulation.dt);
  const auto mujoco_pair = [](const sim::mujoco::SoftContact& p) {
    return nlohmann::ordered_json{{"solref", {-p.stiffness, -p.damping}}, {"impedance", p.impedance}};
  };
  if (json) {
    nlohmann::ordered_json j;
    j["name"] = spec.name;
    j["frame"] = {{"mass_kg", m.frame_mass},
                  {"inertia_kg_m2", Mat(m.frame_inertia)},
                  {"vertex_mass_kg", m.vertex_mass},
                  {"tube_mass_kg", m.tube_mass},
                  {"centroid_to_vertex_m", m.centroid_to_vertex}};
    nlohmann::ordered_json verts = nlohmann::ordered_json::array();
    for (const auto& v : m.vertices) verts.push_back(Vec(v));
    j["frame"]["vertices_m"] = verts;
    j["sphere"] = {{"mass_kg", m.sphere_mass}, {"inertia_kg_m2", Mat(m.sphere_inertia)}};
    j["spring"] = {{"stiffness_N_per_m", m.spring_stiffness},
                   {"rest_length_m", m.spring_rest_length},
                   {"damping_Ns_per_m", m.spring_damping},
                   {"length_sphere_centred_m", m.spring_length_centred}};
    j["equilibrium"] = {{"sphere_offset_m", Vec(eq.sphere_offset)},
                        {"sag_m", eq.sag},
                        {"spring_length_m", eq.spring_length},
                        {"spring_tension_N", eq.spring_tension},
                        {"stiffness_N_per_m", Mat(eq.stiffness)},
                        {"frequencies_frame_fixed_hz", Vec(eq.frequencies_hz)},
                        {"frame_height_m", eq.frame_height},
                        {"contact_compression_m", eq.contact_compression},
                        {"floor_clearance_m", eq.floor_clearance}};
    j["frequencies"] = {{"no_gravity_frame_fixed_hz", m.free_frequency_hz},
                        {"eq4_sphere_hz", m.eq4_sphere_hz},
                        {"eq4_frame_hz", m.eq4_frame_hz}};
    j["contact"] = {{"erp", ec.erp}, {"cfm", ec.cfm}, {"dt_s", spec.simulation.dt}};
    j["contact"]["mujoco"] = {{"frame_ground", mujoco_pair(mc.frame_ground)},
                              {"sphere_ground", mujoco_pair(mc.sphere_ground)},
                              {"sphere_frame", mujoco_pair(mc.sphere_frame)},
                              {"impratio", mc.impratio}};
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::printf("robot %s\n\n", spec.name.c_str());
  std::printf("frame     %.3f kg (4 vertices x %.4f kg, 6 tubes x %.4f kg), side %.3f m\n",
              m.frame_mass, m.vertex_mass, m.tube_mass, spec.frame.side_length);
  std::printf("          inertia about centroid %.5f %.5f %.5f kg m^2 (isotropic)\n",
              m.frame_inertia(0, 0), m.frame_inertia(1, 1), m.frame_inertia(2, 2));
  std::printf("          centroid to vertex %.4f m; vertex radius %.3f m, tube radius %.3f m\n",
              m.centroid_to_vertex, spec.frame.vertex_radius, spec.frame.tube_radius);
  std::printf("sphere    %.3f kg, radius %.3f m, inertia %.5f kg m^2\n", m.sphere_mass,
              spec.sphere.radius, m.sphere_inertia(0, 0));
  std::printf("springs   k %.1f N/m, rest length %.4f m, damping %.3g N s/m\n", m.spring_stiffness,
              m.spring_rest_length, m.spring_damping);
  std::printf("          length with sphere centred %.4f m (pre-stretch %.4f m)\n",
              m.spring_length_centred, m.spring_length_centred - m.spring_rest_length);
  std::printf(
      "servos    disk radius %.3f m at %.3f m from the sphere centre; %.3g rad/s, %.3g "
      "rad/s^2, range [%.3g, %.3g] rad\n",
      spec.actuator.disk_radius, spec.actuator.disk_offset, spec.actuator.max_speed,
      spec.actuator.max_acceleration, spec.actuator.angle_min, spec.actuator.angle_max);
  std::printf(
      "contact   mu %.3g / %.3g, kp %.4g N/m, kd %.4g N s/m per point at dt %.3g ms\n"
      "          ODE: ERP %.4f, CFM %.4g\n",
      spec.contact.mu, spec.contact.mu2, spec.contact.stiffness, spec.contact.damping,
      spec.simulation.dt * 1e3, ec.erp, ec.cfm);
  std::printf(
      "          MuJoCo: solref (-k, -b) frame-ground (%.4g, %.4g), sphere-ground (%.4g, %.4g), "
      "sphere-frame (%.4g, %.4g); impedance %.4f / %.4f / %.4f; impratio %.3g\n"
      "          native: the spec's kp and kd as a penalty per point, friction pyramid mu "
      "along x, mu2 along y\n\n",
      -mc.frame_ground.stiffness, -mc.frame_ground.damping, -mc.sphere_ground.stiffness,
      -mc.sphere_ground.damping, -mc.sphere_frame.stiffness, -mc.sphere_frame.damping,
      mc.frame_ground.impedance, mc.sphere_ground.impedance, mc.sphere_frame.impedance,
      mc.impratio);
  std::printf("static equilibrium (frame at rest on three vertices, motors at 0)\n");
  std::printf("  sphere sag            %.2f mm below the centroid\n", eq.sag * 1e3);
  std::printf("  spring tensions       top %.3f N, base %.3f %.3f %.3f N\n", eq.spring_tension[0],
              eq.spring_tension[1], eq.spring_tension[2], eq.spring_tension[3]);
  std::printf("  spring lengths        top %.4f m, base %.4f m\n", eq.spring_length[0],
              eq.spring_length[1]);
  std::printf("  frame centroid height %.4f m (contacts compressed %.2f mm)\n", eq.frame_height,
              eq.contact_compression * 1e3);
  std::printf("  sphere floor clearance %.2f mm\n\n", eq.floor_clearance * 1e3);
  std::printf("natural frequencies of the sphere on its springs\n");
  std::printf("  paper eq. (4): sqrt(4k/m_s) %.3f Hz, sqrt(4k/m_f) %.3f Hz\n", m.eq4_sphere_hz,
              m.eq4_frame_hz);
  std::printf("  linearised, frame fixed, no gravity   %.3f Hz (stiffness %.1f N/m, isotropic)\n",
              m.free_frequency_hz, m.free_stiffness);
  std::printf("  linearised, frame fixed, gravity      %.3f %.3f %.3f Hz (translation)\n",
              eq.frequencies_hz[0], eq.frequencies_hz[1], eq.frequencies_hz[2]);
  return kExitOk;
}

}  // namespace

void AddRobot(CLI::App& app, Action& action) {
  CLI::App* robot = app.add_subcommand("robot", "inspect robot specs");
  robot->require_subcommand(1);
  auto name = std::make_shared<std::string>("default");
  auto json = std::make_shared<bool>(false);
  CLI::App* show = robot->add_subcommand("show", "print the compiled model");
  show->add_option("--robot", *name, "robot spec file or built-in name")->capture_default_str();
  show->add_flag("--json", *json, "print as JSON");
  show->callback([name, json, &action] { action = [name, json] { return Show(*name, *json); }; });
  CLI::App* def = robot->add_subcommand(
      "default", "print the embedded default spec as YAML, every field with unit and source");
  def->callback([&action] {
    action = [] {
      std::cout << model::ToYaml(model::RobotSpec{});
      return kExitOk;
    };
  });
  CLI::App* ranges = robot->add_subcommand(
      "ranges", "print every spec field's allowed range and where it comes from (Markdown)");
  ranges->callback([&action] {
    action = [] {
      std::cout << model::RangesMarkdown();
      return kExitOk;
    };
  });
}

}  // namespace tetrabot::cli
