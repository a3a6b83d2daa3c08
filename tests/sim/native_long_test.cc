// The long one (CTest label "long", about 20 s on 2 cores): 1000 random
// genomes within the paper's bounds, 2 sines per motor, 7.5 s, in ODE and
// in the native engine, ranked by distance: native must order them as ODE
// does (Spearman >= 0.9; 0.949 was measured over 400 when it was written).
// Prints the rank correlation and the median and 90th percentile of
// |distance_ode - distance_native|, the figures the README quotes, and
// records them as test properties.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tetrabot/analysis/engines.h"

namespace tetrabot::analysis {
namespace {

TEST(NativeLong, ThousandRandomGenomesRankLikeOde) {
  const model::Model m = model::Compile(model::RobotSpec{});
  EnginesOptions o;
  o.engines = {sim::EngineKind::kOde, sim::EngineKind::kNative};
  o.random = 1000;
  o.seed = 1;
  o.sines_per_motor = 2;
  o.duration = paper::kEpisodeDurationS;
  o.threads = 2;
  const EnginesResult r = CompareEngines(m, {}, o);
  ASSERT_EQ(r.random_pairs.size(), 1u);
  const RandomPair& p = r.random_pairs[0];
  std::printf("1000 random genomes, ODE vs native: %d healthy in both (unhealthy: ODE %d, native "
              "%d), Spearman %.4f, median |difference| %.3g mm, p90 %.3g mm\n",
              p.healthy_both, r.random_unhealthy[0], r.random_unhealthy[1], p.spearman,
              1e3 * p.median_abs_difference_m, 1e3 * p.p90_abs_difference_m);
  RecordProperty("spearman", std::to_string(p.spearman));
  RecordProperty("median_abs_difference_m", std::to_string(p.median_abs_difference_m));
  RecordProperty("p90_abs_difference_m", std::to_string(p.p90_abs_difference_m));
  EXPECT_GE(p.healthy_both, 990);  // random gaits of the default robot do not blow up
  EXPECT_GE(p.spearman, 0.9);
  // the differences are a small part of the distances themselves
  double mean = 0;
  for (double d : r.random_distance_m[0]) mean += std::isnan(d) ? 0 : d;
  mean /= 1000;
  EXPECT_LT(p.median_abs_difference_m, 0.5 * mean);
}

}  // namespace
}  // namespace tetrabot::analysis
