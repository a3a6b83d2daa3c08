// Rank statistics shared by the rooms that compare two engines' results: the
// engines analysis (analysis/engines.h) and the run loop's re-evaluation of a
// run's final population in a verify engine (optimise/run.h). They live here,
// below both, because optimise/ may not depend on analysis/.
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

}  // namespace tetrabot
