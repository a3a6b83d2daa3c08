// Tests src/analysis/directions.cc.
#include <gtest/gtest.h>

#include <set>

#include "../input_error.h"
#include "tetrabot/analysis/directions.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::analysis {
namespace {

TEST(Directions, AngleDifferenceFolds) {
  EXPECT_DOUBLE_EQ(AngleDifference(10, 350), 20);
  EXPECT_DOUBLE_EQ(AngleDifference(350, 10), -20);
  EXPECT_DOUBLE_EQ(AngleDifference(-170, 170), 20);
  EXPECT_DOUBLE_EQ(AngleDifference(180, 0), 180);
  EXPECT_DOUBLE_EQ(AngleDifference(0, 180), 180);
}

TEST(Directions, RunsEachPermutationOnceAndMeasuresItsHeading) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const control::Controller demo = control::ResolveController("demo");
  const DirectionsResult r = AnalyzeDirections(m, demo, 2.0, true);
  ASSERT_EQ(r.runs.size(), 24u);
  std::set<control::Permutation> seen;
  for (const DirectionRun& x : r.runs) EXPECT_TRUE(seen.insert(x.permutation).second);
  EXPECT_EQ(r.runs[1].permutation, (control::Permutation{0, 2, 3, 1}));
  // the identity run is the plain episode
  sim::EpisodeSettings s;
  s.duration = 2.0;
  const sim::EpisodeResult plain = sim::RunEpisode(m, demo, s);
  EXPECT_EQ(r.runs[0].distance_m, plain.distance_m);
  EXPECT_EQ(r.runs[0].heading_deg, plain.heading_deg);
  // the gaps are the headings' differences, and the path ends where the distance says
  ASSERT_EQ(r.gaps_deg.size(), 3u);
  EXPECT_DOUBLE_EQ(r.gaps_deg[0], AngleDifference(r.runs[1].heading_deg, r.runs[0].heading_deg));
  const double end = std::hypot(r.runs[0].path_x.back(), r.runs[0].path_y.back());
  EXPECT_NEAR(end, r.runs[0].distance_m, 1e-9);
}

TEST(Directions, CheckDurationNamesTheOptionAndItsRange) {
  EXPECT_EQ(testing::ErrorOf([] { CheckDirectionsDuration(7.5); }), "");
  EXPECT_EQ(testing::ErrorOf([] { CheckDirectionsDuration(kMaxDirectionsDuration); }), "");
  for (double d : {0.0, -1.0, 3600.5}) {
    EXPECT_EQ(testing::ErrorOf([&] { CheckDirectionsDuration(d); }),
              "--duration: out of range, allowed (0, 3600] s")
        << d;
  }
}

}  // namespace
}  // namespace tetrabot::analysis
