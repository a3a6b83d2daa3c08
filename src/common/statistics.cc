#include "tetrabot/common/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

namespace tetrabot {

std::vector<double> AverageRanks(const std::vector<double>& x) {
  const size_t n = x.size();
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t i, size_t j) { return x[i] < x[j]; });
  std::vector<double> rank(n);
  for (size_t i = 0; i < n;) {
    size_t j = i + 1;
    while (j < n && x[order[j]] == x[order[i]]) ++j;
    // positions i..j-1 hold ranks i+1..j: their mean
    const double mean = 0.5 * static_cast<double>(i + 1 + j);
    for (size_t k = i; k < j; ++k) rank[order[k]] = mean;
    i = j;
  }
  return rank;
}

double Spearman(const std::vector<double>& a, const std::vector<double>& b) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (a.size() != b.size()) {
    throw std::invalid_argument("Spearman: " + std::to_string(a.size()) + " against " +
                                std::to_string(b.size()) + " values");
  }
  const size_t n = a.size();
  if (n < 2) return kNaN;
  const std::vector<double> ra = AverageRanks(a), rb = AverageRanks(b);
  const double mean = 0.5 * static_cast<double>(n + 1);  // of any ranks 1..n, ties averaged
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < n; ++i) {
    const double da = ra[i] - mean, db = rb[i] - mean;
    sab += da * db;
    saa += da * da;
    sbb += db * db;
  }
  if (saa == 0 || sbb == 0) return kNaN;
  return sab / std::sqrt(saa * sbb);
}

}  // namespace tetrabot

namespace tetrabot {

namespace {

// P(U <= u) and P(U >= u) exactly: the number of ways to pick n_a of the
// pooled (mid)ranks for each rank sum, by the recursion over the ranks
// ways_k(s) += ways_{k-1}(s - r) (ranks doubled, so that midranks of ties
// are integers too).
std::pair<double, double> ExactTails(const std::vector<double>& ranks, size_t na, long long sum2) {
  std::vector<long long> doubled;
  long long total = 0;
  for (double r : ranks) {
    doubled.push_back(std::llround(2 * r));
    total += doubled.back();
  }
  // ways[k][s]: subsets of k ranks with doubled sum s
  std::vector<std::vector<double>> ways(na + 1, std::vector<double>(total + 1, 0.0));
  ways[0][0] = 1;
  size_t seen = 0;
  for (long long r : doubled) {
    ++seen;
    for (size_t k = std::min(seen, na); k >= 1; --k) {
      for (long long s = total; s >= r; --s) ways[k][s] += ways[k - 1][s - r];
    }
  }
  double all = 0, below = 0, above = 0;
  for (long long s = 0; s <= total; ++s) {
    all += ways[na][s];
    if (s <= sum2) below += ways[na][s];
    if (s >= sum2) above += ways[na][s];
  }
  return {below / all, above / all};
}

}  // namespace

MannWhitney MannWhitneyU(const std::vector<double>& a, const std::vector<double>& b,
                         MannWhitneyMethod method) {
  if (a.empty() || b.empty()) {
    throw std::invalid_argument("MannWhitneyU: a sample is empty (" + std::to_string(a.size()) +
                                " against " + std::to_string(b.size()) + " values)");
  }
  std::vector<double> pooled = a;
  pooled.insert(pooled.end(), b.begin(), b.end());
  for (double x : pooled) {
    if (!std::isfinite(x)) throw std::invalid_argument("MannWhitneyU: a value is not finite");
  }
  const size_t na = a.size(), nb = b.size(), n = pooled.size();
  const std::vector<double> ranks = AverageRanks(pooled);
  double ra = 0;
  for (size_t i = 0; i < na; ++i) ra += ranks[i];
  const double nab = static_cast<double>(na) * static_cast<double>(nb);
  MannWhitney m;
  m.u = ra - 0.5 * static_cast<double>(na) * static_cast<double>(na + 1);
  m.common_language = m.u / nab;
  m.rank_biserial = 2 * m.common_language - 1;
  const bool exact =
      method == MannWhitneyMethod::kExact ||
      (method == MannWhitneyMethod::kAuto && na <= static_cast<size_t>(kMannWhitneyExactMax) &&
       nb <= static_cast<size_t>(kMannWhitneyExactMax));
  m.exact = exact;
  if (exact) {
    const auto [below, above] = ExactTails(ranks, na, std::llround(2 * ra));
    m.p = std::min(1.0, 2 * std::min(below, above));
    return m;
  }
  // the tie correction: sum over groups of t tied values of t^3 - t
  std::vector<double> sorted = pooled;
  std::sort(sorted.begin(), sorted.end());
  double ties = 0;
  for (size_t i = 0; i < n;) {
    size_t j = i + 1;
    while (j < n && sorted[j] == sorted[i]) ++j;
    const double t = static_cast<double>(j - i);
    ties += t * t * t - t;
    i = j;
  }
  const double nn = static_cast<double>(n);
  const double var = nab / 12 * ((nn + 1) - ties / (nn * (nn - 1)));
  if (!(var > 0)) {
    m.p = 1;
    return m;
  }
  const double z = (std::fabs(m.u - 0.5 * nab) - 0.5) / std::sqrt(var);
  m.p = std::min(1.0, std::erfc(z / std::sqrt(2.0)));
  return m;
}

}  // namespace tetrabot
