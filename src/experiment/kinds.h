// The experiment kinds: each runs one experiment into its directory and
// returns the numbers for result.json. Internal to src/experiment/.
#pragma once
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "tetrabot/common/parallel.h"
#include "tetrabot/control/controller.h"
#include "tetrabot/experiment/experiment.h"
#include "tetrabot/model/model.h"
#include "tetrabot/optimise/config.h"
#include "tetrabot/optimise/run.h"
#include "tetrabot/records/run.h"
#include "tetrabot/records/experiments.h"
#include "tetrabot/sim/engine.h"

namespace tetrabot::experiment {

using Json = io::Json;

// Thrown by a kind when the experiment was interrupted (it resumes later).
struct Interrupted {};

// The progress of the experiment in hand: units report their state, and the
// board passes the whole picture to the caller's callback (the CLI prints it).
class ProgressBoard {
 public:
  explicit ProgressBoard(ExperimentProgressFn fn);
  ~ProgressBoard();
  void Begin(const std::string& experiment, int units);
  void Set(const std::string& unit, const std::string& state);
  void Done(const std::string& unit);
  void End();

 private:
  void Report(ExperimentProgress::Event event);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct Context {
  const Experiment& experiment;
  std::string dir;  // DIR/NAME
  std::string out;  // DIR
  int threads = 1;  // >= 1
  const std::atomic<bool>* interrupt = nullptr;
  ProgressBoard& board;
  model::Model model;
  sim::EngineKind engine = sim::EngineKind::kOde;  // of every episode
  // the engine the optimisers' runs are verified in at their end
  std::optional<sim::EngineKind> verify_engine = std::nullopt;
  // read and check the settings only, then return (before anything is run or
  // written): every file is checked before the first experiment starts
  bool check_only = false;
  // the evolution runs' distributed evaluation (ExperimentOptions); null or
  // empty: none
  const RunEvaluationFn* run_evaluation = nullptr;
  bool Interrupted() const { return interrupt != nullptr && interrupt->load(); }
};

// A controller reference resolved to a controller and where it came from.
struct ResolvedController {
  control::Controller controller;
  std::string label;   // as written in the experiment file
  std::string source;  // built-in name, file, or run directory
  records::ControllerUsed ToRecord() const;
};
ResolvedController ResolveRef(const Context& c, const ControllerRef& ref);

// The number settings.KEY in [lo, hi] s, as an episode's duration: it must
// also take 1 to model::kMaxEpisodeSteps steps of the robot's time step.
double EpisodeDuration(const Context& c, const std::string& key, double lo, double hi);

// ---- evolution runs (the kinds optimisers, optimisers-library, robust)

// One evolution run of an experiment, an ordinary evolve run directory in
// DIR/runs/ID.
struct Evolution {
  std::string id;
  // its config, asked for when it starts (a hill climber's budget may be the
  // simulations of the run before it in its chain)
  std::function<optimise::EvolveConfig()> config;
};
std::string RunDir(const Context& c, const std::string& id);
// Its result.json says it finished.
bool RunFinished(const Context& c, const std::string& id);
// Runs every evolution of `chains` that has not finished, from the start or
// from its checkpoint, each chain's runs in order: `c.threads` chains side by
// side with one thread each (independent runs scale better than one run's
// batches; the caller puts the longest first), or, with c.run_evaluation
// (MPI), one run at a time, its evaluations distributed. Each run's final
// best and population are verified in `verify` if given. The board shows
// each run's simulations (or generations) and best, and counts it done. A
// chain that failed stops the others at their next run, and its error is
// rethrown; throws Interrupted when interrupted (after the runs in hand).
void RunEvolutions(Context& c, const model::RobotSpec& robot,
                   const std::vector<std::vector<Evolution>>& chains,
                   std::optional<sim::EngineKind> verify);

// The fields an evolution run's record (records::OptimiserRun, LibraryRun)
// takes from its run directory: which run, its result.json's counts and
// best, its best.json and its history's best against simulations where it
// changes (and the last point).
template <class Run>
void FillRunRecord(Run& run, const std::string& id, optimise::Algorithm algorithm, int sines,
                   long long seed, const records::RunResultRecord& r,
                   const std::vector<optimise::HistoryCsvRow>& h) {
  run.id = id;
  run.algorithm = algorithm;
  run.sines = sines;
  run.seed = seed;
  run.reason = r.reason;
  run.generations = r.generations;
  run.evaluations = r.counts.evaluations;
  run.simulations = r.counts.simulations;
  run.unhealthy = r.counts.unhealthy;
  run.best_cm = r.best_fitness_cm;
  run.best = "runs/" + id + "/best.json";
  run.verify = r.verify;
  double last = -1e300;
  for (size_t i = 0; i < h.size(); ++i) {
    if (h[i].best_cm != last || i + 1 == h.size()) {
      run.curve.simulations.push_back(h[i].counts.simulations);
      run.curve.best_cm.push_back(h[i].best_cm);
      last = h[i].best_cm;
    }
  }
}

// Each kind's run: the kind's part of result.json (empty with check_only).
records::OptimisersResult RunOptimisers(Context& c);
records::BestGaitResult RunBestGait(Context& c);
records::PrototypeGaitResult RunPrototypeGait(Context& c);
records::SurfacesResult RunSurfaces(Context& c);
records::RobotResult RunRobot(Context& c);
records::EnginesResult RunEngines(Context& c);
records::RobustResult RunRobust(Context& c);
records::OptimisersLibraryResult RunOptimisersLibrary(Context& c);
records::SteeringResult RunSteering(Context& c);

}  // namespace tetrabot::experiment
