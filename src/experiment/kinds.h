// The experiment kinds: each runs one experiment into its directory and
// returns the numbers for result.json. Internal to src/experiment/.
#pragma once
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "tetrabot/common/parallel.h"
#include "tetrabot/control/controller.h"
#include "tetrabot/experiment/experiment.h"
#include "tetrabot/model/model.h"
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

// Each kind's run: the kind's part of result.json (empty with check_only).
records::OptimisersResult RunOptimisers(Context& c);
records::BestGaitResult RunBestGait(Context& c);
records::PrototypeGaitResult RunPrototypeGait(Context& c);
records::SurfacesResult RunSurfaces(Context& c);
records::RobotResult RunRobot(Context& c);
records::EnginesResult RunEngines(Context& c);
records::RobustResult RunRobust(Context& c);

}  // namespace tetrabot::experiment
