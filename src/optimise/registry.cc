#include "registry.h"

#include <array>

namespace tetrabot::optimise {

std::span<const AlgorithmEntry* const> Algorithms() {
  // one line per algorithm; every value of Algorithm must be here
  static const std::array<const AlgorithmEntry*, kAlgorithmNames.size()> entries{
      &GeneticAlgorithmEntry(), &HillClimberEntry(), &CmaesEntry(), &XnesEntry(),
      &DeEntry(),         &SadeEntry(),        &PsoGenEntry(), &Nsga2Entry()};
  return entries;
}

const AlgorithmEntry* FindAlgorithm(Algorithm a) {
  for (const AlgorithmEntry* e : Algorithms()) {
    if (e->algorithm == a) return e;
  }
  return nullptr;
}

std::unique_ptr<Optimiser> MakeOptimiser(const EvolveConfig& c, const Problem& problem) {
  const AlgorithmEntry* e = FindAlgorithm(c.algorithm);
  if (e == nullptr) {
    throw std::invalid_argument(std::string("MakeOptimiser: no algorithm '") +
                                ToString(c.algorithm) + "'");
  }
  return e->make(c, problem);
}

}  // namespace tetrabot::optimise
