#include "tetrabot/model/spec.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "spec_fields.h"
#include "tetrabot/io/error.h"

namespace tetrabot::model {
namespace {

using io::yaml::Num;

void Require(bool ok, const std::string& source, const char* field, const std::string& why) {
  if (!ok) throw io::InputError(source + ": field '" + field + "': " + why);
}

// Finds the real-valued fields of the table.
struct NumberFinder {
  std::string_view path;  // the one wanted; empty: collect all
  std::optional<NumberField> found;
  std::vector<std::string> paths;
  void Section(const char*, const char*) {}
  void Field(const char* p, double& x, io::yaml::Range r, const char* unit, const char*) {
    paths.emplace_back(p);
    if (path == p) found = NumberField{&x, r.min, r.max, r.open_min, unit};
  }
  template <class T>
  void Field(const char*, T&, io::yaml::Range, const char*, const char*) {}
  void Choice(const char*, std::string&, std::initializer_list<const char*>, const char*) {}
};

}  // namespace

std::optional<NumberField> FindNumberField(RobotSpec& spec, std::string_view path) {
  NumberFinder f{path, std::nullopt, {}};
  detail::VisitSpecFields(f, spec);
  return f.found;
}

std::vector<std::string> NumberFieldPaths() {
  RobotSpec spec;
  NumberFinder f{{}, std::nullopt, {}};
  detail::VisitSpecFields(f, spec);
  return f.paths;
}

void Validate(const RobotSpec& s, const std::string& source) {
  io::yaml::RangeChecker checker{source};
  detail::VisitSpecFields(checker, s);

  // relations between fields: the parts must fit together
  const double a = s.frame.side_length;
  const double centroid_to_vertex = a * std::sqrt(6.0) / 4.0;
  const double centroid_to_edge = a / (2.0 * std::sqrt(2.0));
  Require(s.frame.vertex_radius < a / 2.0, source, "frame.vertex_radius",
          "must be < half the side length (" + Num(a / 2.0) + " m)");
  Require(s.frame.tube_radius <= s.frame.vertex_radius, source, "frame.tube_radius",
          "must be <= frame.vertex_radius (" + Num(s.frame.vertex_radius) + " m)");
  Require(s.sphere.radius + s.frame.tube_radius < centroid_to_edge, source, "sphere.radius",
          "must be < " + Num(centroid_to_edge - s.frame.tube_radius) +
              " m so that the sphere fits inside the frame's edges");
  const double rest_span = centroid_to_vertex - s.actuator.disk_offset - s.actuator.disk_radius;
  Require(rest_span > 0.0, source, "actuator.disk_offset",
          "disk_offset + disk_radius must be < " + Num(centroid_to_vertex) +
              " m, the centre-to-vertex distance");
  Require(s.spring.rest_length < rest_span, source, "spring.rest_length",
          "must be < " + Num(rest_span) +
              " m, the spring's length with the sphere centred (a slack spring cannot hold it)");
  Require(s.actuator.angle_min < s.actuator.angle_max, source, "actuator.angle_min",
          "must be < actuator.angle_max (" + Num(s.actuator.angle_max) + " rad)");
  // the robot settles with every servo at angle 0 (sim::Start)
  Require(s.actuator.angle_min <= 0.0, source, "actuator.angle_min",
          Num(s.actuator.angle_min) + " rad leaves out the rest angle, allowed [-6.3, 0] rad");
  Require(s.actuator.angle_max >= 0.0, source, "actuator.angle_max",
          Num(s.actuator.angle_max) + " rad leaves out the rest angle, allowed [0, 6.3] rad");
  // a gene whose bounds meet has no range to search (the optimisers scale
  // their steps by it)
  const auto bounds = [&](double lo, double hi, const char* field, const char* other,
                          double range_min, const char* unit) {
    Require(lo < hi, source, field,
            Num(lo) + " " + unit + " must be < " + other + " (" + Num(hi) + " " + unit +
                "), allowed [" + Num(range_min) + ", " + Num(hi) + ") " + unit);
  };
  bounds(s.genome.offset_min, s.genome.offset_max, "genome.offset_min", "genome.offset_max", -6.3,
         "rad");
  bounds(s.genome.amplitude_min, s.genome.amplitude_max, "genome.amplitude_min",
         "genome.amplitude_max", -6.3, "rad");
  bounds(s.genome.frequency_min, s.genome.frequency_max, "genome.frequency_min",
         "genome.frequency_max", 0.0, "rad/s");
  bounds(s.genome.phase_min, s.genome.phase_max, "genome.phase_min", "genome.phase_max", -12.6,
         "rad");

  // springs damped past critical are dashpots
  const double critical = CriticalSpringDamping(s);
  Require(s.spring.damping <= critical, source, "spring.damping",
          Num(s.spring.damping) + " N*s/m is past critical damping, allowed [0, " +
              Num(critical) + "] N*s/m (sqrt(3 k m_r), m_r the reduced mass)");

  // The robot at rest presses three vertices into the ground by the static
  // compression (episodes start there); a bound at or below it would call
  // standing still unhealthy. The rule asks for twice it, a margin for a
  // gait's dynamic loads (a load arriving at once doubles the depth).
  const double sink = 2.0 * (s.frame.mass + s.sphere.mass) * s.simulation.gravity / 3.0 /
                      s.contact.stiffness;
  Require(s.health.max_penetration > sink, source, "health.max_penetration",
          Num(s.health.max_penetration) +
              " m is within twice the robot's static contact compression, allowed (" +
              Num(sink) + ", 1] m");

  if (s.actuator.servo == ServoKind::kDc) {
    // a motor's torque constant cannot exceed its back-EMF constant (energy
    // is conserved): T_stall / I_stall <= V / w_no_load
    const double most = s.actuator.rated_voltage * s.actuator.stall_current;
    Require(s.actuator.stall_torque * s.actuator.no_load_speed <= most, source,
            "actuator.stall_torque",
            "stall_torque x no_load_speed = " +
                Num(s.actuator.stall_torque * s.actuator.no_load_speed) +
                " W must be <= rated_voltage x stall_current = " + Num(most) +
                " W (a motor's torque constant cannot exceed its back-EMF constant), allowed "
                "[0.01, " + Num(most / s.actuator.no_load_speed) + "] N*m");
  }
  CheckTimeStep(s, s.simulation.dt, source + ": field 'simulation.dt'");
}

namespace {

// The largest step h with (w h)^2 + 2 g h <= 1 for w^2 = k/m, g = c/m.
double StableStep(double k, double c, double m) {
  const double w2 = k / m;
  const double g = c / m;
  return (std::sqrt(g * g + w2) - g) / w2;
}

}  // namespace

double ReducedMass(const RobotSpec& s) {
  return s.frame.mass * s.sphere.mass / (s.frame.mass + s.sphere.mass);
}

double CriticalSpringDamping(const RobotSpec& s) {
  return std::sqrt(3.0 * s.spring.stiffness * ReducedMass(s));
}

void CheckTimeStep(const RobotSpec& s, double dt, const std::string& what) {
  const auto refuse = [&](double most, const std::string& why) {
    throw io::InputError(what + ": " + Num(dt) + " s " + why +
                         ", allowed [" + Num(kMinTimeStep) + ", " + Num(most) + "] s");
  };
  if (!(std::isfinite(dt) && dt >= kMinTimeStep && dt <= kMaxTimeStep)) {
    refuse(kMaxTimeStep, "is out of range");
  }
  // The frame on its four vertex contacts (one point each in the native
  // engine, whatever max_contacts): 4k and 4c on the frame's mass bound its
  // vertical and rocking modes (about 3.9 k/m for the prototype's frame).
  const double contact =
      StableStep(4.0 * s.contact.stiffness, 4.0 * s.contact.damping, s.frame.mass);
  if (contact < kMinTimeStep) {
    throw io::InputError(what + ": no time step suits this contact (stiffness " +
                         Num(s.contact.stiffness) + " N/m, damping " + Num(s.contact.damping) +
                         " N*s/m on a " + Num(s.frame.mass) +
                         " kg frame would need one below " + Num(kMinTimeStep) +
                         " s): lower contact.stiffness or contact.damping");
  }
  if (dt > contact) {
    refuse(contact,
           "is too long for the contact (4 vertices' stiffness and damping on the frame's "
           "mass: (w dt)^2 + 2 (c/m) dt must be <= 1, a quarter of semi-implicit Euler's "
           "limit)");
  }
  const double springs =
      StableStep(4.0 * s.spring.stiffness, 4.0 * s.spring.damping, ReducedMass(s));
  if (springs < kMinTimeStep) {
    throw io::InputError(what + ": no time step suits these springs: lower spring.stiffness");
  }
  if (dt > springs) {
    refuse(springs,
           "is too long for the springs (four on the reduced mass: (w dt)^2 + 2 (c/m) dt must "
           "be <= 1, a quarter of semi-implicit Euler's limit)");
  }
  if (s.genome.frequency_max > 0.0) {
    const double drive = std::numbers::pi / 4.0 / s.genome.frequency_max;
    if (dt > drive) {
      refuse(drive, "is too long for genome.frequency_max (8 steps a period at the least)");
    }
  }
}

void CheckEpisodeSteps(double duration, double dt, const std::string& what) {
  const double steps = duration / dt;
  if (!(std::isfinite(steps) && steps >= 1.0 && steps <= kMaxEpisodeSteps)) {
    throw io::InputError(what + ": " + Num(duration) + " s at dt " +
                         Num(dt) + " s is " + Num(steps) + " steps, allowed [1, " +
                         Num(kMaxEpisodeSteps) + "] steps ([" + Num(dt) + ", " +
                         Num(kMaxEpisodeSteps * dt) + "] s)");
  }
}

}  // namespace tetrabot::model
