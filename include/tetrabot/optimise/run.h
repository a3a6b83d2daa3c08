// The run loop of `tetrabot evolve`: an optimiser, a cached parallel
// evaluator, and a run directory written atomically after every generation
// so that a run killed at any moment resumes to exactly the same result.
//
// Run directory (written by src/optimise/run_files.cc; fitness in cm):
//   config.yaml      the resolved evolution config (all fields)
//   robot.yaml       the resolved robot spec (all fields)
//   history.csv      one row per generation; deterministic: the same seed gives
//                    the same bytes, whatever the thread count or resumes
//   timing.csv       wall time and simulations per second per generation
//   best.json        the best controller so far (loadable by `tetrabot simulate`)
//   checkpoint.json  everything needed to continue
//   population.json  the final population (at the end)
//   result.json      why and where the run stopped (with a verify engine: the
//                    best's fitness in both engines, the population's summary)
//   verify.json      with a verify engine: both engines' fitness of every
//                    member of population.json, in its order (at the end)
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tetrabot/model/spec.h"
#include "tetrabot/optimise/algorithm.h"
#include "tetrabot/optimise/config.h"
#include "tetrabot/robust/robustness.h"

namespace tetrabot::optimise {

// What the progress callback is given after every generation.
struct Progress {
  int generation = 0;            // generations (GA) or steps (hill climber) done
  int max_generations = 0;       // the cap; 0: no cap
  Summary summary;               // of this generation (m)
  EvaluationCounts counts;       // of the whole run, resumes included
  double simulations_per_s = 0;  // over this process's part of the run
  double elapsed_s = 0;          // wall time of the whole run, resumes included
  double eta_s = -1;             // s left at the current rate to the nearest cap; < 0 unknown
  int workers = 1;               // the evaluator's workers
};
using ProgressFn = std::function<void(const Progress&)>;

// One genome's fitness in the run's engine and in the verify engine.
struct FitnessPair {
  Evaluation run;     // in the run's engine (fitness in m), as the run scored it
  Evaluation verify;  // in the verify engine (fitness in m)
};

// The final population in both engines, summarised. Means and medians are
// over the healthy members of that engine (kUnhealthyFitness when none is);
// the paired statistics over the members healthy in both.
struct VerifiedPopulation {
  int count = 0;                        // members
  int run_healthy = 0;                  // of them healthy in the run's engine
  int healthy = 0;                      // of them healthy in the verify engine
  int healthy_in_both = 0;              // the pairs the paired statistics are over
  double run_mean = 0, run_median = 0;  // m, in the run's engine
  double mean = 0, median = 0;          // m, in the verify engine
  // the median of verify / run fitness over the pairs healthy in both whose
  // run fitness is above 0 (absent: none is)
  std::optional<double> median_ratio;
  // Spearman's rank correlation of the two fitness lists over the pairs
  // healthy in both (absent: undefined, under 2 pairs or all ranks tied)
  std::optional<double> spearman;
};

// The fittest distinct genomes of the final population (by the run's
// fitness, healthy in the run's engine; a converged population repeats its
// best, which counts once), at most kVerifyFittest, in both engines: do the
// gaits evolution found keep their distance in another engine?
inline constexpr int kVerifyFittest = 10;
struct VerifiedFittest {
  int count = 0;                  // distinct genomes taken
  int healthy = 0;                // of them healthy in the verify engine
  double run_mean = 0;            // m, their mean fitness in the run's engine
  double mean = 0;                // m, their mean in the verify engine (unhealthy count 0 m)
  std::optional<double> ratio;    // mean / run_mean (absent: run_mean is not above 0)
};

// The final best and population re-evaluated in another engine (the verify
// engine) after the run: how much of what evolution found belongs to the
// run's engine. The run's own fitness is never changed by it.
struct Verification {
  sim::EngineKind run_engine = sim::EngineKind::kOde;  // the run's engine
  sim::EngineKind engine = sim::EngineKind::kOde;      // the verify engine
  FitnessPair best;                                    // the run's best
  VerifiedPopulation population;
  VerifiedFittest fittest;
  // the final population, in population.json's order (verify.json; empty
  // where read from result.json, which holds the summary only)
  std::vector<FitnessPair> members;
};

// How a run ended (result.json holds the same).
struct RunResult {
  // why it stopped; kInterrupted: asked to stop, and it resumes where it
  // stopped; any other: finished (a cap can be raised on resume)
  StopReason reason = StopReason::kInterrupted;
  sim::EngineKind engine = sim::EngineKind::kOde;  // of every episode of the run
  int generations = 0;      // generations (GA) or steps (hill climber) done
  EvaluationCounts counts;  // of the whole run, resumes included
  Individual best;          // the fittest so far (fitness in m)
  double elapsed_s = 0;     // s of wall time of the whole run, resumes included
  // with a verify engine, once the run finished (never when interrupted)
  std::optional<Verification> verify;
  // with conditions, once the run finished: the best on the held-out set
  // (conditions.held_out_seed; never the training conditions), in the run's
  // engine, on this process's threads
  std::optional<robust::HeldOutFigures> held_out;
};

struct RunOptions {
  int threads = 0;                               // worker threads; 0: every core
  ProgressFn progress;                           // called after every generation
  const std::atomic<bool>* interrupt = nullptr;  // set to stop after the current generation
  // an evaluator to use instead of a thread pool of `threads` (e.g. MPI), and
  // a hook called with the run's robot and config before the first evaluation
  Evaluator* evaluator = nullptr;
  std::function<void(const model::RobotSpec&, const EvolveConfig&)> on_start;
  // s of wall time between writes of the run directory; 0 writes after every
  // generation. A hill climber's generation is one simulation, and rewriting
  // a long history after each would cost more than the simulation. The final
  // state is always written, and a resume from an older checkpoint repeats the
  // same generations, so the results do not depend on it.
  double write_interval_s = 0;
  // The engine that re-evaluates the final best and population once the run
  // finishes (result.json's "verify", verify.json); absent: none. It is
  // recorded in the checkpoint, so a resume without it keeps the run's, and a
  // resume with it replaces it (a finished run is then verified afresh: a
  // run can be verified after the fact). It never changes the run: the run's
  // fitness, history and best are the same with and without it. Evaluated on
  // this process's threads (`threads`; under MPI too: the workers know only
  // the run's engine), without the fitness cache, and not counted in the
  // run's evaluations.
  std::optional<sim::EngineKind> verify_engine;
};

// What a resume is asked to change (`tetrabot evolve --resume` with other
// options). What defines the run cannot change: a robot or config given at
// all, or sines, algorithm or seed other than the run's, is refused. The caps
// can: those given replace the run's (and are written to its config.yaml).
struct ResumeOverrides {
  bool robot_given = false;   // a robot spec given (refused: the run's is its robot.yaml)
  bool config_given = false;  // a config given (refused: the run's is its config.yaml)
  std::optional<int> sines_per_motor;
  std::optional<Algorithm> algorithm;
  std::optional<sim::EngineKind> engine;
  std::optional<long long> seed;
  std::optional<int> max_generations;  // generations (GA) or steps; 0 = no cap
  std::optional<long> eval_budget;     // simulations; 0 = none
  std::optional<double> time_budget;   // s of wall time; 0 = none
};

// Throws io::InputError unless `dir` is absent or an empty directory.
void CheckNewRunDirectory(const std::string& dir);

// A new run in `dir` (created; must be absent or empty), to its end.
// Throws io::InputError (nothing written) for an invalid config or robot, or
// a directory that exists and is not empty; io::WriteError for one that
// cannot be created; afterwards io::WriteError for a file that cannot be
// written (a full disk, a read-only or deleted directory: never recreated)
// or what the evaluator throws, the directory then holding the last
// checkpoint intact.
RunResult StartRun(const model::RobotSpec& robot, const EvolveConfig& config,
                   const std::string& dir, const RunOptions& options);

// Continues the run in `dir` from its checkpoint, bit for bit as if it had
// not stopped (a run killed before its first checkpoint begins again from its
// config.yaml and robot.yaml). Throws io::InputError, with the run directory
// untouched, when `dir` is not a run directory, its files are malformed or of
// a version this program does not read, its checkpoint does not match its
// checksum (altered or corrupted), or `overrides` changes what defines the run (the
// messages name the evolve options: "--sines: 3 differs from the resumed
// run's sines_per_motor 1"); afterwards as StartRun.
RunResult ResumeRun(const std::string& dir, const ResumeOverrides& overrides,
                    const RunOptions& options);

// A row of a run's history.csv as written (fitness in cm).
struct HistoryCsvRow {
  int generation = 0;
  EvaluationCounts counts;
  double best_cm = 0, mean_cm = 0, median_cm = 0, worst_cm = 0;
  std::optional<double> converged;  // an empty cell: the algorithm has no such measure
};
// Reads history.csv (throws io::InputError naming the file, and the row of a
// malformed row).
std::vector<HistoryCsvRow> ReadHistoryCsv(const std::string& path);

// The config a run directory holds. Throws io::InputError when `dir` has no
// checkpoint.json or its config.yaml is missing or malformed.
EvolveConfig LoadRunConfig(const std::string& dir);

}  // namespace tetrabot::optimise
