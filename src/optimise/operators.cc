// Genetic operators of the paper's GA (section II.C).
#include <algorithm>
#include <cstring>
#include <map>
#include <unordered_map>

#include "tetrabot/optimise/algorithm.h"

namespace tetrabot::optimise {

std::pair<int, int> DrawCutPoints(int length, Rng& rng) {
  // two distinct points from {1, ..., L-1}: both parents give genes to each child
  const auto n = static_cast<std::uint64_t>(length - 1);
  int a = 1 + static_cast<int>(rng.Below(n));
  int b = 1 + static_cast<int>(rng.Below(n - 1));
  if (b >= a) ++b;
  if (a > b) std::swap(a, b);
  return {a, b};
}

std::pair<Genome, Genome> TwoPointCrossover(const Genome& p1, const Genome& p2, int a, int b) {
  Genome c1 = p1, c2 = p2;
  for (int i = a; i < b; ++i) std::swap(c1[i], c2[i]);
  return {std::move(c1), std::move(c2)};
}

namespace {

void MutateGene(Genome& g, int i, const control::GenomeBounds& bounds, const MutationConfig& m,
                Rng& rng) {
  const double lo = bounds.lower[i], hi = bounds.upper[i];
  if (m.mutation == Mutation::kGaussian) {
    g[i] = std::clamp(g[i] + m.gaussian_sigma * (hi - lo) * rng.Normal(), lo, hi);
  } else {
    g[i] = rng.Uniform(lo, hi);
  }
}

}  // namespace

int Mutate(Genome& g, const control::GenomeBounds& bounds, const MutationConfig& m, Rng& rng,
           bool at_least_one) {
  int mutated = 0;
  for (int i = 0; i < static_cast<int>(g.size()); ++i) {
    if (rng.Bernoulli(m.mutation_rate)) {
      MutateGene(g, i, bounds, m, rng);
      ++mutated;
    }
  }
  if (mutated == 0 && at_least_one && !g.empty()) {
    MutateGene(g, static_cast<int>(rng.Below(g.size())), bounds, m, rng);
    mutated = 1;
  }
  return mutated;
}

std::vector<std::pair<int, int>> PairParents(const std::vector<const Genome*>& parents, Rng& rng) {
  const int n = static_cast<int>(parents.size());
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  auto same = [&](int i, int j) { return *parents[i] == *parents[j]; };
  // random pairs, redrawn while a pair of identical parents appears
  for (int attempt = 0; attempt < 20; ++attempt) {
    rng.Shuffle(order.begin(), order.end());
    bool ok = true;
    for (int i = 0; i + 1 < n && ok; i += 2) ok = !same(order[i], order[i + 1]);
    if (ok) {
      std::vector<std::pair<int, int>> pairs;
      for (int i = 0; i + 1 < n; i += 2) pairs.emplace_back(order[i], order[i + 1]);
      return pairs;
    }
  }
  // many identical parents: group them (in the shuffled order) and pair the
  // largest group with the next largest, which forms the most disparate pairs
  std::vector<std::vector<int>> groups;
  std::unordered_map<std::string, int> group_of;
  for (int i : order) {
    const auto [it, fresh] = group_of.emplace(GenomeKey(*parents[i]), groups.size());
    if (fresh) groups.emplace_back();
    groups[it->second].push_back(i);
  }
  std::vector<std::pair<int, int>> pairs;
  for (;;) {
    int first = -1, second = -1;
    for (int g = 0; g < static_cast<int>(groups.size()); ++g) {
      const size_t size = groups[g].size();
      if (size == 0) continue;
      if (first < 0 || size > groups[first].size()) {
        second = first;
        first = g;
      } else if (second < 0 || size > groups[second].size()) {
        second = g;
      }
    }
    if (second < 0) break;  // fewer than two distinct genomes left
    pairs.emplace_back(groups[first].back(), groups[second].back());
    groups[first].pop_back();
    groups[second].pop_back();
  }
  return pairs;
}

double ConvergedFraction(const std::vector<const Genome*>& genomes, double share) {
  if (genomes.empty()) return 0.0;
  const size_t length = genomes.front()->size();
  const double needed = share * static_cast<double>(genomes.size());
  size_t converged = 0;
  std::unordered_map<std::uint64_t, int> count;
  for (size_t i = 0; i < length; ++i) {
    count.clear();
    int most = 0;
    for (const Genome* g : genomes) {
      std::uint64_t bits;
      std::memcpy(&bits, &(*g)[i], sizeof bits);
      most = std::max(most, ++count[bits]);
    }
    converged += most >= needed - 1e-9;
  }
  return length == 0 ? 1.0 : static_cast<double>(converged) / static_cast<double>(length);
}

}  // namespace tetrabot::optimise
