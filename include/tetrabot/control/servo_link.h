// The link from the controller to its servos as firmware makes it
// (firmware in the loop): the controller evaluated at the firmware's update
// rate, each goal rounded to the servo's position steps, and applied after a
// latency. With every field at its default the link is perfect: the servo
// is commanded the controller's set point at every simulation step.
//
// The goal in effect at time t is the controller's set point at the latest
// sample time t_j = j / rate (j = 0, 1, ...) with t_j + latency <= t,
// rounded to the nearest multiple of position_range / position_steps (the
// servo's centre, angle 0, is a step); before the first goal arrives the
// servo holds angle 0, where it settled. Without a rate the firmware samples
// continuously: the goal is the set point at t - latency. The exported
// firmware (tetrabot export) computes the same samples at t_j = j / rate.
//
// Only <cmath>: the native engine's kernel has its own copy of these few
// lines (src/sim/native/driver.h, LinkGoals), because code shared inline
// between its instruction sets must not be.
#pragma once

#include <cmath>
#include <numbers>

namespace tetrabot::control {

struct ServoLink {
  double update_rate_hz = 0.0;        // goals per second; 0: every step
  int position_steps = 0;             // goal positions over the range; 0: continuous
  double position_range_deg = 300.0;  // the span of position_steps (the DX-117's 300 degrees)
  double latency_s = 0.0;             // from a goal's sampling to its effect

  bool active() const { return update_rate_hz > 0.0 || position_steps > 0 || latency_s > 0.0; }
  bool operator==(const ServoLink&) const = default;
};

// The allowed ranges (front ends check them: sim::CheckServoLink).
inline constexpr double kMaxUpdateRateHz = 1000.0;  // Hz, the fastest firmware loop
inline constexpr int kMinPositionSteps = 2;
inline constexpr int kMaxPositionSteps = 1 << 20;
inline constexpr double kMaxLatencyS = 1.0;  // s
// The paper's servo, the Dynamixel DX-117: 1024 goal positions over 300 degrees.
inline constexpr int kDx117PositionSteps = 1024;
inline constexpr double kDx117PositionRangeDeg = 300.0;

// A sample lands on its instant despite rounding: t_j + latency = t within
// this many sample periods counts as arrived.
inline constexpr double kSampleSlack = 1e-9;

// The index of the goal in effect at time t (s), or -1 before the first
// arrives; with a rate, the sample j; without one, -2 when a goal is in
// effect (every instant is its own sample: see GoalTime).
inline long GoalIndex(const ServoLink& link, double t) {
  const double since = t - link.latency_s;
  if (link.update_rate_hz > 0.0) {
    const double j = std::floor(since * link.update_rate_hz + kSampleSlack);
    return j < 0.0 ? -1 : static_cast<long>(j);
  }
  return since < -1e-12 ? -1 : -2;  // 1 ps of rounding in t - latency
}

// The sampling time of the goal GoalIndex(link, t) names (not -1).
inline double GoalTime(const ServoLink& link, double t, long index) {
  if (link.update_rate_hz > 0.0) return static_cast<double>(index) / link.update_rate_hz;
  return std::fmax(0.0, t - link.latency_s);
}

// A set point (rad) rounded to the servo's goal positions.
inline double Quantise(const ServoLink& link, double x) {
  if (link.position_steps <= 0) return x;
  const double step = link.position_range_deg * (std::numbers::pi / 180.0) / link.position_steps;
  return std::round(x / step) * step;
}

}  // namespace tetrabot::control
