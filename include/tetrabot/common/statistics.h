// Rank statistics shared by the rooms that compare two engines' results: the
// engines analysis (analysis/engines.h) and the run loop's re-evaluation of a
// run's final population in a verify engine (optimise/run.h). They live here,
// below both, because optimise/ may not depend on analysis/. The Mann-Whitney
// U test compares two optimisers' results over seeds (the optimisers-library
// experiment).
#pragma once

#include <vector>

namespace tetrabot {

// Ranks 1..n of `x`, ties given the mean of the ranks they span (2 and 3 tied
// are both 2.5). Throws nothing.
std::vector<double> AverageRanks(const std::vector<double>& x);

// Spearman's rank correlation: the Pearson correlation of the AverageRanks of
// `a` and `b`. NaN when there are fewer than 2 pairs or either side's ranks
// are all equal. Throws std::invalid_argument when the sizes differ.
double Spearman(const std::vector<double>& a, const std::vector<double>& b);

// The Mann-Whitney U test (Wilcoxon rank-sum test) of two independent
// samples, two-sided: do values of `a` tend to be larger or smaller than
// values of `b`?
//  - u: U of `a`, the pairs (a_i, b_j) with a_i > b_j, a tie counting one
//    half; U of `b` is n_a n_b - u.
//  - p: the two-sided p-value, 2 min(P(U <= u), P(U >= u)) capped at 1,
//    under the null hypothesis that every assignment of the pooled values
//    to the two samples is equally likely (ties given the mean of their
//    ranks). Exact (kExact): that distribution enumerated (the number of
//    ways n_a of the pooled ranks sum to each total, by the standard
//    recursion over the ranks; with ties the midranks, so the p-value is
//    the exact conditional one). Normal (kNormal): the normal
//    approximation with the tie correction of the variance,
//    var = n_a n_b / 12 ((N + 1) - sum(t^3 - t) / (N (N - 1))), and a
//    continuity correction of 1/2; p = 1 when every value is tied.
//  - rank_biserial: r = 2 u / (n_a n_b) - 1 = 1 - 2 U_b / (n_a n_b), in
//    [-1, 1]: +1 when every value of `a` is above every value of `b`, -1
//    when below, 0 for no tendency. common_language = u / (n_a n_b), the
//    probability that a random value of `a` exceeds one of `b` (ties one
//    half); r = 2 common_language - 1.
// kAuto is exact when both samples have at most kMannWhitneyExactMax values,
// else normal. Throws std::invalid_argument for an empty sample or a value
// that is not finite.
enum class MannWhitneyMethod { kAuto, kExact, kNormal };
inline constexpr int kMannWhitneyExactMax = 10;
struct MannWhitney {
  double u = 0;
  double p = 1;
  bool exact = false;  // the p-value's method: exact, else the normal approximation
  double rank_biserial = 0;
  double common_language = 0.5;
};
MannWhitney MannWhitneyU(const std::vector<double>& a, const std::vector<double>& b,
                         MannWhitneyMethod method = MannWhitneyMethod::kAuto);

}  // namespace tetrabot
