// Tests src/optimise/operators.cc: the GA's operators (paper II.C).
#include <gtest/gtest.h>

#include <set>

#include "tetrabot/optimise/algorithm.h"

namespace tetrabot::optimise {
namespace {

Genome Iota(int n, double base) {
  Genome g(n);
  for (int i = 0; i < n; ++i) g[i] = base + i;
  return g;
}

TEST(Crossover, KeepsGenesOfBothParentsAtTheirPositions) {
  const Genome a = Iota(32, 0.0), b = Iota(32, 1000.0);
  Rng rng(3);
  std::set<int> seen_a, seen_b;
  for (int trial = 0; trial < 500; ++trial) {
    const auto [lo, hi] = DrawCutPoints(32, rng);
    ASSERT_GE(lo, 1);
    ASSERT_LT(lo, hi);
    ASSERT_LE(hi, 31);
    seen_a.insert(lo);
    seen_b.insert(hi);
    const auto [c1, c2] = TwoPointCrossover(a, b, lo, hi);
    for (int i = 0; i < 32; ++i) {
      const bool middle = i >= lo && i < hi;
      EXPECT_EQ(c1[i], middle ? b[i] : a[i]);
      EXPECT_EQ(c2[i], middle ? a[i] : b[i]);
    }
  }
  // the cut points cover their whole range
  EXPECT_EQ(*seen_a.begin(), 1);
  EXPECT_EQ(*seen_b.rbegin(), 31);
  EXPECT_GE(seen_a.size(), 29u);
}

TEST(Mutation, RateIsStatisticallyRightAndValuesInBounds) {
  model::GenomeSpec spec;
  const control::GenomeBounds bounds = control::Bounds(spec, 2);
  GaConfig ga;  // 5 %
  Rng rng(11);
  long mutated = 0, genes = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    Genome g(32);
    for (int i = 0; i < 32; ++i) g[i] = 0.5 * (bounds.lower[i] + bounds.upper[i]);
    const Genome before = g;
    const int n = Mutate(g, bounds, ga, rng, false);
    int changed = 0;
    for (int i = 0; i < 32; ++i) {
      changed += g[i] != before[i];
      EXPECT_GE(g[i], bounds.lower[i]);
      EXPECT_LE(g[i], bounds.upper[i]);
    }
    EXPECT_EQ(n, changed);
    mutated += n;
    genes += 32;
  }
  // 160 000 genes: the binomial standard deviation of the rate is 0.00054
  EXPECT_NEAR(static_cast<double>(mutated) / genes, 0.05, 0.0025);
}

TEST(Mutation, AtLeastOneGeneAndGaussianStaysInBounds) {
  model::GenomeSpec spec;
  const control::GenomeBounds bounds = control::Bounds(spec, 1);
  GaConfig ga;
  ga.mutation_rate = 0.0;
  Rng rng(5);
  Genome g(16, 0.0);
  EXPECT_EQ(Mutate(g, bounds, ga, rng, false), 0);
  EXPECT_EQ(Mutate(g, bounds, ga, rng, true), 1);
  ga.mutation_rate = 1.0;
  ga.mutation = Mutation::kGaussian;
  ga.gaussian_sigma = 5.0;  // steps far beyond the range are clamped
  for (int k = 0; k < 200; ++k) {
    Mutate(g, bounds, ga, rng, false);
    for (int i = 0; i < 16; ++i) {
      EXPECT_GE(g[i], bounds.lower[i]);
      EXPECT_LE(g[i], bounds.upper[i]);
    }
  }
}

std::vector<const Genome*> Ptrs(const std::vector<Genome>& v) {
  std::vector<const Genome*> p;
  for (const Genome& g : v) p.push_back(&g);
  return p;
}

TEST(Pairing, EachParentOnceAndNeverIdenticalParents) {
  Rng rng(9);
  std::vector<Genome> parents;
  for (int i = 0; i < 50; ++i) parents.push_back(Genome(4, i % 7));  // 7 distinct genomes
  for (int trial = 0; trial < 100; ++trial) {
    const auto pairs = PairParents(Ptrs(parents), rng);
    ASSERT_EQ(pairs.size(), 25u);
    std::set<int> used;
    for (const auto& [a, b] : pairs) {
      EXPECT_NE(parents[a], parents[b]);
      EXPECT_TRUE(used.insert(a).second);
      EXPECT_TRUE(used.insert(b).second);
    }
  }
}

TEST(Pairing, FormsAsManyDisparatePairsAsExist) {
  Rng rng(1);
  const Genome a(4, 1.0), b(4, 2.0), c(4, 3.0);
  // all identical: none
  EXPECT_TRUE(PairParents(Ptrs({a, a, a, a}), rng).empty());
  // three of one, one other: one pair
  EXPECT_EQ(PairParents(Ptrs({a, b, a, a}), rng).size(), 1u);
  // B, C and four A: two pairs (B-A, C-A), which pairing B with C first would miss
  for (int trial = 0; trial < 50; ++trial) {
    const std::vector<Genome> p{b, c, a, a, a, a};
    const auto pairs = PairParents(Ptrs(p), rng);
    ASSERT_EQ(pairs.size(), 2u);
    for (const auto& [i, j] : pairs) EXPECT_NE(p[i], p[j]);
  }
}

TEST(Convergence, CriterionOnConstructedPopulations) {
  std::vector<Genome> pop(100, Genome{1.0, 2.0, 3.0});
  EXPECT_EQ(ConvergedFraction(Ptrs(pop), 0.95), 1.0);
  for (int i = 0; i < 5; ++i) pop[i][0] = 10.0 + i;  // 95 share gene 0: still converged
  EXPECT_EQ(ConvergedFraction(Ptrs(pop), 0.95), 1.0);
  pop[5][0] = 99.0;  // 94 share gene 0
  EXPECT_NEAR(ConvergedFraction(Ptrs(pop), 0.95), 2.0 / 3.0, 1e-12);
  for (int i = 0; i < 50; ++i) pop[i][1] = 7.0;  // gene 1 split 50/50
  EXPECT_NEAR(ConvergedFraction(Ptrs(pop), 0.95), 1.0 / 3.0, 1e-12);
  // identical means identical bits: a value one ulp away is another value
  std::vector<Genome> near(100, Genome{1.0});
  for (int i = 0; i < 10; ++i) near[i][0] = std::nextafter(1.0, 2.0);
  EXPECT_EQ(ConvergedFraction(Ptrs(near), 0.95), 0.0);
}

TEST(Rng, DeterministicAndRestorable) {
  Rng a(42), b(42);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.Uniform01(), b.Uniform01());
  const std::string state = a.Save();
  const double next = a.Uniform(0, 1);
  Rng c(0);
  c.Load(state);
  EXPECT_EQ(c.Uniform(0, 1), next);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_LT(a.Below(7), 7u);
    const double u = a.Uniform01();
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
}

}  // namespace
}  // namespace tetrabot::optimise
