// Tests firmware in the loop (control/servo_link.h): the goal's sampling
// instants, latency and rounding, derived by hand; the episode's commanded
// set points in each engine against those rules; the native engine's lanes
// bit for bit against its scalar episode under a link.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <vector>

#include "../sim/engines.h"
#include "tetrabot/control/controller.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/control/servo_link.h"
#include "tetrabot/io/error.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/sim/episode.h"
#include "tetrabot/sim/episode_inputs.h"
#include "tetrabot/sim/mission.h"

namespace tetrabot::control {
namespace {

ServoLink Link(double rate, int steps, double latency_s) {
  ServoLink l;
  l.update_rate_hz = rate;
  l.position_steps = steps;
  l.latency_s = latency_s;
  return l;
}

TEST(ServoLink, DefaultIsThePerfectLink) {
  EXPECT_FALSE(ServoLink{}.active());
  EXPECT_TRUE(Link(50, 0, 0).active());
  EXPECT_TRUE(Link(0, 1024, 0).active());
  EXPECT_TRUE(Link(0, 0, 0.01).active());
}

TEST(ServoLink, SamplesAtMultiplesOfThePeriodDespiteRounding) {
  const ServoLink l = Link(50, 0, 0);
  // instants of a 1 ms step: k * 0.001 is not exactly k / 1000, yet step 20
  // (t = 0.02 s, the second sample's instant) must see the second sample
  EXPECT_EQ(GoalIndex(l, 0.0), 0);
  EXPECT_EQ(GoalIndex(l, 19 * 0.001), 0);
  EXPECT_EQ(GoalIndex(l, 20 * 0.001), 1);
  EXPECT_EQ(GoalIndex(l, 39 * 0.001), 1);
  EXPECT_EQ(GoalIndex(l, 7500 * 0.001), 375);
  for (int k = 0; k < 60000; ++k) {  // a minute of steps: j = floor(k / 20) exactly
    ASSERT_EQ(GoalIndex(l, k * 0.001), k / 20) << "step " << k;
  }
  EXPECT_DOUBLE_EQ(GoalTime(l, 0.0213, 1), 0.02);
}

TEST(ServoLink, LatencyDelaysEveryGoalAndNothingArrivesBeforeIt) {
  const ServoLink l = Link(100, 0, 0.015);  // 10 ms period, 15 ms late
  EXPECT_EQ(GoalIndex(l, 0.0), -1);
  EXPECT_EQ(GoalIndex(l, 0.014), -1);
  EXPECT_EQ(GoalIndex(l, 15 * 0.001), 0);  // sample 0 (t = 0) arrives at 15 ms
  EXPECT_EQ(GoalIndex(l, 24 * 0.001), 0);
  EXPECT_EQ(GoalIndex(l, 25 * 0.001), 1);  // sample 1 (t = 10 ms) at 25 ms
  const ServoLink continuous = Link(0, 0, 0.015);
  EXPECT_EQ(GoalIndex(continuous, 0.01), -1);
  ASSERT_NE(GoalIndex(continuous, 0.02), -1);
  EXPECT_NEAR(GoalTime(continuous, 0.02, GoalIndex(continuous, 0.02)), 0.005, 1e-15);
}

TEST(ServoLink, RoundsToTheNearestGoalPositionWithZeroOnAStep) {
  const ServoLink l = Link(0, 1024, 0);
  const double step = 300.0 * std::numbers::pi / 180.0 / 1024.0;  // 0.00511 rad, the DX-117's
  EXPECT_EQ(Quantise(l, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(Quantise(l, 0.49 * step), 0.0);
  EXPECT_DOUBLE_EQ(Quantise(l, 0.51 * step), step);
  EXPECT_DOUBLE_EQ(Quantise(l, -2.6 * step), -3 * step);
  for (int i = 0; i < 1000; ++i) {
    const double x = -2.0 + 4.0 * i / 999.0;
    const double q = Quantise(l, x);
    EXPECT_LE(std::abs(q - x), step / 2 * (1 + 1e-12));
    EXPECT_NEAR(q / step, std::round(q / step), 1e-9);  // on a step
  }
  EXPECT_EQ(Quantise(ServoLink{}, 0.123456789), 0.123456789);  // no steps: untouched
}

TEST(ServoLink, FrontEndsRefuseOutOfRangeValuesNamingTheOption) {
  using sim::MakeServoLink;
  EXPECT_THROW(MakeServoLink({.update_rate_hz = 0.0}), io::InputError);
  EXPECT_THROW(MakeServoLink({.update_rate_hz = -5.0}), io::InputError);
  EXPECT_THROW(MakeServoLink({.update_rate_hz = 1000.5}), io::InputError);
  EXPECT_THROW(MakeServoLink({.update_rate_hz = std::nan("")}), io::InputError);
  EXPECT_THROW(MakeServoLink({.position_steps = 1}), io::InputError);
  EXPECT_THROW(MakeServoLink({.position_range_deg = 0.0}), io::InputError);
  EXPECT_THROW(MakeServoLink({.latency_ms = -1.0}), io::InputError);
  EXPECT_THROW(MakeServoLink({.latency_ms = 1001.0}), io::InputError);
  try {
    MakeServoLink({.update_rate_hz = 2000.0});
    FAIL();
  } catch (const io::InputError& e) {
    EXPECT_STREQ(e.what(), "--update-rate: 2000 is out of range, allowed (0, 1000] Hz");
  }
  const ServoLink l = MakeServoLink({.update_rate_hz = 50.0,
                                     .position_steps = 1024,
                                     .position_range_deg = 300.0,
                                     .latency_ms = 10.0});
  EXPECT_EQ(l, Link(50, 1024, 0.01));
}

// A controller file's link (best.json's episode.link) is the link of its
// replay; an option given beside it replaces that field alone, and is named
// as the option when out of range, a bad field as the file's.
TEST(ServoLink, AnOptionReplacesOnlyItsFieldOfTheFilesLink) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("tetrabot-link-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "best.json").string();
  auto write = [&](const std::string& link) {
    std::ofstream(file) << R"({"format": "tetrabot-controller", "episode": {"link": )" << link
                        << "}}";
  };
  write(R"({"update_rate_hz": 30, "position_steps": 1024, "position_range_deg": 300,
           "latency_ms": 0})");
  EXPECT_EQ(sim::ChooseLink({}, file), Link(30, 1024, 0));
  EXPECT_EQ(sim::ChooseLink({.latency_ms = 10.0}, file), Link(30, 1024, 0.01));
  EXPECT_EQ(sim::ChooseLink({.update_rate_hz = 100.0}, file), Link(100, 1024, 0));
  EXPECT_EQ(sim::ChooseLink({.position_steps = 4096}, file), Link(30, 4096, 0));
  try {
    sim::ChooseLink({.latency_ms = 2000.0}, file);
    FAIL();
  } catch (const io::InputError& e) {
    EXPECT_STREQ(e.what(), "--latency: 2000 is out of range, allowed [0, 1000] ms");
  }
  write(R"({"update_rate_hz": 5000})");
  try {
    sim::ChooseLink({.latency_ms = 10.0}, file);
    FAIL();
  } catch (const io::InputError& e) {
    EXPECT_EQ(std::string(e.what()), file +
                                         ": field 'episode.link.update_rate_hz': 5000 is out of "
                                         "range, allowed (0, 1000] Hz");
  }
  // a replacing option does not hide the file's bad field either
  EXPECT_THROW(sim::ChooseLink({.update_rate_hz = 50.0}, file), io::InputError);
  // no link in the file, or a built-in name: the options alone
  std::ofstream(file) << R"({"format": "tetrabot-controller"})";
  EXPECT_EQ(sim::ChooseLink({.latency_ms = 5.0}, file), Link(0, 0, 0.005));
  EXPECT_EQ(sim::ChooseLink({.latency_ms = 5.0}, "demo"), Link(0, 0, 0.005));
  std::filesystem::remove_all(dir);
}

// ---------------------------------------------------------------- episodes

// The goal at time t by the rules above, computed here from the controller.
double Expected(const Controller& c, const ServoLink& l, int motor, double t) {
  const long j = GoalIndex(l, t);
  if (j == -1) return 0.0;
  return Quantise(l, c.SetPoint(motor, GoalTime(l, t, j)));
}

class LinkedEpisode : public testing::TestWithParam<sim::EngineKind> {};

// Every step's commanded set point is the rule's goal: held between samples
// (at most rate x duration + 1 distinct values), 0 for the latency, on a
// goal position; and the link changes the motion (the robot goes elsewhere).
// For links with a rate, without one (rounding alone: every step its own
// goal from t = 0) and a delay alone.
TEST_P(LinkedEpisode, CommandsTheSampledRoundedDelayedGoal) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const Controller c = ResolveController("evolved-n2");
  for (const ServoLink& link : {Link(30, 1024, 0.012), Link(0, 1024, 0), Link(0, 0, 0.012)}) {
    SCOPED_TRACE("rate " + std::to_string(link.update_rate_hz) + " steps " +
                 std::to_string(link.position_steps) + " latency " +
                 std::to_string(link.latency_s));
    sim::EpisodeSettings s;
    s.engine = GetParam();
    s.duration = 1.0;
    s.record_stride = 1;
    s.link = link;
    std::vector<sim::Sample> traj;
    const sim::EpisodeResult r = sim::RunEpisode(m, c, s, &traj);
    ASSERT_TRUE(r.healthy()) << r.reason;
    ASSERT_EQ(traj.size(), 1001u);
    std::set<double> distinct;
    for (const sim::Sample& smp : traj) {
      for (int i = 0; i < 4; ++i) {
        ASSERT_NEAR(smp.motor_setpoint[i], Expected(c, s.link, i, smp.t), 1e-12)
            << "motor " << i << " t " << smp.t;
        if (smp.t < link.latency_s - 1e-9) {
          ASSERT_EQ(smp.motor_setpoint[i], 0.0);
        }
      }
      distinct.insert(smp.motor_setpoint[1]);
    }
    if (link.update_rate_hz > 0) {
      EXPECT_LE(distinct.size(), 31u + 1u);  // 30 samples in 1 s (+ the 0 before the first)
      EXPECT_GE(distinct.size(), 20u);       // and they do change
    }
    sim::EpisodeSettings perfect = s;
    perfect.link = {};
    const sim::EpisodeResult p = sim::RunEpisode(m, c, perfect);
    EXPECT_NE(p.frame_final.position.x(), r.frame_final.position.x());
  }
}

INSTANTIATE_TEST_SUITE_P(Engines, LinkedEpisode, testing::ValuesIn(sim::testing::BuiltEngines()),
                         sim::testing::EngineName{});

// A mission drives its servos through the settings' link too: segments of
// one controller are the linked episode bit for bit.
TEST(LinkedMission, SegmentsAreTheLinkedEpisodeBitForBit) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const Controller c = ResolveController("evolved-n2");
  sim::EpisodeSettings s;
  s.duration = 1.5;
  s.link = Link(30, 1024, 0.012);
  const sim::EpisodeResult whole = sim::RunEpisode(m, c, s);
  ASSERT_TRUE(whole.healthy()) << whole.reason;
  sim::Mission mission(m, s);
  mission.Run(c, 0.5);
  mission.Run(c, 1.0);
  EXPECT_EQ(mission.frame().position.x(), whole.frame_final.position.x());
  EXPECT_EQ(mission.frame().position.y(), whole.frame_final.position.y());
  sim::EpisodeSettings perfect = s;
  perfect.link = {};
  EXPECT_NE(sim::RunEpisode(m, c, perfect).frame_final.position.x(),
            whole.frame_final.position.x());
}

// A switch of controllers in a mission reaches the servos as firmware's
// would: each goal is the controller's that was in charge when it was
// sampled, so the goals under way at a switch (the latency's, the period's)
// are the old gait's. Segments shorter than the latency too (several
// switches in flight at once). The same recorded set points against the rule
// computed here, and against the switch taking effect at once, which they
// are not.
TEST(LinkedMission, ASwitchReachesTheServosWhenFirmwareWouldSendIt) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const Controller a = ResolveController("evolved-n2");
  Controller b = a, c = a;
  b.permutation = {0, 2, 3, 1};
  c.permutation = {0, 3, 1, 2};
  using Plan = std::vector<std::pair<const Controller*, double>>;
  const Plan plan = {{&a, 1.0}, {&b, 0.03}, {&c, 0.5}, {&a, 0.5}};
  // b's goal sampled at 1.0 s is in effect until 1.0 + 1/30 + 0.1 s, after
  // the switch to a at 1.125 s: a schedule kept only a latency back would
  // have dropped b by then
  const Plan edge = {{&a, 1.0}, {&b, 0.01}, {&c, 0.115}, {&a, 0.5}};
  for (const auto& [link, plan] :
       std::vector<std::pair<ServoLink, Plan>>{{Link(50, 1024, 0.02), plan},
                                               {Link(0, 0, 0.02), plan},
                                               {Link(30, 0, 0.1), plan},
                                               {Link(30, 0, 0.1), edge}}) {
    SCOPED_TRACE("rate " + std::to_string(link.update_rate_hz) + " latency " +
                 std::to_string(link.latency_s) + " segments " + std::to_string(plan.size()) +
                 " second " + std::to_string(plan[1].second));
    sim::EpisodeSettings s;
    s.record_stride = 1;
    s.link = link;
    sim::Mission mission(m, s);
    std::vector<sim::Sample> traj;
    std::vector<double> from;  // mission time each controller took over
    for (const auto& [controller, duration] : plan) {
      from.push_back(mission.time());
      ASSERT_TRUE(mission.Run(*controller, duration, &traj).healthy());
    }
    auto in_charge = [&](double t) {
      std::size_t k = 0;
      while (k + 1 < from.size() && from[k + 1] <= t + 1e-12) ++k;
      return plan[k].first;
    };
    double total = 0;
    for (const auto& segment : plan) total += segment.second;
    ASSERT_EQ(traj.size(), static_cast<std::size_t>(std::llround(total / 0.001)));
    int late = 0;  // steps whose goal is the old gait's where the new one's differs
    for (const sim::Sample& smp : traj) {
      const long j = GoalIndex(link, smp.t);
      const double goal_t = j == -1 ? 0.0 : GoalTime(link, smp.t, j);
      for (int i = 0; i < 4; ++i) {
        const double want = Expected(*in_charge(goal_t), link, i, smp.t);
        ASSERT_NEAR(smp.motor_setpoint[i], want, 1e-12) << "motor " << i << " t " << smp.t;
        if (std::abs(Expected(*in_charge(smp.t), link, i, smp.t) - want) > 1e-6) ++late;
      }
    }
    EXPECT_GT(late, 0) << "the switches must reach the servos late for the test to tell";
  }
}

// The native engine's batch lanes under a link are its scalar episode bit
// for bit (its own copy of the link's rules, lane by lane).
TEST(LinkedNative, BatchesAreTheScalarEpisodeBitForBit) {
  const model::Model m = model::Compile(model::RobotSpec{});
  std::vector<Controller> cs;
  for (const char* name : {"demo", "evolved-n2", "evolved-n2", "demo", "evolved-n2"}) {
    cs.push_back(ResolveController(name));
  }
  cs[2].permutation = {0, 2, 3, 1};
  cs[3].permutation = {0, 3, 1, 2};
  for (const ServoLink& link : {Link(50, 1024, 0.02), Link(0, 1024, 0), Link(0, 0, 0.005)}) {
    SCOPED_TRACE("rate " + std::to_string(link.update_rate_hz));
    sim::EpisodeSettings s;
    s.engine = sim::EngineKind::kNative;
    s.duration = 2.0;
    s.link = link;
    const sim::Start start(m, s);
    const std::vector<sim::EpisodeResult> batch = sim::RunEpisodes(start, cs);
    for (std::size_t i = 0; i < cs.size(); ++i) {
      const sim::EpisodeResult one = sim::RunEpisode(start, cs[i]);
      ASSERT_TRUE(one.healthy()) << one.reason;
      EXPECT_GT(one.steps, 1999);
      EXPECT_EQ(batch[i].frame_final.position.x(), one.frame_final.position.x()) << i;
      EXPECT_EQ(batch[i].frame_final.position.y(), one.frame_final.position.y()) << i;
      EXPECT_EQ(batch[i].distance_m, one.distance_m) << i;
    }
  }
}

}  // namespace
}  // namespace tetrabot::control
