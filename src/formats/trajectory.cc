#include "tetrabot/formats/trajectory.h"

#include <Eigen/Geometry>

#include "tetrabot/io/number.h"

namespace tetrabot::formats {
namespace {

using Get = std::function<void(const Sample&, double*)>;
using Motors = std::array<double, model::kMotors> Sample::*;
using Vector = model::Vec3 sim::BodyState::*;

// columns PREFIX_x, PREFIX_y, PREFIX_z (or the quaternion's w, x, y, z)
std::vector<std::string> Columns(const std::string& prefix, const char* const* names, int n) {
  std::vector<std::string> c;
  for (int i = 0; i < n; ++i) c.push_back(prefix + "_" + names[i]);
  return c;
}
const char* const kXyz[] = {"x", "y", "z"};
const char* const kVxyz[] = {"vx", "vy", "vz"};
const char* const kQuaternion[] = {"qw", "qx", "qy", "qz"};

// columns motor0_angle .. motor3_angle (or spring{i}_...)
std::vector<std::string> PerMotor(const std::string& part, const std::string& what) {
  std::vector<std::string> c;
  for (int i = 0; i < model::kMotors; ++i) c.push_back(part + std::to_string(i) + "_" + what);
  return c;
}

Get VectorOf(sim::BodyState Sample::*body, Vector v) {
  return [body, v](const Sample& s, double* out) {
    const model::Vec3& x = (s.*body).*v;
    out[0] = x.x();
    out[1] = x.y();
    out[2] = x.z();
  };
}
Get OrientationOf(sim::BodyState Sample::*body) {
  return [body](const Sample& s, double* out) {
    const Eigen::Quaterniond& q = (s.*body).orientation;
    out[0] = q.w();
    out[1] = q.x();
    out[2] = q.y();
    out[3] = q.z();
  };
}
Get MotorsOf(Motors m) {
  return [m](const Sample& s, double* out) {
    for (int i = 0; i < model::kMotors; ++i) out[i] = (s.*m)[i];
  };
}

}  // namespace

const std::vector<Channel>& TrajectoryChannels() {
  using sim::BodyState;
  static const std::vector<Channel> t{
      {"t", "s", "time, 0 at the start of the episode", 1, {"t"},
       [](const Sample& s, double* out) { out[0] = s.t; }},
      {"frame_position", "m", "frame centre of mass, world", 3, Columns("frame", kXyz, 3),
       VectorOf(&Sample::frame, &BodyState::position)},
      {"frame_orientation", "", "frame rotation, body to world (quaternion w, x, y, z)", 4,
       Columns("frame", kQuaternion, 4), OrientationOf(&Sample::frame)},
      {"frame_velocity", "m/s", "frame linear velocity, world", 3, Columns("frame", kVxyz, 3),
       VectorOf(&Sample::frame, &BodyState::linear_velocity)},
      {"sphere_position", "m", "sphere centre, world", 3, Columns("sphere", kXyz, 3),
       VectorOf(&Sample::sphere, &BodyState::position)},
      {"sphere_orientation", "", "sphere rotation, body to world (quaternion w, x, y, z)", 4,
       Columns("sphere", kQuaternion, 4), OrientationOf(&Sample::sphere)},
      {"motor_angle", "rad", "servo disk angle of each motor", model::kMotors,
       PerMotor("motor", "angle"), MotorsOf(&Sample::motor_angle)},
      {"motor_setpoint", "rad", "the controller's set point of each motor", model::kMotors,
       PerMotor("motor", "setpoint"), MotorsOf(&Sample::motor_setpoint)},
      {"spring_length", "m", "length of each spring", model::kMotors,
       PerMotor("spring", "length"), MotorsOf(&Sample::spring_length)},
      {"spring_force", "N", "tension of each spring", model::kMotors, PerMotor("spring", "force"),
       MotorsOf(&Sample::spring_force)},
      {"frame_contacts", "1", "contact points frame - ground", 1, {"frame_contacts"},
       [](const Sample& s, double* out) { out[0] = s.frame_contacts; }},
      {"sphere_contacts", "1", "contact points sphere - ground", 1, {"sphere_contacts"},
       [](const Sample& s, double* out) { out[0] = s.sphere_contacts; }},
      // not in the CSV
      {"frame_angular_velocity", "rad/s", "frame angular velocity, world", 3, {},
       VectorOf(&Sample::frame, &BodyState::angular_velocity)},
      {"sphere_velocity", "m/s", "sphere linear velocity, world", 3, {},
       VectorOf(&Sample::sphere, &BodyState::linear_velocity)},
      {"sphere_angular_velocity", "rad/s", "sphere angular velocity, world", 3, {},
       VectorOf(&Sample::sphere, &BodyState::angular_velocity)},
      {"motor_torque", "N*m", "torque each servo exerts on its disk", model::kMotors, {},
       MotorsOf(&Sample::motor_torque)},
      {"motor_speed", "rad/s", "speed of each servo's disk", model::kMotors, {},
       MotorsOf(&Sample::motor_speed)},
      {"motor_voltage", "V", "the dc servo's motor voltage over the next step (0: ideal servo)",
       model::kMotors, {}, MotorsOf(&Sample::motor_voltage)},
      {"motor_current", "A", "the dc servo's motor current over the next step (0: ideal servo)",
       model::kMotors, {}, MotorsOf(&Sample::motor_current)},
  };
  return t;
}

std::string TrajectoryCsv(const std::vector<Sample>& samples) {
  std::vector<const Channel*> csv;
  for (const Channel& c : TrajectoryChannels()) {
    if (!c.columns.empty()) csv.push_back(&c);
  }
  std::string out;
  for (const Channel* c : csv) {
    for (const std::string& col : c->columns) out += (out.empty() ? "" : ",") + col;
  }
  out += '\n';
  out.reserve(out.size() + samples.size() * 420);
  double values[model::kMotors];  // the widest channel's (4)
  for (const Sample& s : samples) {
    bool first = true;
    for (const Channel* c : csv) {
      c->get(s, values);
      for (int i = 0; i < c->width; ++i) {
        if (!first) out += ',';
        first = false;
        // (a count is written as an integer: the shortest form of 2.0 is "2")
        io::AppendShortest(out, values[i]);
      }
    }
    out += '\n';
  }
  return out;
}

}  // namespace tetrabot::formats
