// The servo model: the actual motor angle follows the controller's set point
// with bounded speed and bounded angular acceleration, inside the servo range.
#pragma once

#include <algorithm>
#include <cmath>

namespace tetrabot::sim {

struct ServoLimits {
  double max_speed;         // rad/s
  double max_acceleration;  // rad/s^2
  double angle_min;         // rad
  double angle_max;         // rad
};

struct ServoState {
  double angle = 0.0;  // rad
  double speed = 0.0;  // rad/s
};

// Advances one servo by dt toward `set_point`. It drives at the largest speed
// from which it can still brake to the target without exceeding the
// acceleration bound (v = sqrt(2 a |e|)), capped at the speed bound and at the
// speed that reaches the target within this step; the change of speed per step
// never exceeds a * dt. |speed| <= max_speed and the angle stays in range.
inline void StepServo(const ServoLimits& lim, double set_point, double dt, ServoState& s) {
  const double target = std::clamp(set_point, lim.angle_min, lim.angle_max);
  const double error = target - s.angle;
  const double magnitude = std::min({lim.max_speed, std::sqrt(2.0 * lim.max_acceleration * std::abs(error)),
                                     std::abs(error) / dt});
  const double wanted = std::copysign(magnitude, error);
  const double dv_max = lim.max_acceleration * dt;
  s.speed += std::clamp(wanted - s.speed, -dv_max, dv_max);
  s.angle += s.speed * dt;
  if (s.angle < lim.angle_min || s.angle > lim.angle_max) {
    // the servo's end stop
    s.angle = std::clamp(s.angle, lim.angle_min, lim.angle_max);
    s.speed = 0.0;
  }
}

}  // namespace tetrabot::sim
