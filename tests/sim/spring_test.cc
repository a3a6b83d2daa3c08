// Tests the spring law (model/model.h SpringTension) and that the episode
// applies spring forces equal and opposite (momentum of the two bodies is
// conserved with gravity and ground switched off).
#include <gtest/gtest.h>

#include "tetrabot/control/controller_io.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::sim {
namespace {

using model::SpringTension;

TEST(Spring, ForceIsStiffnessTimesStretch) {
  EXPECT_DOUBLE_EQ(SpringTension(0.20, 0.0, 360.0, 0.15, 0.0), 360.0 * 0.05);
  EXPECT_DOUBLE_EQ(SpringTension(0.151, 0.0, 100.0, 0.15, 0.0), 100.0 * (0.151 - 0.15));
}

TEST(Spring, SlackSpringPullsWithZeroForce) {
  EXPECT_EQ(SpringTension(0.14, 0.0, 360.0, 0.15, 0.2), 0.0);
  EXPECT_EQ(SpringTension(0.15, 0.0, 360.0, 0.15, 0.2), 0.0);
  EXPECT_EQ(SpringTension(0.14, -5.0, 360.0, 0.15, 0.2), 0.0);  // damping cannot push
  EXPECT_EQ(SpringTension(0.14, 5.0, 360.0, 0.15, 0.2), 0.0);   // nor pull while slack
}

TEST(Spring, DampingOpposesTheRateOfLengthening) {
  const double still = SpringTension(0.2, 0.0, 360.0, 0.15, 0.5);
  EXPECT_DOUBLE_EQ(SpringTension(0.2, 2.0, 360.0, 0.15, 0.5), still + 0.5 * 2.0);   // lengthening
  EXPECT_DOUBLE_EQ(SpringTension(0.2, -2.0, 360.0, 0.15, 0.5), still - 0.5 * 2.0);  // shortening
  // a fast shortening never turns the pull into a push
  EXPECT_EQ(SpringTension(0.2, -1000.0, 360.0, 0.15, 0.5), 0.0);
}

// total linear momentum of the two bodies
model::Vec3 Momentum(const model::Model& m, const EpisodeResult& r) {
  return m.frame_mass * r.frame_final.linear_velocity + m.sphere_mass * r.sphere_final.linear_velocity;
}

// total angular momentum about the world origin
model::Vec3 AngularMomentum(const model::Model& m, const EpisodeResult& r) {
  model::Vec3 h = model::Vec3::Zero();
  const BodyState* bodies[2] = {&r.frame_final, &r.sphere_final};
  const model::Mat3* inertia[2] = {&m.frame_inertia, &m.sphere_inertia};
  const double mass[2] = {m.frame_mass, m.sphere_mass};
  for (int b = 0; b < 2; ++b) {
    const model::Mat3 rot = bodies[b]->orientation.toRotationMatrix();
    const model::Mat3 world_inertia = rot * *inertia[b] * rot.transpose();
    h += mass[b] * bodies[b]->position.cross(bodies[b]->linear_velocity) +
         world_inertia * bodies[b]->angular_velocity;
  }
  return h;
}

TEST(Spring, ForcesAreEqualAndOppositeMomentumIsConserved) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const control::Controller demo = control::ResolveController("demo");
  EpisodeSettings s;
  s.gravity = false;
  s.ground = false;
  s.settle = false;
  s.duration = 2.0;
  s.sphere_offset = model::Vec3(0.01, -0.005, 0.02);  // start with stretched springs
  const EpisodeResult r = RunEpisode(m, demo, s);
  ASSERT_TRUE(r.healthy()) << r.reason;
  // the springs and servos move both bodies a lot...
  const double sphere_speed = r.sphere_final.linear_velocity.norm();
  const double frame_spin = r.frame_final.angular_velocity.norm();
  EXPECT_GT(sphere_speed + frame_spin, 0.05);
  // ...but started at rest, the total momentum stays zero: each spring force acts on both bodies
  const double scale = m.sphere_mass * sphere_speed + 1e-3;
  EXPECT_LT(Momentum(m, r).norm(), 1e-9 * scale + 1e-12);
  // forces along one line: no net torque either (ODE's integrator conserves it to O(dt))
  EXPECT_LT(AngularMomentum(m, r).norm(), 1e-3);
}

}  // namespace
}  // namespace tetrabot::sim
