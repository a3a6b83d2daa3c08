// The configuration of an evolution run (`tetrabot evolve --config`): plain
// structs whose defaults are the paper's setting (section II.C). Read from
// YAML with the same strict rules as robot specs: a file gives every field or
// starts with `extends: default`.
#pragma once

#include <string>

namespace tetrabot::optimise {

// The genetic algorithm of section II.C.
struct GaConfig {
  int population = 100;              // chromosomes per generation
  int survivors = 50;                // the best survive (elitism) and are the parents
  double mutation_rate = 0.05;       // per gene of a child
  std::string mutation = "uniform";  // uniform: a new value in the bounds; gaussian: a step
  double gaussian_sigma = 0.1;       // share of a gene's range, for gaussian mutation
  double convergence_share = 0.95;   // a gene has converged when this share share one value
};

// The hill climber the paper compares against.
struct HillClimbConfig {
  int patience = 500;   // tries without improvement that make a local maximum
  int batch = 1;        // mutants evaluated per step (the best is taken); 1 = classic
  // at a local maximum: "stop" the run, or "continue" climbing (until a
  // budget or cap), e.g. to give it the same budget as a GA run
  std::string at_local_maximum = "stop";
};

// When a run stops (besides convergence or a local maximum).
struct StopConfig {
  int max_generations = 600;   // generations (GA) or steps (hill climber); 0 = no cap
  long eval_budget = 0;        // simulations; 0 = no budget
  double time_budget = 0.0;    // s of wall time; 0 = none (not deterministic: see README)
};

struct EvolveConfig {
  std::string algorithm = "ga";     // ga | hillclimb
  int sines_per_motor = 2;          // n of equation (5)
  long long seed = 1;               // of the run's random generator
  double duration = 7.5;            // s, episode length (paper: 7.5 s)
  int cache_capacity = 200;         // fitness cache entries (recently used genomes)
  GaConfig ga;
  HillClimbConfig hillclimb;
  StopConfig stop;
};

inline constexpr const char* kEvolveFormat = "tetrabot-evolve";
inline constexpr int kEvolveFormatVersion = 1;

// Throws io::InputError naming `source` and the field.
void Validate(const EvolveConfig& c, const std::string& source);
EvolveConfig ParseEvolveConfig(const std::string& yaml_text, const std::string& source);
EvolveConfig LoadEvolveConfig(const std::string& path);
// Complete, commented YAML (round-trips exactly).
std::string ToYaml(const EvolveConfig& c);

// Parses a duration such as "90s", "10m", "1h30m", "2h" or plain seconds;
// throws io::InputError naming `option`.
double ParseDuration(const std::string& text, const std::string& option);

}  // namespace tetrabot::optimise
