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
#include "tetrabot/optimise/problem.h"
#include "tetrabot/robust/conditions.h"
#include "tetrabot/sim/episode.h"

#include "tetrabot/common/names.h"

namespace tetrabot::optimise {

// ---- names

// The optimisers (pagmo's "algorithm").
enum class Algorithm {
  kGa,         // the genetic algorithm of section II.C
  kHillClimb,  // the hill climber the paper compares against
  // pagmo2's (src/optimise/pagmo/): new in config version 4
  kCmaes,   // covariance matrix adaptation evolution strategy (Hansen)
  kXnes,    // exponential natural evolution strategies (Glasmachers et al.)
  kDe,      // differential evolution (Storn and Price)
  kSade,    // self-adaptive differential evolution (jDE, iDE)
  kPsoGen,  // particle swarm optimisation, generational (batch evaluated)
  kNsga2,   // NSGA-II: a Pareto front of distance against a second objective
};
inline constexpr NameTable<Algorithm, 8> kAlgorithmNames{
    {"ga", "hillclimb", "cmaes", "xnes", "de", "sade", "pso_gen", "nsga2"}};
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

// ---- pagmo2's algorithms (src/optimise/pagmo/). Every field is pagmo's
// parameter of the same name, with pagmo's default (-1: pagmo computes it
// from the problem's dimension, as its documentation says), except the
// population, which pagmo leaves to the user: its defaults are the usual
// ones of each method (README). One generation is one call of pagmo's
// evolve with gen = 1 and memory on, so that a run steps, checkpoints and
// resumes as the GA does.

// CMA-ES (its section "cmaes"); population 0: 4 + floor(3 ln L) (Hansen).
struct CmaesConfig {
  int population = 0;
  double cc = -1, cs = -1, c1 = -1, cmu = -1;  // 1; -1: pagmo's (Hansen's) defaults
  double sigma0 = 0.5;  // 1, initial step size, a share of each gene's range
  double ftol = 1e-6;   // m; stop when the population's fitness spread is below it
  double xtol = 1e-6;   // 1; stop when the sampled step is below it
  bool force_bounds = false;  // clamp samples to the bounds (pagmo: worsens the adaptation)
};

// xNES (its section "xnes"); population 0: 4 + floor(3 ln L).
struct XnesConfig {
  int population = 0;
  double eta_mu = -1, eta_sigma = -1, eta_b = -1;  // 1; -1: pagmo's defaults
  double sigma0 = -1;  // 1; -1: pagmo's default
  double ftol = 1e-6;  // m
  double xtol = 1e-6;  // 1
  bool force_bounds = false;
};

// DE (its section "de").
struct DeConfig {
  int population = 20;
  double F = 0.8;   // 1, weight
  double CR = 0.9;  // 1, crossover probability
  int variant = 2;  // pagmo's mutation variant 1..10 (2: best/1/exp)
  double ftol = 1e-6;
  double xtol = 1e-6;
};

// SADE (its section "sade").
struct SadeConfig {
  int population = 20;
  int variant = 2;        // pagmo's mutation variant 1..18
  int variant_adptv = 1;  // 1: jDE, 2: iDE
  double ftol = 1e-6;
  double xtol = 1e-6;
};

// PSO, generational (its section "pso_gen"): the swarm is evaluated as one
// batch, so the evaluator's threads and MPI apply.
struct PsoGenConfig {
  int population = 20;
  double omega = 0.7298;  // 1, inertia weight (or constriction factor)
  double eta1 = 2.05;     // 1, social component
  double eta2 = 2.05;     // 1, cognitive component
  double max_vel = 0.5;   // 1, maximum velocity, a share of each gene's range
  int variant = 5;        // pagmo's algorithmic variant 1..6
  int neighb_type = 2;    // 1 gbest, 2 lbest, 3 Von Neumann, 4 adaptive random
  int neighb_param = 4;   // the neighbourhood's size parameter
};

// NSGA-II (its section "nsga2"): a Pareto front of the distance against a
// second objective (optimise/problem.h): the mean electrical power, or the
// robustness (the conditions section's aggregate, a lower quantile, over K
// randomised conditions; the distance is then the nominal episode's).
struct Nsga2Config {
  int population = 32;  // a multiple of 4, >= 8 (pagmo)
  double cr = 0.95;     // 1, crossover probability
  double eta_c = 10;    // 1, distribution index of the crossover
  double m = 0.01;      // 1, mutation probability
  double eta_m = 50;    // 1, distribution index of the mutation
  SecondObjective objective = SecondObjective::kPower;
};

// When a run stops (besides the algorithm's own criterion).
struct StopConfig {
  int max_generations = 600;  // generations (GA) or steps (hill climber); 0 = no cap
  long eval_budget = 0;       // simulations; 0 = no budget
  double time_budget = 0.0;   // s of wall time; 0 = none (not deterministic: see README)
};

// Firmware in the loop (its section "firmware"; control/servo_link.h): the
// servos commanded as the firmware that will run the gait does. All 0: a
// set point every step, the paper's simulation.
struct FirmwareConfig {
  double update_rate_hz = 0;  // Hz, goals per second; 0: every step
  int position_steps = 0;     // goal positions over position_range_deg; 0: continuous
  double position_range_deg = control::kDx117PositionRangeDeg;  // deg
  double latency_ms = 0;  // ms, from sampling a goal to its effect
};

// The servo link of a firmware section.
control::ServoLink LinkOf(const FirmwareConfig& f);

struct EvolveConfig {
  Algorithm algorithm = Algorithm::kGa;                  // the optimiser that runs
  sim::EngineKind engine = sim::EngineKind::kOde;        // the physics engine of every episode
  int sines_per_motor = paper::kPrototypeSinesPerMotor;  // n of equation (5)
  long long seed = 1;                                    // of the run's random generator
  double duration = paper::kEpisodeDurationS;            // s, episode length (paper II.C)
  int cache_capacity = 200;  // fitness cache entries (recently used genomes); 0 = no cache
  // the top motor (motor 0) idle: its offsets A and amplitudes B held at 0
  // (zero-width bounds), so the gait keeps the robot's 3-fold symmetry and
  // its cyclic permutations head 120 degrees apart (evolve --symmetric)
  bool symmetric = false;
  GaConfig ga;
  HillClimbConfig hillclimb;
  CmaesConfig cmaes;
  XnesConfig xnes;
  DeConfig de;
  SadeConfig sade;
  PsoGenConfig pso_gen;
  Nsga2Config nsga2;
  StopConfig stop;
  FirmwareConfig firmware;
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
// 4: pagmo2's single-objective algorithms' sections; 5: NSGA-II's. Older
// files are still read, the sections they lack taking the defaults.
// 6: `symmetric`, and the firmware section (firmware in the loop). Older
// files are still read, as not symmetric and with the perfect link they ran
// with.
inline constexpr int kEvolveFormatVersion = 6;
inline constexpr NameTable<bool, 2> kSymmetricNames{{"false", "true"}};

// The episode every genome of a run of `c` is scored in (every step
// recorded when the power is an objective).
sim::EpisodeSettings EpisodeSettingsOf(const EvolveConfig& c);
// The second objective of a run of `c`: NSGA-II's, none for the others.
SecondObjective SecondObjectiveOf(const EvolveConfig& c);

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
