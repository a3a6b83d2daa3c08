// The registry of optimisers: what the config reader and the run loop need
// of each algorithm, in one entry defined in the algorithm's own .cc file.
// Internal to src/optimise/.
//
// To add an algorithm: a value of `Algorithm` and its name (config.h), its
// section struct in EvolveConfig (config.h), and one .cc file defining its
// Optimiser and its entry, listed in Algorithms() (registry.cc).
#pragma once

#include <memory>
#include <span>
#include <string>
#include <type_traits>

#include "../io/yaml_fields.h"
#include "tetrabot/optimise/algorithm.h"
#include "tetrabot/optimise/config.h"

namespace tetrabot::optimise {

// An algorithm's section of the config file: its field table (see
// io/yaml_fields.h) instantiated for the visitors the config uses. Make one
// with SectionOf<decltype(visit)>() from a captureless generic lambda
// `[](auto& v, auto& c) { ... }` over EvolveConfig.
struct ConfigSection {
  void (*collect)(io::yaml::KeyCollector&, EvolveConfig&);
  void (*read)(io::yaml::Reader&, EvolveConfig&);
  void (*check)(io::yaml::RangeChecker&, const EvolveConfig&);
  void (*write)(io::yaml::Writer&, const EvolveConfig&);

  void Visit(io::yaml::KeyCollector& v, EvolveConfig& c) const { collect(v, c); }
  void Visit(io::yaml::Reader& v, EvolveConfig& c) const { read(v, c); }
  void Visit(io::yaml::RangeChecker& v, const EvolveConfig& c) const { check(v, c); }
  void Visit(io::yaml::Writer& v, const EvolveConfig& c) const { write(v, c); }
};

template <class VisitFn>
constexpr ConfigSection SectionOf() {
  return {[](io::yaml::KeyCollector& v, EvolveConfig& c) { VisitFn{}(v, c); },
          [](io::yaml::Reader& v, EvolveConfig& c) { VisitFn{}(v, c); },
          [](io::yaml::RangeChecker& v, const EvolveConfig& c) { VisitFn{}(v, c); },
          [](io::yaml::Writer& v, const EvolveConfig& c) { VisitFn{}(v, c); }};
}

using io::yaml::EnumChoice;

struct AlgorithmEntry {
  Algorithm algorithm;
  // its section of config.yaml, written in the order of Algorithms()
  ConfigSection section;
  // its rules between fields (ranges are checked before); called only when
  // this algorithm runs. Throws io::InputError naming `source` and the field.
  void (*validate)(const EvolveConfig& c, const std::string& source);
  // a new optimiser of `c` over `problem` (which must outlive it), before
  // Initialise; `c` has been validated
  std::unique_ptr<Optimiser> (*make)(const EvolveConfig& c, const Problem& problem);
  // the config version its section is new in: an older file's run takes
  // the section's defaults
  int since_version = 1;
};

// The entries, defined in each algorithm's .cc.
const AlgorithmEntry& GeneticAlgorithmEntry();  // ga.cc
const AlgorithmEntry& HillClimberEntry();       // hill_climber.cc
const AlgorithmEntry& CmaesEntry();             // pagmo/algorithms.cc, as the four below
const AlgorithmEntry& XnesEntry();
const AlgorithmEntry& DeEntry();
const AlgorithmEntry& SadeEntry();
const AlgorithmEntry& PsoGenEntry();
const AlgorithmEntry& Nsga2Entry();

// Every registered algorithm, in the order their sections are written.
std::span<const AlgorithmEntry* const> Algorithms();
// The entry of `a`, or nullptr if none is registered (a value outside the enum).
const AlgorithmEntry* FindAlgorithm(Algorithm a);

}  // namespace tetrabot::optimise
