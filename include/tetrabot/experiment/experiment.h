// Experiments (`tetrabot experiment`): the paper's experiments as YAML files
// in experiments/, run end to end into an output directory that `tetrabot
// report` turns into a report.
//
// File format (strict: unknown keys, wrong types and values out of range are
// errors naming the file and the key):
//
//   format: tetrabot-experiment
//   version: 1
//   name: optimisers              # [a-z0-9-]+, the subdirectory of --out it writes
//   kind: optimisers              # optimisers | best-gait | prototype-gait | surfaces | robot
//                                 # | engines | robust | optimisers-library | steering
//   title: "..."                  # for the report
//   description: "..."            # optional
//   robot: default                # a built-in robot or a spec file (relative to this file)
//   settings: {...}               # the kind's settings at the paper's scale
//   conditions: {...}             # randomised conditions (robust/conditions.h; kinds robust
//                                 # and steering)
//   scales:                       # named overrides of settings; quick and paper required
//     paper: {}
//     quick: {population: 30}
//
// Controllers in settings are a built-in name, a controller file (relative to
// the experiment file), or the fittest of an earlier experiment's runs:
// {best_of: optimisers} or {best_of: optimisers, sines: 2}.
//
// Output, for each experiment, DIR/NAME/:
//   experiment.yaml   the file as given (byte for byte)
//   provenance.json   command, scale, tetrabot version and source commit, and
//                     each resume's command, commit and time; an operator may
//                     add "notes" (strings), which the report prints
//   runs/...          the evolution runs (optimisers, optimisers-library, robust), resumable
//   result.json       the experiment's numbers (deterministic: the same files,
//                     scale and seed give the same bytes, whatever --threads
//                     or interruptions)
//   timing.json       wall time (not deterministic): each session (first run,
//                     resumes) with its threads, wall_s and end (finished,
//                     interrupted, failed; "killed" when a session never closed
//                     and its time is lost), the total wall_s and whether it is
//                     complete
//   (figures are drawn by tetrabot report, into DIR/figures/)
#pragma once
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "tetrabot/common/names.h"
#include "tetrabot/optimise/config.h"
#include "tetrabot/robust/conditions.h"
#include "tetrabot/sim/engine.h"

namespace tetrabot::optimise {
class Evaluator;
struct RunOptions;
}  // namespace tetrabot::optimise

namespace tetrabot::experiment {

inline constexpr const char* kExperimentFormat = "tetrabot-experiment";
inline constexpr int kExperimentFormatVersion = 1;

// What an experiment does: each kind is one file of src/experiment/.
enum class Kind {
  kOptimisers,
  kBestGait,
  kPrototypeGait,
  kSurfaces,
  kRobot,
  kEngines,
  kRobust,
  kOptimisersLibrary,  // issue 16: pagmo2's optimisers against the GA at equal simulations
  kSteering,           // waypoints by gait switches, nominal and on held-out conditions
};
// Each kind's name in experiment and result files, in the enum's order.
inline constexpr NameTable<Kind, 9> kKindNames{{"optimisers", "best-gait", "prototype-gait",
                                                "surfaces", "robot", "engines", "robust",
                                                "optimisers-library", "steering"}};
inline const char* ToString(Kind k) { return kKindNames(k); }

// A controller an experiment uses.
struct ControllerRef {
  std::string name;     // a built-in or a resolved file path; empty when best_of is set
  std::string best_of;  // the experiment whose fittest run's controller is meant
  int sines = 0;        // with best_of: only runs of this many sines (0: any)
  std::string Label() const;
};

// One settings value: a number, a list of numbers, a string, controllers
// (a key with "controller" in its name), or names (a key `algorithms`).
struct Value {
  std::string key_path;  // where it came from, e.g. "scales.quick.population"
  std::vector<double> numbers;
  bool is_list = false;
  std::string text;
  std::vector<ControllerRef> controllers;
  std::vector<std::string> names;
  std::vector<std::string> name_wheres;  // each name's place, "FILE:LINE: KEY[i]", for messages
};

struct Experiment {
  std::string file;  // as given
  std::string text;  // the file's bytes
  std::string name;
  Kind kind = Kind::kOptimisers;
  std::string title;
  std::string description;
  std::string robot;                      // a built-in name or a resolved path
  std::string scale;                      // the chosen scale
  std::vector<std::string> scales;        // every scale the file defines
  std::map<std::string, Value> settings;  // resolved: settings with the scale's overrides
  std::vector<std::string> depends;       // experiments its controllers come from
  // the file's `conditions` section (randomised conditions), when it has one
  std::optional<robust::ConditionsSpec> conditions;

  // typed access for the kinds; each throws io::InputError naming the file and key
  double Number(const std::string& key, double lo, double hi) const;
  int Integer(const std::string& key, int lo, int hi) const;
  std::vector<double> Numbers(const std::string& key, double lo, double hi) const;
  std::vector<int> Integers(const std::string& key, int lo, int hi) const;
  // optimisers by name (optimise::kAlgorithmNames), each at most once
  std::vector<optimise::Algorithm> Algorithms(const std::string& key) const;
  ControllerRef Controller(const std::string& key) const;
  std::vector<ControllerRef> Controllers(const std::string& key) const;
  // throws io::InputError naming a setting no accessor asked for (a typo, or
  // a key of another kind)
  void CheckAllUsed() const;

 private:
  mutable std::set<std::string> used_;
  friend const Value& Get(const Experiment& e, const std::string& key);
};

// Reads and validates an experiment file for `scale` (throws io::InputError).
Experiment LoadExperiment(const std::string& path, const std::string& scale);
Experiment ParseExperiment(const std::string& text, const std::string& path,
                           const std::string& scale);

// What the experiments are doing, for a progress display: one experiment at
// a time, made of units (episodes, runs, analyses), some of them running.
struct ExperimentProgress {
  enum class Event {
    kBegin,   // an experiment begins (`total` units)
    kUpdate,  // a unit's state changed
    kDone,    // a unit is done
    kEnd,     // the experiment ended (finished, interrupted or failed)
  };
  Event event = Event::kUpdate;
  std::string experiment;
  int total = 0;                                             // units of the experiment
  int done = 0;                                              // of them done
  std::vector<std::pair<std::string, std::string>> running;  // unit, its state in words
  double elapsed_s = 0;                                      // s since the experiment began
};
// Called from the experiments' threads, one call at a time (never two at
// once); it must not throw.
using ExperimentProgressFn = std::function<void(const ExperimentProgress&)>;

// Distributed evaluation of one evolution run (`tetrabot experiment --mpi`):
// it sets the run's RunOptions::evaluator and on_start, and what it returns
// keeps that evaluator until the run ends.
using RunEvaluationFn =
    std::function<std::shared_ptr<optimise::Evaluator>(optimise::RunOptions&)>;

struct ExperimentOptions {
  std::string scale = "quick";
  sim::EngineKind engine = sim::EngineKind::kOde;  // of every episode; a resume must give the same
  // optimisers experiments only: each run's final best and population are
  // re-evaluated in this engine too (optimise::RunOptions::verify_engine),
  // recorded in provenance.json; a resume must give the same. Other kinds
  // evolve nothing and ignore it.
  std::optional<sim::EngineKind> verify_engine;
  int threads = 0;                // 0: every core. The results do not depend on it.
  bool resume = false;            // continue what DIR holds (else each DIR/NAME must be new)
  ExperimentProgressFn progress;  // none: no progress reported
  std::string command;            // the command line, for provenance
  const std::atomic<bool>* interrupt = nullptr;
  // the evolution runs of the kinds that evolve (optimisers,
  // optimisers-library, robust) evaluated by what this sets up for each
  // (MPI), one run at a time; none: `threads` runs side by side, one thread
  // each. The results are the same bytes either way.
  RunEvaluationFn run_evaluation;
};

struct ExperimentsResult {
  bool interrupted = false;
  std::vector<std::string> done;  // experiment names completed
};

// Runs the experiments in `files` (ordered so that each runs after those its
// controllers come from) into `out`. Every file is checked before anything
// is written: io::InputError (one line naming the file, the key and the
// allowed range) for a bad file, two files of one name, a dependency not run,
// a non-empty DIR/NAME without `resume`, or a resume with another file,
// scale, engine or (optimisers) verify engine; nothing is then written. An
// interrupt (options.interrupt set) stops after the unit in hand and returns
// with `interrupted`, the directory resumable. An experiment already finished
// in `out` is not run again.
ExperimentsResult RunExperiments(const std::vector<std::string>& files, const std::string& out,
                                 const ExperimentOptions& options);

// The fittest controller of a completed experiment's runs, as JSON text
// (throws io::InputError when `dir` has no such run).
struct FoundController {
  std::string json;    // controller file text
  std::string source;  // e.g. "optimisers/runs/ga-n2-s3/best.json"
  double fitness_cm = 0;
  int sines = 0;
};
FoundController BestOf(const std::string& out, const ControllerRef& ref,
                       const std::string& needed_by);

}  // namespace tetrabot::experiment
