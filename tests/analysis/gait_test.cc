// Tests src/analysis/gait.cc: the phase of recorded instants and the shape of
// a path, against constructed motions with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tetrabot/analysis/gait.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::analysis {
namespace {

// the frame centre moving along a circle of radius r (m) at speed v (m/s),
// counter-clockwise when ccw, for `seconds`
std::vector<sim::Sample> CirclePath(double r, double v, double seconds, bool ccw) {
  std::vector<sim::Sample> out;
  for (int i = 0; i <= static_cast<int>(seconds * 100); ++i) {
    sim::Sample s{};
    s.t = i * 0.01;
    const double a = v * s.t / r;  // starts along +x, turns left (ccw) or right
    s.frame.position = {r * std::sin(a), (ccw ? 1 : -1) * r * (1 - std::cos(a)), 0.1};
    out.push_back(s);
  }
  return out;
}

TEST(GaitPath, CircleCurvatureIsOneOverTheRadiusWithTheTurningSign) {
  // a quarter circle of radius 0.5 m in 60 s, 5 s windows: the window headings
  // are the chords', whose turn over their span is 1/r up to (dtheta^2 / 24)
  const double r = 0.5;
  const double v = r * (std::numbers::pi / 2) / 60.0;
  const PathShape left = AnalyzePath(CirclePath(r, v, 60, true), 5.0);
  EXPECT_NEAR(left.curvature_per_m, 1.0 / r, 0.01 / r);
  EXPECT_NEAR(left.turn_deg, 90.0 * 11.0 / 12.0, 0.5);  // first to last of 12 windows
  EXPECT_NEAR(left.length_m, r * std::numbers::pi / 2, 0.002);
  const PathShape right = AnalyzePath(CirclePath(r, v, 60, false), 5.0);
  EXPECT_NEAR(right.curvature_per_m, -1.0 / r, 0.01 / r);
  EXPECT_NEAR(right.net_heading_deg, -45.0, 0.5);  // the chord of a quarter turn
}

TEST(GaitPath, StraightLineHasNoCurvatureAndNoSpread) {
  std::vector<sim::Sample> s;
  for (int i = 0; i <= 3000; ++i) {
    sim::Sample x{};
    x.t = i * 0.01;
    x.frame.position = {0.01 * x.t, -0.02 * x.t, 0.1};
    s.push_back(x);
  }
  const PathShape p = AnalyzePath(s, 2.0);
  EXPECT_NEAR(p.curvature_per_m, 0.0, 1e-9);
  EXPECT_NEAR(p.heading_spread_deg, 0.0, 1e-6);
  EXPECT_NEAR(p.net_heading_deg, std::atan2(-2.0, 1.0) * 180 / std::numbers::pi, 1e-9);
  EXPECT_EQ(p.window_heading_deg.size(), 15u);
}

class GaitPhaseTest : public ::testing::Test {
 protected:
  // the robot settled at rest: three vertices on the ground
  void SetUp() override {
    sim::EpisodeSettings s;
    s.duration = 0.5;
    s.record_stride = 50;
    std::vector<sim::Sample> samples;
    sim::RunEpisode(model_, control::ZeroController(1), s, &samples);
    ASSERT_FALSE(samples.empty());
    rest_ = samples.back();
    ASSERT_GT(rest_.frame_contacts, 0);
  }
  const model::Model model_ = model::Compile(model::RobotSpec{});
  sim::Sample rest_{};
};

TEST_F(GaitPhaseTest, RestIsRestingAndTheRobotAtRestIsStationary) {
  EXPECT_EQ(PhaseOf(model_, rest_), GaitPhase::kResting);
  sim::EpisodeSettings s;
  s.duration = 2.0;
  s.record_stride = 1;
  std::vector<sim::Sample> samples;
  sim::RunEpisode(model_, control::ZeroController(1), s, &samples);
  const GaitShares g = ClassifyGait(model_, samples);
  EXPECT_EQ(g.label, "stationary");
  EXPECT_DOUBLE_EQ(g.resting, 1.0);
  EXPECT_EQ(g.samples, static_cast<int>(samples.size()));
}

TEST_F(GaitPhaseTest, SlidingStartsAboveTheSlideSpeed) {
  sim::Sample s = rest_;
  s.frame.linear_velocity = {kSlideSpeed * 1.5, 0, 0};
  EXPECT_EQ(PhaseOf(model_, s), GaitPhase::kSliding);
  s.frame.linear_velocity = {kSlideSpeed * 0.5, 0, 0};
  EXPECT_EQ(PhaseOf(model_, s), GaitPhase::kResting);
  // a spin about the vertical axis slides the touching vertices too: a base
  // vertex sits about a * sqrt(3) / 3 from the axis through the centre
  s.frame.linear_velocity.setZero();
  s.frame.angular_velocity = {0, 0, 2.0 * kSlideSpeed / 0.1};
  EXPECT_EQ(PhaseOf(model_, s), GaitPhase::kSliding);
}

TEST_F(GaitPhaseTest, NoContactIsAirborneAndATiltPastTheEdgeIsRolling) {
  sim::Sample s = rest_;
  s.frame_contacts = 0;
  s.frame.position.z() += 0.05;
  EXPECT_EQ(PhaseOf(model_, s), GaitPhase::kAirborne);
  s = rest_;
  s.frame.orientation =
      Eigen::AngleAxisd((kTipTiltDeg + 1) * std::numbers::pi / 180, Eigen::Vector3d::UnitX());
  EXPECT_EQ(PhaseOf(model_, s), GaitPhase::kRolling);
  s.frame.orientation =
      Eigen::AngleAxisd((kTipTiltDeg - 1) * std::numbers::pi / 180, Eigen::Vector3d::UnitX());
  EXPECT_NE(PhaseOf(model_, s), GaitPhase::kRolling);
}

TEST_F(GaitPhaseTest, AirborneShareOfAGaitIsTheEpisodesAirborneFraction) {
  sim::EpisodeSettings s;
  s.duration = 7.5;
  s.record_stride = 1;
  std::vector<sim::Sample> samples;
  const sim::EpisodeResult r =
      sim::RunEpisode(model_, control::ResolveController("evolved-n2"), s, &samples);
  ASSERT_TRUE(r.healthy());
  const GaitShares g = ClassifyGait(model_, samples);
  ASSERT_EQ(g.rolling, 0.0);
  EXPECT_NEAR(g.airborne, r.airborne_fraction, 1.0 / samples.size());
  EXPECT_NEAR(g.airborne + g.sliding + g.resting + g.rolling, 1.0, 1e-12);
  EXPECT_GT(g.airborne, 0.05);  // the evolved gait hops (issue 4's analysis)
  EXPECT_EQ(g.label, g.sliding > 0.05 ? "mixed" : "hopping");
}

}  // namespace
}  // namespace tetrabot::analysis
