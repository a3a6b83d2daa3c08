// Tests sim/mission.h (one continuous simulation over segments) and
// src/steer/steer.cc (gait models, the planner, waypoint files).
#include "tetrabot/steer/steer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "../input_error.h"
#include "../sim/engines.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/sim/mission.h"

namespace tetrabot::steer {
namespace {

constexpr double kPi = std::numbers::pi;

void ExpectSameState(const sim::BodyState& a, const sim::BodyState& b) {
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.orientation.coeffs(), b.orientation.coeffs());
  EXPECT_EQ(a.linear_velocity, b.linear_velocity);
  EXPECT_EQ(a.angular_velocity, b.angular_velocity);
}

// ---------------------------------------------------------------- missions

class MissionInEachEngine : public ::testing::TestWithParam<sim::EngineKind> {};

// Segments of one controller are one long run, bit for bit: the world, the
// servos and the controller's clock all continue. In a generic engine that
// is also RunEpisode's episode (the native engine's episode runs its lane
// kernel instead, whose sines are its own: there the segments equal one
// long segment).
TEST_P(MissionInEachEngine, SegmentsOfOneControllerAreOneLongRunBitForBit) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const control::Controller demo = control::ResolveController("demo");
  sim::EpisodeSettings s;
  s.engine = GetParam();
  s.record_stride = 10;
  const double total = GetParam() == sim::EngineKind::kNative ? 3.0 : 1.5;
  sim::Mission pieces(m, s);
  std::vector<sim::Sample> piece_samples;
  // uneven segments, one of a single step
  for (double d : {0.25, 0.001, total / 2 - 0.251, total / 2}) pieces.Run(demo, d, &piece_samples);
  ASSERT_TRUE(pieces.healthy()) << pieces.reason();
  EXPECT_EQ(pieces.steps(), std::lround(total / pieces.dt()));
  sim::Mission whole(m, s);
  std::vector<sim::Sample> whole_samples;
  const sim::Segment seg = whole.Run(demo, total, &whole_samples);
  ASSERT_TRUE(seg.healthy());
  ExpectSameState(pieces.frame(), whole.frame());
  ExpectSameState(pieces.sphere(), whole.sphere());
  ASSERT_EQ(piece_samples.size(), whole_samples.size());
  for (size_t i = 0; i < whole_samples.size(); ++i) {
    EXPECT_EQ(piece_samples[i].t, whole_samples[i].t);
    ExpectSameState(piece_samples[i].frame, whole_samples[i].frame);
    EXPECT_EQ(piece_samples[i].motor_setpoint, whole_samples[i].motor_setpoint);
  }
  if (GetParam() != sim::EngineKind::kNative) {
    sim::EpisodeSettings es = s;
    es.duration = total;
    std::vector<sim::Sample> episode_samples;
    const sim::EpisodeResult e = sim::RunEpisode(m, demo, es, &episode_samples);
    ExpectSameState(whole.frame(), e.frame_final);
    ExpectSameState(whole.sphere(), e.sphere_final);
    // the episode also records its final instant
    ASSERT_EQ(episode_samples.size(), whole_samples.size() + 1);
    for (size_t i = 0; i < whole_samples.size(); ++i) {
      ExpectSameState(episode_samples[i].frame, whole_samples[i].frame);
    }
  }
  EXPECT_EQ(seg.start_s, 0.0);
  EXPECT_DOUBLE_EQ(seg.end_s, total);
}

INSTANTIATE_TEST_SUITE_P(Engines, MissionInEachEngine,
                         ::testing::ValuesIn(sim::testing::BuiltEngines()),
                         sim::testing::EngineName());

TEST(Mission, SwitchingControllersContinuesTheClockAndTheWorld) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const control::Controller demo = control::ResolveController("demo");
  const control::Controller turned = Permuted(demo, {0, 2, 3, 1});
  sim::EpisodeSettings s;
  s.record_stride = 1;
  sim::Mission mission(m, s);
  std::vector<sim::Sample> samples;
  mission.Run(demo, 0.5, &samples);
  const sim::Pose after_first = mission.pose();
  const sim::Segment second = mission.Run(turned, 0.5, &samples);
  ASSERT_TRUE(second.healthy());
  EXPECT_DOUBLE_EQ(second.start_s, 0.5);
  ASSERT_EQ(samples.size(), 1000u);
  // the second segment's set points are the turned controller's at mission time
  const sim::Sample& at = samples[700];
  EXPECT_DOUBLE_EQ(at.t, 0.7);
  for (int i = 0; i < model::kMotors; ++i) {
    EXPECT_EQ(at.motor_setpoint[i], turned.SetPoint(i, at.t));
  }
  // the world went on: its pose is where the first segment left it
  EXPECT_EQ(second.start.x, after_first.x);
  EXPECT_EQ(second.start.y, after_first.y);
  EXPECT_EQ(second.start.yaw, after_first.yaw);
  EXPECT_NE(second.end.x, second.start.x);
}

TEST(Mission, RefusesABadDuration) {
  const model::Model m = model::Compile(model::RobotSpec{});
  sim::Mission mission(m, sim::EpisodeSettings{});
  const control::Controller demo = control::ResolveController("demo");
  EXPECT_THROW(mission.Run(demo, -1.0), std::invalid_argument);
  EXPECT_THROW(mission.Run(demo, NAN), std::invalid_argument);
  EXPECT_EQ(mission.steps(), 0);
}

// ---------------------------------------------------------------- symmetric gaits

// The built-in `symmetric` (evolve --symmetric: the top motor idle) has its
// three cyclic permutations head 120 +- 2 degrees apart over 7.5 s from rest
// in MuJoCo, whose elliptic friction cone (mu = mu2) is isotropic, so that
// the robot's 3-fold symmetry about the vertical is the simulation's too.
// ODE's and the native engine's friction pyramids are aligned with the world
// axes and break it (README: Steering).
TEST(SymmetricGait, ItsCyclicPermutationsHead120DegreesApartInMujoco) {
  if (!sim::EngineBuilt(sim::EngineKind::kMujoco)) GTEST_SKIP() << "a build without MuJoCo";
  const model::Model m = model::Compile(model::RobotSpec{});
  const control::Controller c = control::ResolveController("symmetric");
  ASSERT_TRUE(control::TopMotorIdle(c));
  sim::EpisodeSettings s;
  s.engine = sim::EngineKind::kMujoco;
  double heading[3];
  for (int k = 0; k < 3; ++k) {
    const sim::EpisodeResult r = sim::RunEpisode(m, Permuted(c, GaitPermutations()[k]), s);
    ASSERT_TRUE(r.healthy());
    ASSERT_GT(r.distance_m, 0.1);
    heading[k] = r.heading_deg;
  }
  for (int k = 0; k < 3; ++k) {
    const double gap = std::remainder(heading[(k + 1) % 3] - heading[k], 360.0);
    EXPECT_NEAR(std::abs(gap), 120.0, 2.0) << k;
  }
}

// Swapping motors 2 and 3 mirrors a gait in the vertical plane through
// vertex 1 (the x-z plane): heading and turn change sign, in ODE and MuJoCo
// (not in the native engine, measured: its mirrored gait goes 29.5 cm, the
// gait 42.2 cm; its contact solver is not mirror-symmetric).
TEST(SymmetricGait, ItsMirrorMirrorsTheHeadingInOdeAndMujoco) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const control::Controller c = control::ResolveController("symmetric");
  for (sim::EngineKind e : sim::testing::BuiltEngines()) {
    if (e == sim::EngineKind::kNative) continue;
    sim::EpisodeSettings s;
    s.engine = e;
    for (int k = 0; k < 3; ++k) {
      const sim::EpisodeResult a = sim::RunEpisode(m, Permuted(c, GaitPermutations()[k]), s);
      const sim::EpisodeResult b = sim::RunEpisode(m, Permuted(c, GaitPermutations()[k + 3]), s);
      EXPECT_NEAR(a.heading_deg, -b.heading_deg, 0.01) << sim::ToString(e) << " " << k;
      EXPECT_NEAR(a.yaw_deg, -b.yaw_deg, 0.01) << sim::ToString(e) << " " << k;
      EXPECT_NEAR(a.distance_m, b.distance_m, 1e-5) << sim::ToString(e) << " " << k;
    }
  }
}

// ---------------------------------------------------------------- the gait model

TEST(GaitModel, PredictIsAStraightLineWithoutTurningAndACircleWithIt) {
  GaitModel g;
  g.vx = 0.02;
  g.vy = 0.01;
  const sim::Pose p = Predict(g, {1, 2, kPi / 2}, 10);
  EXPECT_NEAR(p.x, 1 - 0.1, 1e-12);  // body x is world y at yaw 90 deg
  EXPECT_NEAR(p.y, 2 + 0.2, 1e-12);
  EXPECT_NEAR(p.yaw, kPi / 2, 1e-12);
  g.turn_rate = 0.5;  // a whole turn in 4 pi s comes back to the start
  const sim::Pose q = Predict(g, {1, 2, 0.3}, 4 * kPi);
  EXPECT_NEAR(q.x, 1, 1e-12);
  EXPECT_NEAR(q.y, 2, 1e-12);
  EXPECT_NEAR(q.yaw, 0.3, 1e-12);
  // half a turn: the diameter 2 v / w, perpendicular to the start's velocity
  g.vy = 0;
  const sim::Pose h = Predict(g, {0, 0, 0}, 2 * kPi);
  EXPECT_NEAR(h.x, 0, 1e-12);
  EXPECT_NEAR(h.y, 2 * 0.02 / 0.5, 1e-12);
}

TEST(GaitModel, FitVelocityInvertsPredict) {
  for (double w : {0.0, 1e-9, 0.05, -0.3, 1.0}) {
    GaitModel g;
    g.vx = -0.013;
    g.vy = 0.021;
    g.turn_rate = w;
    const sim::Pose p = Predict(g, {0, 0, 0}, 7.5);
    double vx = 0, vy = 0;
    FitVelocity(p.x, p.y, w, 7.5, vx, vy);
    EXPECT_NEAR(vx, g.vx, 1e-12) << w;
    EXPECT_NEAR(vy, g.vy, 1e-12) << w;
  }
}

TEST(GaitModel, TheSixPermutationsAreTheCyclicOnesAndTheirMirrors) {
  const auto p = GaitPermutations();
  for (int k = 0; k < 3; ++k) {
    control::Permutation mirror = p[k];
    std::swap(mirror[2], mirror[3]);
    EXPECT_EQ(p[k + 3], mirror);
    EXPECT_EQ(p[k][0], 0);
  }
  const control::Controller demo = control::ResolveController("demo");
  const control::Controller c = Permuted(Permuted(demo, p[1]), p[1]);
  EXPECT_EQ(c.permutation, (control::Permutation{0, 3, 1, 2}));  // a third turn twice
}

// ---------------------------------------------------------------- the planner

std::vector<GaitModel> SixWays() {
  // six gaits of 2 cm/s heading 0, 60, ..., 300 deg, none turning
  std::vector<GaitModel> gaits;
  for (int k = 0; k < 6; ++k) {
    GaitModel g;
    g.vx = 0.02 * std::cos(k * kPi / 3);
    g.vy = 0.02 * std::sin(k * kPi / 3);
    gaits.push_back(g);
  }
  return gaits;
}

TEST(Planner, HeadsTheWayOfTheTargetForAsLongAsItMayWhenFar) {
  SteerSettings s;
  const std::vector<GaitModel> gaits = SixWays();
  // the robot faces +y (yaw 90 deg): a target 170 deg from +x is 80 deg to
  // its left, nearest gait 1's 60 deg (world 150 deg)
  const Choice c = Plan(gaits, {0, 0, kPi / 2}, {-10, 10 * std::tan(kPi / 18)}, s);
  EXPECT_EQ(c.gait, 1);
  EXPECT_DOUBLE_EQ(c.duration_s, s.max_segment_s);
  const Choice d = Plan(gaits, {0, 0, kPi / 2}, {-10, -10 * std::tan(kPi / 6)}, s);
  EXPECT_EQ(d.gait, 2);  // 120 deg from +y: 210 deg world
}

TEST(Planner, ShortNearTheTarget) {
  SteerSettings s;
  // 1.5 cm ahead: the best is 0.75 s of the gait heading there
  const Choice c = Plan(SixWays(), {0, 0, 0}, {0.015, 0}, s);
  EXPECT_EQ(c.gait, 0);
  EXPECT_DOUBLE_EQ(c.duration_s, 0.75);
  EXPECT_NEAR(c.predicted_miss_m, 0, 1e-12);
}

TEST(Planner, ASwitchCostKeepsTheRunningGaitUnlessAnotherIsThatMuchBetter) {
  SteerSettings s;
  // a target 25 deg off gait 0's heading, 35 deg off gait 1's: gait 0 wins
  const Point target{10 * std::cos(25 * kPi / 180), 10 * std::sin(25 * kPi / 180)};
  EXPECT_EQ(Plan(SixWays(), {0, 0, 0}, target, s, 1).gait, 0);
  // with gait 1 running and a switch costing 1 cm, gait 1 stays
  s.switch_cost_m = 0.01;
  EXPECT_EQ(Plan(SixWays(), {0, 0, 0}, target, s, 1).gait, 1);
  EXPECT_EQ(Plan(SixWays(), {0, 0, 0}, target, s, 0).gait, 0);
  EXPECT_EQ(Plan(SixWays(), {0, 0, 0}, target, s).gait, 0);  // none running: no cost
}

TEST(Planner, NeverChoosesAnUnhealthyGait) {
  SteerSettings s;
  std::vector<GaitModel> gaits = SixWays();
  gaits[0].status = sim::Status::kSpeed;
  EXPECT_NE(Plan(gaits, {0, 0, 0}, {1, 0}, s).gait, 0);
  for (GaitModel& g : gaits) g.status = sim::Status::kNonFinite;
  EXPECT_THROW(Plan(gaits, {0, 0, 0}, {1, 0}, s), std::invalid_argument);
}

TEST(Planner, SettingsOutOfRangeNameTheSettingAndTheOneRangeOfTheTable) {
  const auto err = [](const SteerSettings& s, double dt = 0.001, const SettingNames& n = {}) {
    return testing::ErrorOf([&] { Validate(s, dt, n); });
  };
  SteerSettings s;
  EXPECT_EQ(err(s), "");
  s.tolerance_m = 0;
  EXPECT_EQ(err(s), "--tolerance: 0 is out of range, allowed (0, 10] m");
  s = SteerSettings{};
  s.switch_cost_m = 5;
  EXPECT_EQ(err(s), "--switch-cost: 5 is out of range, allowed [0, 1] m");
  // an experiment file names itself and the key
  SettingNames file;
  file.switch_cost = "e.yaml: settings.switch_cost";
  EXPECT_EQ(err(s, 0.001, file),
            "e.yaml: settings.switch_cost: 5 is out of range, allowed [0, 1] m");
  s = SteerSettings{};
  s.adapt = -0.5;
  EXPECT_EQ(err(s), "--adapt: -0.5 is out of range, allowed [0, 1]");
  s = SteerSettings{};
  s.max_segment_s = 0.25;  // the planner's step: one duration
  EXPECT_EQ(err(s), "");
  s.max_segment_s = 0.2;
  EXPECT_EQ(err(s), "--max-segment: 0.2 is out of range, allowed [0.25, 60] s");
  // max_time: an hour (the replay's), or 1e7 steps where that is less
  s = SteerSettings{};
  s.max_time_s = 3600;
  EXPECT_EQ(err(s), "");
  s.max_time_s = 36000;
  EXPECT_EQ(err(s), "--max-time: 36000 is out of range, allowed (0, 3600] s");
  s.max_time_s = 3600;
  EXPECT_EQ(err(s, 1e-5),
            "--max-time: 3600 is out of range, allowed (0, 100] s (1e+07 steps of 1e-05 s)");
  s.max_time_s = 100;
  EXPECT_EQ(err(s, 1e-5), "");
  s.measure_s = 0.05;
  EXPECT_EQ(err(s), "measure duration: 0.05 is out of range, allowed [0.1, 600] s");
}

// ---------------------------------------------------------------- failed missions

bool Finite(const sim::Pose& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.yaw);
}

// A robot whose springs pump energy in (negative damping, edited into the
// compiled model past the spec's check) and whose health limits are lifted:
// its vibration grows until the state overflows, at 12.5 s in the native
// engine with the built-in symmetric gait, a mission that blows up after
// its gaits measured healthy (over 5 s each). Its status and reason say
// so, and nothing recorded is NaN: each switch's end and each waypoint's
// miss come from the last finite pose.
TEST(MissionResults, ABlowUpIsItsStatusAndLeavesNoNaNInTheResult) {
  model::Model m = model::Compile(model::RobotSpec{});
  m.spring_damping = -20;  // N*s/m
  m.spec.health.max_speed = INFINITY;
  m.spec.health.max_angular_speed = INFINITY;
  m.spec.health.max_penetration = INFINITY;
  SteerSettings s;
  s.episode.engine = sim::EngineKind::kNative;
  s.measure_s = 5.0;
  s.max_time_s = 60.0;
  const MissionResult r =
      RunMission(m, control::ResolveController("symmetric"), {{1, 0}, {1, 1}}, s);
  for (const GaitModel& g : r.measured) EXPECT_TRUE(g.healthy()) << g.reason;
  EXPECT_EQ(r.status, sim::Status::kNonFinite) << r.reason;
  EXPECT_NE(r.reason.find("is not finite"), std::string::npos) << r.reason;
  EXPECT_FALSE(r.complete);
  EXPECT_GT(r.duration_s, s.measure_s);
  EXPECT_LT(r.duration_s, s.max_time_s);
  ASSERT_FALSE(r.switches.empty());
  for (const Switch& sw : r.switches) {
    EXPECT_TRUE(Finite(sw.from)) << sw.t_s;
    EXPECT_TRUE(Finite(sw.to)) << sw.t_s;
  }
  // the last segment ran until the failure, not to the end of its check
  EXPECT_NEAR(r.switches.back().t_s + r.switches.back().ran_s, r.duration_s, 1e-9);
  ASSERT_EQ(r.waypoints.size(), 2u);
  for (const WaypointResult& w : r.waypoints) {
    EXPECT_TRUE(std::isfinite(w.miss_m)) << w.miss_m;
    EXPECT_LE(w.reached_s, r.duration_s);
  }
  std::printf("blew up at t = %.3f s after %zu switches\n", r.duration_s, r.switches.size());
}

// When no gait measures healthy, the mission's status is the gaits' own
// (here the speed limit's), not "non-finite", and each waypoint's miss is
// its distance from the start.
TEST(MissionResults, WhenNoGaitIsHealthyTheStatusIsTheGaitsOwn) {
  model::Model m = model::Compile(model::RobotSpec{});
  // below what the spec allows (2 m/s): the compiled model is edited past
  // the check, as a test of the mission and not of a robot
  m.spec.health.max_speed = 1e-4;  // m/s
  SteerSettings s;
  s.episode.engine = sim::EngineKind::kNative;
  const MissionResult r =
      RunMission(m, control::ResolveController("symmetric"), {{1, 0}, {0, -2}}, s);
  for (const GaitModel& g : r.measured) {
    EXPECT_EQ(g.status, sim::Status::kSpeed) << g.reason;
    EXPECT_NE(g.reason.find("health.max_speed"), std::string::npos) << g.reason;
  }
  EXPECT_EQ(r.status, sim::Status::kSpeed) << r.reason;
  EXPECT_EQ(r.reason.rfind("no gait was healthy when measured (speed: speed of the ", 0), 0u)
      << r.reason;
  EXPECT_TRUE(r.switches.empty());
  EXPECT_FALSE(r.complete);
  EXPECT_NEAR(r.waypoints[0].miss_m, 1.0, 1e-12);
  EXPECT_NEAR(r.waypoints[1].miss_m, 2.0, 1e-12);
}

// ---------------------------------------------------------------- waypoint files

TEST(Waypoints, ReadYamlAndJsonLists) {
  const std::vector<Point> y = ParseWaypoints("- [1, 0]\n- [1.5, -0.25]\n", "w.yaml");
  ASSERT_EQ(y.size(), 2u);
  EXPECT_EQ(y[1].x, 1.5);
  EXPECT_EQ(y[1].y, -0.25);
  const std::vector<Point> j = ParseWaypoints("[[0, 1], [2e-1, 3]]", "w.json");
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0].y, 1.0);
  EXPECT_EQ(j[1].x, 0.2);
}

TEST(Waypoints, BadFilesAreOneLineNamingTheFileAndTheItem) {
  const auto err = [](const std::string& text) {
    return testing::ErrorOf([&] { ParseWaypoints(text, "w.yaml"); });
  };
  EXPECT_EQ(err("[]"), "w.yaml: 0 waypoints, allowed 1 to 100");
  EXPECT_EQ(err("a: 1"), "w.yaml: expected a list of [x, y] waypoints in m relative to the start");
  EXPECT_EQ(err("- [1, 0]\n- [1, 2, 3]\n"), "w.yaml: waypoint 2: expected [x, y] in m");
  EXPECT_EQ(err("- [1, .nan]\n"),
            "w.yaml: waypoint 1: y = .nan is out of range, allowed [-100, 100] m");
  EXPECT_EQ(err("- [1e3, 0]\n"),
            "w.yaml: waypoint 1: x = 1e3 is out of range, allowed [-100, 100] m");
  EXPECT_EQ(err("- [one, 0]\n"), "w.yaml: waypoint 1: 'one' is not a number (m)");
  std::string many;
  for (int i = 0; i < 101; ++i) many += "- [0, 0]\n";
  EXPECT_EQ(err(many), "w.yaml: 101 waypoints, allowed 1 to 100");
  EXPECT_NE(err("[[1, 0]").find("w.yaml:"), std::string::npos);
}

}  // namespace
}  // namespace tetrabot::steer
