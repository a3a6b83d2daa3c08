// pagmo2's algorithms as Optimisers: the only code of the project that
// includes pagmo's headers (with adapter.cc and algorithms.cc beside it).
// Internal to src/optimise/.
//
// pagmo minimises and evolves a population through `evolve`; the adapter
// makes one generation one call of evolve (gen = 1, the algorithm's memory
// on), hands every genome pagmo asks for to the run's CachedEvaluator (so
// the cache, threads and MPI apply), and saves pagmo's algorithm and
// population with Boost.Serialization inside the run's JSON checkpoint.
#pragma once

#include <pagmo/algorithm.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "tetrabot/optimise/algorithm.h"

namespace tetrabot::optimise::pagmo_adapter {

// How the adapter decides that an algorithm stopped by its own criterion.
enum class Convergence {
  kNone,            // the algorithm has none (PSO)
  kNoEvaluations,   // evolve returns before simulating (CMA-ES: ftol, xtol)
  kStateUnchanged,  // evolve simulated, then returned without adapting (xNES:
                    // its ftol and xtol are tested after the samples are
                    // scored): its state, the random generator aside, is
                    // byte for byte what it was
  kPopulationFlat,  // DE's rule after each generation: the best and worst
                    // individuals differ by less than xtol (summed over the
                    // genes) or ftol (fitness), as pagmo's de and sade test it
};

// How a generation is made and a run resumed.
//  - stepped: one call of pagmo's evolve (gen = 1, memory on) per
//    generation, and the algorithm and population saved with
//    Boost.Serialization (binary, as hex) in the checkpoint; for algorithms
//    whose memory carries everything from one call to the next and whose
//    serialisation is complete (CMA-ES, xNES, DE, SADE);
//  - replayed: generation g is pagmo's evolve with gen = g on a fresh
//    algorithm from the initial population, the fitness of the first g - 1
//    generations answered from the run's log of every fitness pagmo was
//    given (the checkpoint's state), only the last simulated: exactly
//    pagmo's run of g generations, whatever it keeps between generations.
//    pso_gen needs it: called again, it restarts its particles from their
//    best positions, and 2.18 does not serialise its velocities.
struct Setup {
  pagmo::algorithm algorithm{};  // stepped: seeded, verbosity 0, memory on
  // replayed: the algorithm of `generations` generations, seeded, verbosity 0
  std::function<pagmo::algorithm(unsigned generations)> replayed{};
  int population = 0;          // individuals of generation 0
  Convergence convergence = Convergence::kNone;
  double ftol = 0, xtol = 0;  // for kPopulationFlat (ftol also kStateUnchanged)
  // under randomised conditions, score the population again in each
  // generation's conditions before evolve (an algorithm that compares a
  // trial with its parent's stored fitness: DE, SADE)
  bool rescore_population = false;
  // the problem is stochastic to pagmo (a run under randomised conditions,
  // for an algorithm that then scores its memory again: PSO)
  bool stochastic = false;
  // a second objective (NSGA-II): pagmo's problem has two, minus the
  // distance and the power (W) or minus the robustness (m)
  SecondObjective second = SecondObjective::kNone;
};

// pagmo's objective vector of an evaluation (minimised): {-distance}, or
// with a second objective {-distance, power} or {-distance, -robustness};
// an unhealthy one is worse than any healthy in each (1 m back, 1e9 W).
std::vector<double> ObjectivesOf(const Evaluation& e, SecondObjective second);
// The evaluation of pagmo's objective vector (ObjectivesOf's inverse).
Evaluation EvaluationOf(const std::vector<double>& f, SecondObjective second);

// The genome the problem simulates for pagmo's decision vector x: each phase
// D wrapped into its period when its bounds span a whole one (D is
// periodic: sin(Ct + D) = sin(Ct + D + 2 pi)), every other gene clamped to
// its bounds. pagmo's CMA-ES and xNES sample outside the bounds; DE re-draws
// such genes and PSO clamps them before they reach here.
Genome Repair(const std::vector<double>& x, const control::GenomeBounds& bounds);

// An Optimiser running `setup.algorithm` over `problem` (which must
// outlive it); its initial population is drawn uniformly within the bounds
// from `seed`.
std::unique_ptr<Optimiser> MakeOptimiser(Setup setup, const Problem& problem, std::uint64_t seed);

// A 32-bit seed for pagmo (which takes unsigned) from the run's seed and a
// purpose tag: splitmix64 of both.
unsigned SeedFor(std::uint64_t run_seed, std::uint64_t purpose);

}  // namespace tetrabot::optimise::pagmo_adapter
