// Tests include/tetrabot/sim/servo.h: the bounds hold, slow set points are reached.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tetrabot/sim/servo.h"

namespace tetrabot::sim {
namespace {

const ServoLimits kLimits{6.5, 200.0, -2.6, 2.6};
constexpr double kDt = 0.001;

TEST(Servo, SpeedAndAccelerationBoundsHoldForAnySetPoint) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> target(-4.0, 4.0);
  ServoState s;
  double sp = 0;
  for (int k = 0; k < 20000; ++k) {
    if (k % 37 == 0) sp = target(rng);  // jumps, beyond the range too
    const ServoState before = s;
    StepServo(kLimits, sp, kDt, s);
    EXPECT_LE(std::abs(s.speed), kLimits.max_speed + 1e-12);
    // the end stop may zero the speed; otherwise the change per step is bounded
    if (s.speed != 0.0) {
      EXPECT_LE(std::abs(s.speed - before.speed), kLimits.max_acceleration * kDt + 1e-12);
    }
    EXPECT_GE(s.angle, kLimits.angle_min);
    EXPECT_LE(s.angle, kLimits.angle_max);
  }
}

TEST(Servo, StepIsReachedInTheTimeOptimalProfile) {
  ServoState s;
  const double target = 2.0;
  // accelerate to 6.5 rad/s in 32.5 ms, cruise, brake: about 0.34 s in all
  int steps = 0;
  while (std::abs(s.angle - target) > 1e-6 && steps < 2000) {
    StepServo(kLimits, target, kDt, s);
    ++steps;
  }
  const double ideal = target / kLimits.max_speed + kLimits.max_speed / kLimits.max_acceleration;
  // the discrete braking curve creeps the last few milliseconds: within 5 % of optimal
  EXPECT_GE(steps * kDt, ideal - 0.002);
  EXPECT_LE(steps * kDt, ideal * 1.05);
  for (int k = 0; k < 500; ++k) StepServo(kLimits, target, kDt, s);
  EXPECT_NEAR(s.angle, target, 1e-9);  // stays there without overshoot or chatter
  EXPECT_NEAR(s.speed, 0.0, 1e-9);
}

TEST(Servo, SlowSineIsTracked) {
  ServoState s;
  double worst = 0;
  for (int k = 0; k < 10000; ++k) {
    const double t = k * kDt;
    const double sp = 1.0 * std::sin(2.0 * t);  // 2 rad/s peak, 4 rad/s^2 peak
    StepServo(kLimits, sp, kDt, s);
    if (t > 1.0) worst = std::max(worst, std::abs(s.angle - sp));
  }
  // lag of a braking-curve follower: e = v^2 / (2 a) = 0.01 rad at 2 rad/s, plus one step
  EXPECT_LT(worst, 0.012);
}

TEST(Servo, FastSineIsSpeedLimited) {
  ServoState s;
  double peak = 0;
  for (int k = 0; k < 5000; ++k) {
    StepServo(kLimits, 1.0 * std::sin(30.0 * k * kDt), kDt, s);
    peak = std::max(peak, std::abs(s.speed));
  }
  EXPECT_NEAR(peak, kLimits.max_speed, 1e-9);  // it wants 30 rad/s, gets 6.5
}

TEST(Servo, RangeIsClamped) {
  ServoState s;
  for (int k = 0; k < 3000; ++k) StepServo(kLimits, 10.0, kDt, s);
  EXPECT_EQ(s.angle, kLimits.angle_max);
}

}  // namespace
}  // namespace tetrabot::sim
