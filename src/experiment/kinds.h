// The experiment kinds: each runs one experiment into its directory and
// returns the numbers for result.json. Internal to src/experiment/.
#pragma once
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

#include "tetrabot/control/controller.h"
#include "tetrabot/experiment/experiment.h"
#include "tetrabot/model/model.h"

namespace tetrabot::experiment {

using Json = nlohmann::ordered_json;

// Thrown by a kind when the experiment was interrupted (it resumes later).
struct Interrupted {};

// The one progress display of `tetrabot experiment`: units report their
// state; a line on stderr shows them all, rewritten in place on a terminal
// and every 30 s otherwise.
class ProgressBoard {
 public:
  explicit ProgressBoard(bool enabled);
  ~ProgressBoard();
  void Begin(const std::string& experiment, int units);
  void Set(const std::string& unit, const std::string& state);
  void Done(const std::string& unit);
  void End();

 private:
  void Print(bool force);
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
  Json ToJson() const;
};
ResolvedController ResolveRef(const Context& c, const ControllerRef& ref);

Json RunOptimisers(Context& c);
Json RunBestGait(Context& c);
Json RunPrototypeGait(Context& c);
Json RunSurfaces(Context& c);
Json RunRobot(Context& c);

// Runs tasks 0..n-1 on `threads` threads (deterministic results are the
// caller's: each task writes its own slot).
void ParallelFor(int n, int threads, const std::function<void(int)>& task);

}  // namespace tetrabot::experiment
