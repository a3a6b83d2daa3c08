#include "tetrabot/formats/trajectory.h"

#include "tetrabot/io/number.h"

namespace tetrabot::formats {
std::string TrajectoryCsv(const std::vector<Sample>& samples) {
  std::string out =
      "t,frame_x,frame_y,frame_z,frame_qw,frame_qx,frame_qy,frame_qz,frame_vx,frame_vy,frame_vz,"
      "sphere_x,sphere_y,sphere_z,sphere_qw,sphere_qx,sphere_qy,sphere_qz";
  for (const char* col : {"angle", "setpoint"}) {
    for (int i = 0; i < model::kMotors; ++i) out += ",motor" + std::to_string(i) + "_" + col;
  }
  for (const char* col : {"length", "force"}) {
    for (int i = 0; i < model::kMotors; ++i) out += ",spring" + std::to_string(i) + "_" + col;
  }
  out += ",frame_contacts,sphere_contacts\n";
  out.reserve(out.size() + samples.size() * 420);
  for (const Sample& s : samples) {
    const double row[] = {s.t,
                          s.frame.position.x(), s.frame.position.y(), s.frame.position.z(),
                          s.frame.orientation.w(), s.frame.orientation.x(),
                          s.frame.orientation.y(), s.frame.orientation.z(),
                          s.frame.linear_velocity.x(), s.frame.linear_velocity.y(),
                          s.frame.linear_velocity.z(),
                          s.sphere.position.x(), s.sphere.position.y(), s.sphere.position.z(),
                          s.sphere.orientation.w(), s.sphere.orientation.x(),
                          s.sphere.orientation.y(), s.sphere.orientation.z()};
    bool first = true;
    for (double x : row) {
      if (!first) out += ',';
      first = false;
      io::AppendShortest(out, x);
    }
    for (const auto* arr : {&s.motor_angle, &s.motor_setpoint, &s.spring_length, &s.spring_force}) {
      for (double x : *arr) {
        out += ',';
        io::AppendShortest(out, x);
      }
    }
    out += ',' + std::to_string(s.frame_contacts) + ',' + std::to_string(s.sphere_contacts) + '\n';
  }
  return out;
}

}  // namespace tetrabot::formats
