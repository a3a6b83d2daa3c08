// The configuration of an evolution run (`tetrabot evolve --config`): plain
// structs whose defaults are the paper's setting (section II.C). Read from
// YAML with the same strict rules as robot specs: a file gives every field or
// starts with `extends: default`. Each algorithm has its own section; its
// fields, its rules and its optimiser are registered in its own .cc file
// (src/optimise/registry.h), so adding an algorithm adds a value to
// `Algorithm`, a section here and that file.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "tetrabot/model/paper.h"
#include "tetrabot/robust/conditions.h"
#include "tetrabot/sim/episode.h"

#include "tetrabot/common/names.h"

namespace tetrabot::optimise {

// ---- names

// The optimisers (pagmo's "algorithm").
enum class Algorithm {
  kGa,         // the genetic algorithm of section II.C
  kHillClimb,  // the hill climber the paper compares against
};
inline constexpr NameTable<Algorithm, 2> kAlgorithmNames{{"ga", "hillclimb"}};
inline const char* ToString(Algorithm a) { return kAlgorithmNames(a); }

// How a gene is mutated.
enum class Mutation {
  kUniform,   // a new value drawn uniformly within the gene's bounds (the paper)
  kGaussian,  // a Gaussian step of gaussian_sigma * range, clamped to the bounds
};
inline constexpr NameTable<Mutation, 2> kMutationNames{{"uniform", "gaussian"}};
inline const char* ToString(Mutation m) { return kMutationNames(m); }

// What the hill climber does at a local maximum.
enum class AtLocalMaximum {
  kStop,      // the run stops (reason local-maximum)
  kContinue,  // it keeps climbing until a cap or budget, e.g. to give it a GA run's budget
};
inline constexpr NameTable<AtLocalMaximum, 2> kAtLocalMaximumNames{{"stop", "continue"}};
inline const char* ToString(AtLocalMaximum a) { return kAtLocalMaximumNames(a); }

// ---- sections

// Mutation of a genome (Mutate() in algorithm.h), shared by the GA's
// children and the hill climber's mutants; each has its own copy.
struct MutationConfig {
  Mutation mutation = Mutation::kUniform;
  double mutation_rate = paper::kGaMutationRate;  // 1, probability per gene
  double gaussian_sigma = 0.1;  // 1, share of a gene's range (gaussian mutation only)
};

// The genetic algorithm of section II.C (its section "ga").
struct GaConfig : MutationConfig {
  int population = paper::kGaPopulation;  // chromosomes per generation
  int survivors = paper::kGaSurvivors;    // the best survive (elitism) and are the parents
  double convergence_share =
      paper::kGaConvergedShare;  // 1; a gene has converged when this share share one value
};

// The hill climber the paper compares against (its section "hillclimb").
// Its mutation settings were the ga section's before config version 2; a
// version-1 file's hill climber still takes them from there.
struct HillClimbConfig : MutationConfig {
  int patience = 500;  // tries without improvement that make a local maximum
  int batch = 1;       // mutants evaluated per step (the best is taken); 1 = classic
  AtLocalMaximum at_local_maximum = AtLocalMaximum::kStop;
};

// When a run stops (besides the algorithm's own criterion).
struct StopConfig {
  int max_generations = 600;  // generations (GA) or steps (hill climber); 0 = no cap
  long eval_budget = 0;       // simulations; 0 = no budget
  double time_budget = 0.0;   // s of wall time; 0 = none (not deterministic: see README)
};

struct EvolveConfig {
  Algorithm algorithm = Algorithm::kGa;                  // the optimiser that runs
  sim::EngineKind engine = sim::EngineKind::kOde;        // the physics engine of every episode
  int sines_per_motor = paper::kPrototypeSinesPerMotor;  // n of equation (5)
  long long seed = 1;                                    // of the run's random generator
  double duration = paper::kEpisodeDurationS;            // s, episode length (paper II.C)
  int cache_capacity = 200;  // fitness cache entries (recently used genomes); 0 = no cache
  GaConfig ga;
  HillClimbConfig hillclimb;
  StopConfig stop;
  // randomised conditions (robust/conditions.h): every genome of generation
  // g scored over the same K conditions drawn from (seed, g), its fitness
  // their aggregate; none: the nominal episode alone (the paper)
  std::optional<robust::ConditionsSpec> conditions;
};

// ---- files

inline constexpr const char* kEvolveFormat = "tetrabot-evolve";
// 2: the hillclimb section has its own mutation, mutation_rate and
// gaussian_sigma. Version 1 files are still read (see HillClimbConfig).
// 3: the engine. Version 1 and 2 files are still read, as ODE's (the only
// engine there was).
inline constexpr int kEvolveFormatVersion = 3;

// The episode every genome of a run of `c` is scored in.
sim::EpisodeSettings EpisodeSettingsOf(const EvolveConfig& c);

// The K conditions generation g of a run of `c` (with c.conditions) over
// `robot` scores every genome in: drawn from (c.seed, g), compiled and
// settled. Throws io::InputError naming `source` for a drawn robot that is
// not valid, and what sim::Start throws.
struct TrainingSet {
  std::vector<robust::Condition> drawn;
  std::shared_ptr<const robust::Scenarios> scenarios;  // one per drawn condition
};
TrainingSet TrainingSetOf(const EvolveConfig& c, const model::RobotSpec& robot, int generation,
                          const std::string& source);
// The scenarios of `drawn` conditions of c.conditions (as TrainingSetOf
// makes them; an MPI worker makes rank 0's this way).
std::shared_ptr<const robust::Scenarios> ScenariosOf(const EvolveConfig& c,
                                                     const model::RobotSpec& robot,
                                                     const std::vector<robust::Condition>& drawn,
                                                     const std::string& source);

// Checks every field of every section against its range (the conditions
// section when read), then the rules
// between fields of `c.algorithm` (for the GA: survivors <= population <=
// 2 * survivors, survivors even, cache_capacity 0 or >= population); another
// algorithm's section is only range-checked. An engine this build lacks is
// refused with how to get it. Throws io::InputError naming
// `source` and the field, e.g. "evolve.yaml: field 'ga.survivors': ...".
void Validate(const EvolveConfig& c, const std::string& source);
// Throws io::InputError naming `source` unless `c` suits `robot`: its
// episode (duration at the robot's step) takes 1 to model::kMaxEpisodeSteps
// steps, and its conditions (if any) keep every varied robot valid
// (robust::CheckAgainst).
void CheckWithRobot(const EvolveConfig& c, const model::RobotSpec& robot,
                    const std::string& source);
// Reads a config of version 1, 2 or 3 and validates it. Throws io::InputError
// naming `source`, the line and the field: malformed YAML, a wrong format or
// version, an unknown or missing field, a value out of range.
EvolveConfig ParseEvolveConfig(const std::string& yaml_text, const std::string& source);
// ParseEvolveConfig of the file at `path` (throws io::InputError, also when
// it cannot be read).
EvolveConfig LoadEvolveConfig(const std::string& path);
// Complete, commented YAML of the current version (round-trips exactly).
std::string ToYaml(const EvolveConfig& c);

// The algorithm named `name` (as in kAlgorithmNames); throws io::InputError
// "<where>: 'x' is not allowed, allowed ga, hillclimb", `where` naming what
// gave it (e.g. "evolve.yaml: field 'algorithm'" or "--algorithm").
Algorithm ParseAlgorithm(const std::string& name, const std::string& where);

// Parses a duration such as "90s", "10m", "1h30m", "2h" or plain seconds;
// throws io::InputError naming `option`.
double ParseDuration(const std::string& text, const std::string& option);

}  // namespace tetrabot::optimise
