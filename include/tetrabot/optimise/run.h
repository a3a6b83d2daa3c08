// The run loop of `tetrabot evolve`: an optimiser, a cached parallel
// evaluator, and a run directory written atomically after every generation
// so that a run killed at any moment resumes to exactly the same result.
//
// Run directory:
//   config.yaml      the resolved evolution config (all fields)
//   robot.yaml       the resolved robot spec (all fields)
//   history.csv      one row per generation; deterministic: the same seed gives
//                    the same bytes, whatever the thread count or resumes
//   timing.csv       wall time and simulations per second per generation
//   best.json        the best controller so far (loadable by `tetrabot simulate`)
//   checkpoint.json  everything needed to continue
//   population.json  the final population (at the end)
//   result.json      why and where the run stopped
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tetrabot/model/spec.h"
#include "tetrabot/optimise/algorithm.h"
#include "tetrabot/optimise/config.h"

namespace tetrabot::optimise {

struct Progress {
  int generation = 0;
  int max_generations = 0;  // 0: no cap
  Summary summary;          // of this generation (m)
  EvaluationCounts counts;
  double simulations_per_s = 0;  // over this process's part of the run
  double elapsed_s = 0;          // wall time of the whole run, resumes included
  double eta_s = -1;             // time left at the current rate; < 0 unknown
  int workers = 1;
};
using ProgressFn = std::function<void(const Progress&)>;

struct RunResult {
  std::string reason;  // converged, no-disparate-parents, local-maximum,
                       // generation-cap, eval-budget, time-budget, interrupted
  int generations = 0;
  EvaluationCounts counts;
  Individual best;
  double elapsed_s = 0;
};

struct RunOptions {
  int threads = 0;                               // 0: every core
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
};

// Throws io::InputError unless `dir` is absent or an empty directory.
void CheckNewRunDirectory(const std::string& dir);

// A new run in `dir` (created; must be absent or empty).
RunResult StartRun(const model::RobotSpec& robot, const EvolveConfig& config,
                   const std::string& dir, const RunOptions& options);

// Continues the run in `dir` from its checkpoint; `stop`, when given,
// replaces the stop caps (and is written to its config.yaml).
RunResult ResumeRun(const std::string& dir, const std::optional<StopConfig>& stop,
                    const RunOptions& options);

// A row of a run's history.csv as written (fitness in cm).
struct HistoryCsvRow {
  int generation = 0;
  EvaluationCounts counts;
  double best_cm = 0, mean_cm = 0, median_cm = 0, worst_cm = 0;
  double converged = 0;
};
// Reads history.csv (throws io::InputError naming the file and the row).
std::vector<HistoryCsvRow> ReadHistoryCsv(const std::string& path);

// The config and robot a run directory holds (throws io::InputError).
EvolveConfig LoadRunConfig(const std::string& dir);

}  // namespace tetrabot::optimise
