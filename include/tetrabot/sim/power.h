// The electrical power a servo draws (paper III.C): its motor model, and an
// episode's mean from its recorded steps. In sim/ because both the power
// analysis (analysis/power.h, which documents the model) and a fitness with a
// power objective (optimise/problem.h) need it.
#pragma once

#include <vector>

#include "tetrabot/model/spec.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::sim {

// One motor's operating point.
struct MotorPoint {
  double motor_torque = 0;   // N*m, at the motor shaft
  double motor_speed = 0;    // rad/s, of the motor shaft
  double current = 0;        // A
  double voltage = 0;        // V, terminal voltage needed
  double power = 0;          // W, electrical, drawn from the supply, >= 0
  bool back_driven = false;  // the load drives the motor (tau omega < 0)
};

// The ideal servo's motor model (analysis/power.h) for the torque the servo
// exerts on its disk (N*m) and the disk's speed (rad/s). Throws nothing (a
// valid spec's constants are positive).
MotorPoint MotorPower(const model::PowerSpec& spec, double disk_torque, double disk_speed);

// The dc servo's operating point from its motor's voltage u (V) and current
// I (A), both at the disk side: P = max(0, u I); the torque and speed fields
// stay 0. Throws nothing.
MotorPoint DcMotorPower(double voltage, double current);

// The power of all four motors at one recorded step (W, without the
// standing power): the dc servo's own electrical state, else MotorPower.
double MotorsPower(const model::RobotSpec& spec, const Sample& s);

// The mean electrical power of an episode recorded at every step (W): the
// standing power plus the motors' mean over the samples at t = k dt, k <
// steps. The standing power alone for an episode of no steps.
double MeanElectricalPower(const model::RobotSpec& spec, const std::vector<Sample>& trajectory,
                           int steps);

}  // namespace tetrabot::sim
