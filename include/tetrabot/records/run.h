// The record of an evolve run's result.json (written by the run loop,
// optimise/run_files.cc), read typed by the optimisers experiment and the
// run report: a malformed file is refused naming the file and the field.
#pragma once

#include <string>

#include "tetrabot/io/record.h"
#include "tetrabot/optimise/algorithm.h"
#include "tetrabot/optimise/config.h"
#include "tetrabot/optimise/evaluator.h"

namespace tetrabot::records {

struct RunResultRecord {
  optimise::StopReason reason = optimise::StopReason::kInterrupted;
  bool finished = false;  // false only when interrupted (the run resumes)
  optimise::Algorithm algorithm = optimise::Algorithm::kGa;
  sim::EngineKind engine = sim::EngineKind::kOde;  // of every episode of the run
  int generations = 0;                // generations (GA) or steps (hill climber)
  optimise::EvaluationCounts counts;  // of the whole run, resumes included
  double best_fitness_cm = 0;         // cm
  double elapsed_s = 0;               // s of wall time, resumes included
};
const io::Table<RunResultRecord>& RunResultFields();

// result.json's format version. 2: the engine; a version-1 file is ODE's (the
// only engine there was).
inline constexpr int kRunResultVersion = 2;

// Reads DIR/result.json; throws io::InputError naming the file and the field.
RunResultRecord ReadRunResult(const std::string& path);

}  // namespace tetrabot::records
