#include "tetrabot/sim/power.h"

#include <algorithm>

namespace tetrabot::sim {

MotorPoint MotorPower(const model::PowerSpec& spec, double disk_torque, double disk_speed) {
  MotorPoint p;
  if (disk_speed == 0.0) return p;  // at rest the gear train holds the disk
  const double n = spec.gear_ratio, eta = spec.gear_efficiency;
  p.back_driven = disk_torque * disk_speed < 0.0;
  p.motor_torque = p.back_driven ? disk_torque * eta / n : disk_torque / (n * eta);
  p.motor_speed = n * disk_speed;
  p.current = p.motor_torque / spec.torque_constant;
  p.voltage = p.current * spec.winding_resistance + spec.torque_constant * p.motor_speed;
  p.power = std::max(0.0, p.voltage * p.current);
  return p;
}

MotorPoint DcMotorPower(double voltage, double current) {
  MotorPoint p;
  p.voltage = voltage;
  p.current = current;
  p.power = std::max(0.0, voltage * current);
  return p;
}

double MotorsPower(const model::RobotSpec& spec, const Sample& s) {
  const bool dc = spec.actuator.servo == model::ServoKind::kDc;
  double total = 0;
  for (int i = 0; i < model::kMotors; ++i) {
    total += dc ? DcMotorPower(s.motor_voltage[i], s.motor_current[i]).power
                : MotorPower(spec.power, s.motor_torque[i], s.motor_speed[i]).power;
  }
  return total;
}

double MeanElectricalPower(const model::RobotSpec& spec, const std::vector<Sample>& trajectory,
                           int steps) {
  const size_t n = std::min(trajectory.size(), static_cast<size_t>(std::max(steps, 0)));
  double sum = 0;
  for (size_t k = 0; k < n; ++k) sum += MotorsPower(spec, trajectory[k]);
  return spec.power.standing_power + (n > 0 ? sum / static_cast<double>(n) : 0.0);
}

}  // namespace tetrabot::sim
