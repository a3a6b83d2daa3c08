// The record of an evolve run's result.json (written by the run loop,
// optimise/run_files.cc), read typed by the optimisers experiment and the
// run report: a malformed file is refused naming the file and the field.
// With a verify engine also its "verify" block and the run's verify.json.
#pragma once

#include <optional>
#include <string>

#include "tetrabot/io/record.h"
#include "tetrabot/optimise/algorithm.h"
#include "tetrabot/optimise/config.h"
#include "tetrabot/optimise/evaluator.h"
#include "tetrabot/optimise/run.h"
#include "tetrabot/robust/robustness.h"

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
  // written only for a run given a verify engine (a file without it is read
  // as a run without one): the verify engine, the best in both engines and
  // the final population's summary (its members are in verify.json)
  std::optional<optimise::Verification> verify;
  // written only for a run scored over randomised conditions (a file without
  // it is read as a run without them): the final best over the held-out set
  // (records::HeldOutFields)
  std::optional<robust::HeldOutFigures> held_out;
};
const io::Table<RunResultRecord>& RunResultFields();

// result.json's format version. 2: the engine; a version-1 file is ODE's (the
// only engine there was). The optional "verify" block is no new version: a
// file without it reads as before, and every file this program wrote without
// a verify engine is byte for byte what it wrote before verify existed.
inline constexpr int kRunResultVersion = 2;

// Reads DIR/result.json; throws io::InputError naming the file and the field.
RunResultRecord ReadRunResult(const std::string& path);
// ReadRunResult of a result.json's text; `file` names it in messages.
RunResultRecord ParseRunResult(const std::string& text, const std::string& file);

// verify.json: both engines' fitness of every member of the final
// population (fitness in cm in the file, m in the struct).
const io::Table<optimise::FitnessPair>& FitnessPairFields();
// result.json's verify block (also each run's in the optimisers experiment's
// result.json): the verify engine, the best's pair, the population summary.
const io::Table<optimise::Verification>& VerificationFields();
inline constexpr const char* kVerifyFormat = "tetrabot-verify";
inline constexpr int kVerifyVersion = 1;
std::string VerifyJson(const optimise::Verification& v);
// Reads DIR/verify.json (the run engine, the verify engine and the members;
// the summary is result.json's). Throws io::InputError naming the file and
// the field.
optimise::Verification ReadVerify(const std::string& path);
// ReadVerify of a verify.json's text; `file` names it in messages.
optimise::Verification ParseVerify(const std::string& text, const std::string& file);

// front.json: an NSGA-II run's Pareto front (optimise::Optimiser::Front),
// rewritten after every generation, fastest first.
struct FrontMember {
  double distance_cm = 0;               // cm, the fitness (nominal with robustness)
  std::optional<double> power_w{};        // W, mean electrical power (the power front)
  std::optional<double> robustness_cm{};  // cm, the conditions' aggregate (the robustness front)
  std::vector<double> genome{};           // its genes (control/controller.h's layout)
};
struct FrontRecord {
  optimise::SecondObjective objective = optimise::SecondObjective::kPower;
  int generation = 0;
  int sines_per_motor = 0;
  double duration_s = 0;  // s, each episode
  std::vector<FrontMember> members{};
};
const io::Table<FrontMember>& FrontMemberFields();
const io::Table<FrontRecord>& FrontFields();
inline constexpr const char* kFrontFormat = "tetrabot-front";
inline constexpr int kFrontVersion = 1;
std::string FrontJson(const FrontRecord& r);
// Reads DIR/front.json; throws io::InputError naming the file and the field.
FrontRecord ReadFront(const std::string& path);
FrontRecord ParseFront(const std::string& text, const std::string& file);

}  // namespace tetrabot::records
