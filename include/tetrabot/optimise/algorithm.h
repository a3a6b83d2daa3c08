// Optimisers (pagmo's "algorithm"): the paper's genetic algorithm and the
// hill climber it is compared with. Each advances one generation (or step) at
// a time through a CachedEvaluator and never sees threads; its whole state
// saves to JSON, so a run resumed from a checkpoint continues bit for bit.
// Each algorithm lives in its own .cc file and registers itself there
// (src/optimise/registry.h).
#pragma once

#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "tetrabot/optimise/config.h"
#include "tetrabot/optimise/evaluator.h"
#include "tetrabot/common/names.h"
#include "tetrabot/optimise/rng.h"

namespace tetrabot::optimise {

// Why a run stopped, as result.json and checkpoint.json spell it.
enum class StopReason {
  // the optimiser's own criteria (Optimiser::Finished): a run stopped by one
  // of them is finished for good, a resume does not continue it
  kConverged,           // the algorithm's convergence criterion (GA: the paper's 95 %)
  kNoDisparateParents,  // GA: all survivors identical, so no pair can mate
  kLocalMaximum,        // hill climber: `patience` tries without improvement
  // the run's caps (StopConfig), which a resume may raise
  kGenerationCap,  // stop.max_generations reached
  kEvalBudget,     // stop.eval_budget simulations reached
  kTimeBudget,     // stop.time_budget s of wall time reached
  // asked to stop (RunOptions::interrupt); the run resumes where it stopped
  kInterrupted,
};
inline constexpr NameTable<StopReason, 7> kStopReasonNames{
    {"converged", "no-disparate-parents", "local-maximum", "generation-cap", "eval-budget",
     "time-budget", "interrupted"}};
inline const char* ToString(StopReason r) { return kStopReasonNames(r); }
// True for the optimiser's own criteria (a run stopped by one is over).
inline bool IsOptimiserStop(StopReason r) {
  return r == StopReason::kConverged || r == StopReason::kNoDisparateParents ||
         r == StopReason::kLocalMaximum;
}

struct Individual {
  Genome genome;
  Evaluation eval;
};

// Fitness statistics of one generation, over its healthy individuals (m).
struct Summary {
  double best = 0, mean = 0, median = 0, worst = 0;  // m; kUnhealthyFitness if none is healthy
  // progress towards the algorithm's convergence criterion, in [0, 1]
  // (history.csv's converged_fraction): for the GA the share of gene
  // positions converged; the hill climber's 0 (as its files always had);
  // none (an empty cell, JSON null) for pagmo's algorithms, which have no
  // such measure
  std::optional<double> converged = 0.0;
  int unhealthy = 0;  // individuals of this generation that were unhealthy
};

// The interface the run loop drives: Initialise once (or Load a saved
// state), then Step until Finished() or a cap. Deterministic: the same seed
// and the same sequence of calls give the same results, whatever evaluator.
class Optimiser {
 public:
  virtual ~Optimiser() = default;
  // Evaluates the initial population (generation 0). Throws what the
  // evaluator throws.
  virtual void Initialise(CachedEvaluator& ev) = 0;
  // One generation (GA) or step (hill climber); generation() then grows by
  // one, unless the optimiser found it cannot go on (then Finished() says
  // why and generation() is unchanged). Throws what the evaluator throws.
  virtual void Step(CachedEvaluator& ev) = 0;
  // Why it stopped by itself (a reason for which IsOptimiserStop is true),
  // or nullopt while it can go on.
  virtual std::optional<StopReason> Finished() const = 0;
  // Statistics of the current generation (history.csv's row).
  virtual Summary Summarise() const = 0;
  // The fittest individual so far (best.json).
  virtual const Individual& Best() const = 0;
  // The current population (population.json); the hill climber's is its
  // current chromosome.
  virtual std::vector<Individual> Population() const = 0;
  // The current Pareto front (front.json), fastest first: its
  // non-dominated members, each with its second objective; empty for a
  // single-objective algorithm.
  virtual std::vector<Individual> Front() const { return {}; }
  // Its whole state (generation, random generator, population, ...) as a
  // JSON object, restored exactly by Load; the key "algorithm" is the run
  // loop's, which adds the algorithm's name.
  virtual nlohmann::json Save() const = 0;
  // Restores a state of Save of an optimiser of the same config. Throws
  // nlohmann::json::exception for a missing field or one of the wrong type.
  virtual void Load(const nlohmann::json& state) = 0;
  int generation() const { return generation_; }

 protected:
  int generation_ = 0;
};

// A new optimiser of `config.algorithm` over `problem` (which must outlive
// it); `config` must be valid (Validate). Throws std::invalid_argument when
// no optimiser is registered for config.algorithm.
std::unique_ptr<Optimiser> MakeOptimiser(const EvolveConfig& config, const Problem& problem);

// ---- genetic operators (paper II.C), exposed for tests

// Two distinct cut points 1 <= a < b <= L - 1 of a genome of length L >= 3.
std::pair<int, int> DrawCutPoints(int length, Rng& rng);
// Children of two-point crossover: the genes in [a, b) are swapped.
std::pair<Genome, Genome> TwoPointCrossover(const Genome& p1, const Genome& p2, int a, int b);
// Each gene mutated with probability `m.mutation_rate`: a new uniform value
// in its bounds (Mutation::kUniform) or a Gaussian step of gaussian_sigma *
// range clamped to them (kGaussian). With `at_least_one`, one random gene is
// mutated if none was. Returns the number of genes mutated.
int Mutate(Genome& g, const control::GenomeBounds& bounds, const MutationConfig& m, Rng& rng,
           bool at_least_one);
// Random pairs of the parents (each used once): pairs of identical genomes are
// never formed (redrawn). Returns fewer than parents.size() / 2 pairs when
// not enough disparate pairs exist; none when all parents are identical.
std::vector<std::pair<int, int>> PairParents(const std::vector<const Genome*>& parents, Rng& rng);
// Share of gene positions at which at least `share` of the genomes hold one identical value.
double ConvergedFraction(const std::vector<const Genome*>& genomes, double share);

}  // namespace tetrabot::optimise
