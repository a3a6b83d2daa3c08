// Optimisers (pagmo's "algorithm"): the paper's genetic algorithm and the hill
// climber it is compared with. Each advances one generation (or step) at a
// time through a CachedEvaluator and never sees threads; its whole state saves
// to JSON, so a run resumed from a checkpoint continues bit for bit.
#pragma once

#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <utility>
#include <vector>

#include "tetrabot/optimise/config.h"
#include "tetrabot/optimise/evaluator.h"
#include "tetrabot/optimise/rng.h"

namespace tetrabot::optimise {

struct Individual {
  Genome genome;
  Evaluation eval;
};

// Fitness statistics of one generation, over its healthy individuals (m).
struct Summary {
  double best = 0, mean = 0, median = 0, worst = 0;
  double converged = 0;   // share of gene positions converged (GA; 0 for the hill climber)
  int unhealthy = 0;      // individuals of this generation that were unhealthy
};

class Optimiser {
 public:
  virtual ~Optimiser() = default;
  // Evaluates the initial population (generation 0).
  virtual void Initialise(CachedEvaluator& ev) = 0;
  // One generation (GA) or step (hill climber).
  virtual void Step(CachedEvaluator& ev) = 0;
  // Why it stopped by itself ("converged": the paper's 95 % criterion;
  // "no-disparate-parents": all survivors identical; "local-maximum"), or "".
  virtual std::string Finished() const = 0;
  virtual Summary Summarise() const = 0;
  virtual const Individual& Best() const = 0;
  virtual std::vector<Individual> Population() const = 0;
  virtual nlohmann::json Save() const = 0;
  virtual void Load(const nlohmann::json& state) = 0;
  int generation() const { return generation_; }

 protected:
  int generation_ = 0;
};

std::unique_ptr<Optimiser> MakeOptimiser(const EvolveConfig& config, const Problem& problem);

// ---- genetic operators (paper II.C), exposed for tests

// Two distinct cut points 1 <= a < b <= L - 1 of a genome of length L >= 3.
std::pair<int, int> DrawCutPoints(int length, Rng& rng);
// Children of two-point crossover: the genes in [a, b) are swapped.
std::pair<Genome, Genome> TwoPointCrossover(const Genome& p1, const Genome& p2, int a, int b);
// Each gene mutated with probability `rate`: a new uniform value in its bounds
// ("uniform") or a Gaussian step of sigma * range clamped to them
// ("gaussian"). With `at_least_one`, one random gene is mutated if none was.
// Returns the number of genes mutated.
int Mutate(Genome& g, const control::GenomeBounds& bounds, const GaConfig& ga, Rng& rng,
           bool at_least_one);
// Random pairs of the parents (each used once): pairs of identical genomes are
// never formed (redrawn). Returns fewer than parents.size() / 2 pairs when
// not enough disparate pairs exist; none when all parents are identical.
std::vector<std::pair<int, int>> PairParents(const std::vector<const Genome*>& parents, Rng& rng);
// Share of gene positions at which at least `share` of the genomes hold one identical value.
double ConvergedFraction(const std::vector<const Genome*>& genomes, double share);

}  // namespace tetrabot::optimise
