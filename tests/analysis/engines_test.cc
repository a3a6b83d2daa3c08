// Tests src/analysis/engines.cc: the rank correlation and percentiles against
// hand computations, and CompareEngines with ODE alone (no pairs; the sag and
// the vertical vibration against the model), ODE against itself (a pair that
// must agree exactly) and for 1 and 2 threads (identical results).
#include "tetrabot/analysis/engines.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "../input_error.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/io/error.h"

namespace tetrabot::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------- statistics

TEST(AverageRanks, TiesShareTheMeanOfTheirRanks) {
  EXPECT_EQ(AverageRanks({30, 10, 20, 20}), (std::vector<double>{4, 1, 2.5, 2.5}));
  EXPECT_EQ(AverageRanks({5, 5, 5}), (std::vector<double>{2, 2, 2}));
  EXPECT_EQ(AverageRanks({}), std::vector<double>{});
}

TEST(Spearman, PerfectAndReversedOrders) {
  // monotone but far from linear: the rank correlation is exactly +-1
  EXPECT_DOUBLE_EQ(Spearman({1, 2, 3, 4, 5}, {2, 4, 6, 8, 100}), 1.0);
  EXPECT_DOUBLE_EQ(Spearman({1, 2, 3, 4, 5}, {100, 8, 6, 4, 2}), -1.0);
  EXPECT_DOUBLE_EQ(Spearman({0.3, 0.1, 0.2}, {30, 10, 20}), 1.0);
}

TEST(Spearman, TiesMatchAHandComputation) {
  // b's ranks 1, 2.5, 2.5, 4, 5 against 1..5: deviations from 3 are
  // (-2,-1,0,1,2) and (-2,-0.5,-0.5,1,2); sum ab 9.5, aa 10, bb 9.5:
  // rho = 9.5 / sqrt(10 * 9.5) = sqrt(0.95)
  EXPECT_NEAR(Spearman({1, 2, 3, 4, 5}, {1, 2, 2, 3, 5}), std::sqrt(0.95), 1e-15);
  // both sides tied: ranks (1.5,1.5,3,4) and (1,2.5,2.5,4), mean 2.5:
  // (-1,-1,.5,1.5) . (-1.5,0,0,1.5) = 3.75; aa 4.5, bb 4.5: rho = 3.75 / 4.5
  EXPECT_NEAR(Spearman({7, 7, 8, 9}, {1, 2, 2, 3}), 3.75 / 4.5, 1e-15);
}

TEST(Spearman, UndefinedCasesAreNaNAndMismatchedSizesThrow) {
  EXPECT_TRUE(std::isnan(Spearman({}, {})));
  EXPECT_TRUE(std::isnan(Spearman({1}, {2})));
  EXPECT_TRUE(std::isnan(Spearman({1, 2, 3}, {4, 4, 4})));  // no order on one side
  EXPECT_THROW(Spearman({1, 2}, {1, 2, 3}), std::invalid_argument);
}

TEST(Percentile, InterpolatesBetweenOrderStatistics) {
  const std::vector<double> x{4, 1, 3, 2};  // unsorted on purpose
  EXPECT_DOUBLE_EQ(Percentile(x, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile(x, 0.5), 2.5);  // h = 1.5
  EXPECT_DOUBLE_EQ(Percentile(x, 0.9), 3.7);  // h = 2.7: 3 + 0.7 * (4 - 3)
  EXPECT_DOUBLE_EQ(Percentile(x, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(Percentile({1, 2, 3, 4, 5}, 0.5), 3.0);  // odd count: the middle one
  EXPECT_DOUBLE_EQ(Percentile({7}, 0.9), 7.0);
  EXPECT_TRUE(std::isnan(Percentile({}, 0.5)));
  EXPECT_THROW(Percentile(x, 1.5), std::invalid_argument);
  EXPECT_THROW(Percentile(x, -0.1), std::invalid_argument);
  EXPECT_THROW(Percentile({1, kNaN}, 0.5), std::invalid_argument);
}

TEST(FoldDegrees, IntoTheHalfOpenCircle) {
  EXPECT_DOUBLE_EQ(FoldDegrees(0), 0);
  EXPECT_DOUBLE_EQ(FoldDegrees(180), 180);
  EXPECT_DOUBLE_EQ(FoldDegrees(-180), 180);  // (-180, 180]: -180 is 180
  EXPECT_DOUBLE_EQ(FoldDegrees(190), -170);
  EXPECT_DOUBLE_EQ(FoldDegrees(-190), 170);
  EXPECT_DOUBLE_EQ(FoldDegrees(359), -1);
  EXPECT_DOUBLE_EQ(FoldDegrees(540), 180);
  EXPECT_DOUBLE_EQ(FoldDegrees(-720.5), -0.5);
  EXPECT_TRUE(std::isnan(FoldDegrees(kNaN)));
}

// ---------------------------------------------------------------- options

// the InputError `f` throws contains each of `parts`
template <class F>
void ExpectInputError(F&& f, const std::vector<std::string>& parts) {
  const std::string msg = tetrabot::testing::ErrorOf(f);
  ASSERT_NE(msg, "") << "no io::InputError";
  for (const std::string& part : parts) {
    EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' missing in: " << msg;
  }
}

TEST(EnginesOptions, OutOfRangeNamesTheOptionAndTheRange) {
  auto bad = [](auto change, const std::vector<std::string>& parts) {
    EnginesOptions o;
    change(o);
    ExpectInputError([&] { CheckEnginesOptions(o); }, parts);
  };
  bad([](EnginesOptions& o) { o.random = -1; }, {"--random", "-1", "[0, 100000]"});
  bad([](EnginesOptions& o) { o.random = 100001; }, {"--random", "100001", "[0, 100000]"});
  bad([](EnginesOptions& o) { o.duration = 0; }, {"--duration", "(0, 600] s"});
  bad([](EnginesOptions& o) { o.duration = 600.5; }, {"--duration", "600.5", "(0, 600] s"});
  bad([](EnginesOptions& o) { o.duration = kNaN; }, {"--duration", "(0, 600] s"});
  bad([](EnginesOptions& o) { o.sines_per_motor = 0; }, {"--sines", "[1, 64]"});
  bad([](EnginesOptions& o) { o.threads = -2; }, {"--threads", "-2"});
  EnginesOptions ok;
  ok.random = 100000;
  ok.duration = 600;
  EXPECT_NO_THROW(CheckEnginesOptions(ok));
  ok.random = 0;
  EXPECT_NO_THROW(CheckEnginesOptions(ok));
}

TEST(EnginesOptions, BuiltEnginesStartWithOde) {
  const std::vector<sim::EngineKind> built = BuiltEngines();
  ASSERT_FALSE(built.empty());
  EXPECT_EQ(built.front(), sim::EngineKind::kOde);
  for (sim::EngineKind e : built) EXPECT_TRUE(sim::EngineBuilt(e));
  EXPECT_EQ(built.size() > 1, sim::EngineBuilt(sim::EngineKind::kMujoco));
}

// ---------------------------------------------------------------- the comparison

EnginesOptions Small(std::vector<sim::EngineKind> engines, int threads = 1) {
  EnginesOptions o;
  o.engines = std::move(engines);
  o.random = 8;
  o.seed = 7;
  o.duration = 3.0;
  o.threads = threads;
  return o;
}

std::vector<EnginesInput> Demo() { return {{"demo", control::ResolveController("demo")}}; }

// NaN-aware bit equality of two doubles
bool Same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

TEST(CompareEngines, OdeAloneHasNoPairsAndMatchesTheModel) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const EnginesResult r = CompareEngines(m, Demo(), Small({sim::EngineKind::kOde}));
  ASSERT_EQ(r.engines.size(), 1u);
  EXPECT_TRUE(r.pairs.empty());
  EXPECT_TRUE(r.random_pairs.empty());
  ASSERT_EQ(r.statics.size(), 1u);
  const EngineStatics& s = r.statics[0];
  ASSERT_TRUE(s.sag_healthy) << s.sag_reason;
  EXPECT_DOUBLE_EQ(s.model_sag_m, m.equilibrium.sag);
  EXPECT_NEAR(s.sag_m, m.equilibrium.sag, 0.02 * m.equilibrium.sag);
  EXPECT_DOUBLE_EQ(s.sag_difference_m, s.sag_m - s.model_sag_m);
  EXPECT_LT(s.sag_residual_speed_m_per_s, 1e-4);  // it came to rest
  ASSERT_TRUE(std::isfinite(s.vertical_hz)) << s.vertical_note;
  EXPECT_NEAR(s.vertical_hz, s.linearised_hz, 0.02 * s.linearised_hz);
  EXPECT_NEAR(s.linearised_hz, 3.304, 0.01);  // the vertical frame-fixed mode (README)

  ASSERT_EQ(r.controllers.size(), 1u);
  EXPECT_EQ(r.controllers[0].label, "demo");
  ASSERT_EQ(r.controllers[0].gaits.size(), 1u);
  EXPECT_TRUE(r.controllers[0].pairs.empty());
  EXPECT_TRUE(r.controllers[0].gaits[0].healthy);
  EXPECT_GT(r.controllers[0].gaits[0].distance_m, 0.05);
  EXPECT_TRUE(r.controllers_healthy);

  // the random genomes: 8, within the paper's bounds, each with a distance
  const control::GenomeBounds b = control::Bounds(m.spec.genome, 2);
  ASSERT_EQ(r.genomes.size(), 8u);
  for (const std::vector<double>& g : r.genomes) {
    ASSERT_EQ(g.size(), b.lower.size());
    for (size_t i = 0; i < g.size(); ++i) {
      EXPECT_GE(g[i], b.lower[i]);
      EXPECT_LE(g[i], b.upper[i]);
    }
  }
  EXPECT_NE(r.genomes[0], r.genomes[1]);
  ASSERT_EQ(r.random_distance_m.size(), 1u);
  ASSERT_EQ(r.random_distance_m[0].size(), 8u);
  int unhealthy = 0;
  for (double d : r.random_distance_m[0]) unhealthy += std::isnan(d) ? 1 : 0;
  EXPECT_EQ(r.random_unhealthy[0], unhealthy);
}

TEST(CompareEngines, OdeAgainstItselfAgreesExactly) {
  const model::Model m = model::Compile(model::RobotSpec{});
  const EnginesResult r =
      CompareEngines(m, Demo(), Small({sim::EngineKind::kOde, sim::EngineKind::kOde}));
  ASSERT_EQ(r.pairs.size(), 1u);
  EXPECT_EQ(r.pairs[0], (std::pair<int, int>{0, 1}));
  const GaitPair& g = r.controllers[0].pairs.at(0);
  EXPECT_DOUBLE_EQ(g.distance_ratio, 1.0);
  EXPECT_DOUBLE_EQ(g.hop_ratio, 1.0);
  EXPECT_DOUBLE_EQ(g.heading_difference_deg, 0.0);
  const RandomPair& p = r.random_pairs.at(0);
  EXPECT_EQ(p.healthy_both, 8 - r.random_unhealthy[0]);
  ASSERT_GE(p.healthy_both, 2);
  EXPECT_DOUBLE_EQ(p.spearman, 1.0);
  EXPECT_EQ(p.median_abs_difference_m, 0.0);
  EXPECT_EQ(p.p90_abs_difference_m, 0.0);
  EXPECT_EQ(r.statics[0].sag_m, r.statics[1].sag_m);
  EXPECT_EQ(r.statics[0].vertical_hz, r.statics[1].vertical_hz);
}

TEST(CompareEngines, IdenticalForOneAndTwoThreadsAndFromTheSeed) {
  const model::Model m = model::Compile(model::RobotSpec{});
  std::vector<EnginesInput> in = Demo();
  in.push_back({"zero", control::ZeroController(1)});
  const std::vector<sim::EngineKind> engines = BuiltEngines();
  const EnginesResult a = CompareEngines(m, in, Small(engines, 1));
  const EnginesResult b = CompareEngines(m, in, Small(engines, 2));
  ASSERT_EQ(a.engines, b.engines);
  EXPECT_EQ(a.genomes, b.genomes);
  for (size_t e = 0; e < a.engines.size(); ++e) {
    for (size_t g = 0; g < a.genomes.size(); ++g) {
      EXPECT_TRUE(Same(a.random_distance_m[e][g], b.random_distance_m[e][g])) << e << " " << g;
    }
    EXPECT_TRUE(Same(a.statics[e].sag_m, b.statics[e].sag_m));
    EXPECT_TRUE(Same(a.statics[e].vertical_hz, b.statics[e].vertical_hz));
    for (size_t c = 0; c < in.size(); ++c) {
      const EngineGait &x = a.controllers[c].gaits[e], &y = b.controllers[c].gaits[e];
      EXPECT_TRUE(Same(x.distance_m, y.distance_m));
      EXPECT_TRUE(Same(x.heading_deg, y.heading_deg));
      EXPECT_TRUE(Same(x.max_hop_m, y.max_hop_m));
      EXPECT_TRUE(Same(x.airborne_fraction, y.airborne_fraction));
    }
  }
  EXPECT_EQ(a.random_unhealthy, b.random_unhealthy);
  ASSERT_EQ(a.random_pairs.size(), b.random_pairs.size());
  for (size_t p = 0; p < a.random_pairs.size(); ++p) {
    EXPECT_TRUE(Same(a.random_pairs[p].spearman, b.random_pairs[p].spearman));
    EXPECT_TRUE(
        Same(a.random_pairs[p].p90_abs_difference_m, b.random_pairs[p].p90_abs_difference_m));
  }
  // the robot held at rest does not travel
  EXPECT_LT(a.controllers[1].gaits[0].distance_m, 0.001);

  // another seed, other genomes; no random genomes, none at all
  EnginesOptions o = Small({sim::EngineKind::kOde});
  o.seed = 8;
  EXPECT_NE(CompareEngines(m, {}, o).genomes, a.genomes);
  o.random = 0;
  const EnginesResult none = CompareEngines(m, {}, o);
  EXPECT_TRUE(none.genomes.empty());
  EXPECT_TRUE(none.controllers.empty());
  EXPECT_EQ(none.random_unhealthy, std::vector<int>{0});
}

// only a build without MuJoCo lacks an engine
#ifndef TETRABOT_HAVE_MUJOCO
TEST(CompareEngines, AnEngineThisBuildLacksIsRefused) {
  const model::Model m = model::Compile(model::RobotSpec{});
  EnginesOptions o = Small({sim::EngineKind::kOde, sim::EngineKind::kMujoco});
  ExpectInputError([&] { CheckEnginesOptions(o); }, {"--engines", "'mujoco'"});
  EXPECT_THROW(CompareEngines(m, Demo(), o), sim::EngineUnavailable);
}
#endif

TEST(CompareEngines, AControllerWhoseGenomeDoesNotMatchThrows) {
  const model::Model m = model::Compile(model::RobotSpec{});
  control::Controller bad = control::ZeroController(2);
  bad.genome.pop_back();
  EnginesOptions o = Small({sim::EngineKind::kOde});
  o.random = 0;
  EXPECT_THROW(CompareEngines(m, {{"bad", bad}}, o), std::invalid_argument);
}

}  // namespace
}  // namespace tetrabot::analysis
