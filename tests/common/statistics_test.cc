// Tests the Mann-Whitney U test of src/common/statistics.cc against
// textbook and hand-computed values: exact p-values of small samples (the
// whole null distribution enumerated by hand or by listing every split of
// the pooled values), ties, the normal approximation with its tie
// correction, and the effect sizes.
#include "tetrabot/common/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace tetrabot {
namespace {

TEST(MannWhitneyU, CompletelySeparatedSamplesHaveTheSmallestExactP) {
  // 3 against 3: U = 0 is one split of C(6, 3) = 20; two-sided 2 / 20
  MannWhitney m = MannWhitneyU({1, 2, 3}, {4, 5, 6});
  EXPECT_TRUE(m.exact);
  EXPECT_DOUBLE_EQ(m.u, 0);
  EXPECT_DOUBLE_EQ(m.p, 0.1);
  EXPECT_DOUBLE_EQ(m.rank_biserial, -1);
  EXPECT_DOUBLE_EQ(m.common_language, 0);
  // 5 against 5: 2 / C(10, 5) = 2 / 252, the table's smallest two-sided p
  m = MannWhitneyU({10, 9, 8, 7, 6}, {1, 2, 3, 4, 5});
  EXPECT_DOUBLE_EQ(m.u, 25);
  EXPECT_DOUBLE_EQ(m.p, 2.0 / 252);
  EXPECT_DOUBLE_EQ(m.rank_biserial, 1);
  EXPECT_DOUBLE_EQ(m.common_language, 1);
}

TEST(MannWhitneyU, ExactPOfFiveAgainstFiveMatchesTheTable) {
  // n1 = n2 = 5, 252 splits of the ranks 1..10: U = 0 only for {1,2,3,4,5},
  // U = 1 for {1,2,3,4,6}, U = 2 for {1,2,3,4,7} and {1,2,3,5,6}; so
  // P(U <= 1) = 2 / 252 and P(U <= 2) = 4 / 252 = 0.0159, two-sided 0.0317:
  // U = 2 is the tables' critical value at 0.05
  MannWhitney m = MannWhitneyU({1, 2, 3, 4, 6}, {5, 7, 8, 9, 10});
  EXPECT_DOUBLE_EQ(m.u, 1);
  EXPECT_DOUBLE_EQ(m.p, 4.0 / 252);
  m = MannWhitneyU({1, 2, 4, 3, 7}, {5, 6, 8, 9, 10});
  EXPECT_DOUBLE_EQ(m.u, 2);
  EXPECT_DOUBLE_EQ(m.p, 8.0 / 252);
  EXPECT_DOUBLE_EQ(m.rank_biserial, 2.0 * 2 / 25 - 1);
}

TEST(MannWhitneyU, UnequalSizesAndTheOtherWayRound) {
  // a = 3.1 1.2 5.5 4.0, b = 2.2 6.1 7.0: only 3.1, 5.5 and 4.0 beat a
  // value of b (2.2): U_a = 3 of 12; over the 35 splits of the 7 values,
  // P(U <= 3) = 7 / 35, two-sided 0.4
  const MannWhitney ab = MannWhitneyU({3.1, 1.2, 5.5, 4.0}, {2.2, 6.1, 7.0});
  EXPECT_DOUBLE_EQ(ab.u, 3);
  EXPECT_DOUBLE_EQ(ab.p, 0.4);
  EXPECT_DOUBLE_EQ(ab.rank_biserial, 2.0 * 3 / 12 - 1);
  // swapped: U_b = 12 - 3, the same p, the effect of the opposite sign
  const MannWhitney ba = MannWhitneyU({2.2, 6.1, 7.0}, {3.1, 1.2, 5.5, 4.0});
  EXPECT_DOUBLE_EQ(ba.u, 9);
  EXPECT_DOUBLE_EQ(ba.p, ab.p);
  EXPECT_DOUBLE_EQ(ba.rank_biserial, -ab.rank_biserial);
}

TEST(MannWhitneyU, TiesGetTheExactConditionalP) {
  // a = 1 2 2 3, b = 2 3 4 5: U_a = 2.5 (1 < all; each 2 ties one 2 and is
  // below the rest; 3 ties one 3, beats the 2); over the 70 splits of the
  // pooled midranks, two-sided p = 0.2 (listed by hand in a script)
  const MannWhitney m = MannWhitneyU({1, 2, 2, 3}, {2, 3, 4, 5});
  EXPECT_TRUE(m.exact);
  EXPECT_DOUBLE_EQ(m.u, 2.5);
  EXPECT_NEAR(m.p, 0.2, 1e-12);
  // all equal: no evidence either way
  const MannWhitney same = MannWhitneyU({4, 4, 4}, {4, 4});
  EXPECT_DOUBLE_EQ(same.u, 3);
  EXPECT_DOUBLE_EQ(same.p, 1);
  EXPECT_DOUBLE_EQ(same.rank_biserial, 0);
  EXPECT_EQ(MannWhitneyU({4, 4, 4}, {4, 4}, MannWhitneyMethod::kNormal).p, 1);
}

TEST(MannWhitneyU, LargerSamplesUseTheNormalApproximationWithTheTieCorrection) {
  // 12 against 12, no ties: a = 1..12, b = 4.5..15.5; U_a = 36, mean 72,
  // var 12 * 12 * 25 / 12 = 300; z = (36 - 0.5) / sqrt(300), p = erfc(z / sqrt 2)
  std::vector<double> a, b;
  for (int i = 1; i <= 12; ++i) {
    a.push_back(i);
    b.push_back(i + 3.5);
  }
  MannWhitney m = MannWhitneyU(a, b);
  EXPECT_FALSE(m.exact);
  EXPECT_DOUBLE_EQ(m.u, 36);
  EXPECT_NEAR(m.p, std::erfc((36 - 0.5) / std::sqrt(300.0) / std::sqrt(2.0)), 1e-15);
  EXPECT_NEAR(m.p, 0.04040411958822375, 1e-12);
  // the exact p of the same samples is near it
  EXPECT_NEAR(MannWhitneyU(a, b, MannWhitneyMethod::kExact).p, m.p, 0.01);
  // with ties: 12 against 13, tie groups of 4, 3, 3, 3, 2, 2, 2 and 2 values
  // (sum t^3 - t = 60 + 3 * 24 + 4 * 6 = 156): U_a = 36, mean 78,
  // var 156 / 12 (26 - 156 / 600) = 334.62, p = 0.0232881
  const MannWhitney t = MannWhitneyU({1, 2, 2, 3, 3, 3, 4, 5, 6, 7, 8, 9},
                                     {3, 4, 4, 5, 5, 6, 7, 8, 9, 9, 10, 11, 12});
  EXPECT_FALSE(t.exact);
  EXPECT_DOUBLE_EQ(t.u, 36);
  EXPECT_NEAR(t.p, 0.02328814022766237, 1e-12);
}

TEST(MannWhitneyU, AnEmptySampleOrANonFiniteValueIsRefused) {
  EXPECT_THROW(MannWhitneyU({}, {1.0}), std::invalid_argument);
  EXPECT_THROW(MannWhitneyU({1.0}, {}), std::invalid_argument);
  EXPECT_THROW(MannWhitneyU({1.0, std::numeric_limits<double>::quiet_NaN()}, {2.0}),
               std::invalid_argument);
  // one value each: U is 0 or 1, p = 1 (two of two splits are as extreme)
  const MannWhitney one = MannWhitneyU({2.0}, {1.0});
  EXPECT_DOUBLE_EQ(one.u, 1);
  EXPECT_DOUBLE_EQ(one.p, 1);
}

}  // namespace
}  // namespace tetrabot
