// Tests that an episode is a pure function of its inputs, in every engine
// this build has: bit-identical trajectories twice in one process and from
// concurrent threads (and in two processes: the CLI test
// SimulateChoosesTheEngine).
#include <gtest/gtest.h>

#include <thread>

#include "tetrabot/control/controller_io.h"
#include "tetrabot/sim/episode.h"
#include "tetrabot/formats/trajectory.h"
#include "engines.h"

namespace tetrabot::sim {
namespace {

class Determinism : public ::testing::TestWithParam<EngineKind> {
 protected:
  std::string Trajectory(const model::Model& m, const control::Controller& c) const {
    EpisodeSettings s;
    s.engine = GetParam();
    s.record_stride = 1;
    std::vector<Sample> traj;
    const EpisodeResult r = RunEpisode(m, c, s, &traj);
    EXPECT_TRUE(r.healthy()) << r.reason;
    return formats::TrajectoryCsv(traj);
  }
};

TEST_P(Determinism, SameInputsGiveBitIdenticalTrajectories) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const control::Controller c = control::ResolveController("demo");
  const std::string a = Trajectory(m, c);
  const std::string b = Trajectory(m, c);
  EXPECT_EQ(a.size(), b.size());
  EXPECT_TRUE(a == b);
  // a different input does change it (the comparison can fail)
  control::Controller other = c;
  other.genome[3] += 0.01;
  EXPECT_FALSE(Trajectory(m, other) == a);
}

TEST_P(Determinism, ConcurrentThreadsGiveTheSameTrajectories) {
  const model::Model m = model::Compile(model::RobotSpec{});
  control::Controller c1 = control::ResolveController("demo");
  control::Controller c2 = c1;
  c2.permutation = {0, 2, 3, 1};
  const std::string serial1 = Trajectory(m, c1);
  const std::string serial2 = Trajectory(m, c2);
  std::string par[4];
  {
    std::thread t0([&] { par[0] = Trajectory(m, c1); });
    std::thread t1([&] { par[1] = Trajectory(m, c2); });
    std::thread t2([&] { par[2] = Trajectory(m, c1); });
    std::thread t3([&] { par[3] = Trajectory(m, c2); });
    t0.join();
    t1.join();
    t2.join();
    t3.join();
  }
  EXPECT_TRUE(par[0] == serial1);
  EXPECT_TRUE(par[1] == serial2);
  EXPECT_TRUE(par[2] == serial1);
  EXPECT_TRUE(par[3] == serial2);
}

INSTANTIATE_TEST_SUITE_P(Engines, Determinism, ::testing::ValuesIn(testing::BuiltEngines()),
                         testing::EngineName());

}  // namespace
}  // namespace tetrabot::sim
