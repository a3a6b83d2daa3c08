// The files of a run directory (listed in tetrabot/optimise/run.h): their
// writers and readers, apart from the run loop that decides when to write
// them. Each writer returns the file's exact bytes. Internal to src/optimise/.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tetrabot/optimise/algorithm.h"
#include "tetrabot/optimise/run.h"

namespace tetrabot::optimise {

// One row of history.csv: deterministic numbers only (fitness in m here,
// written in cm).
struct HistoryRow {
  int generation = 0;
  EvaluationCounts counts;  // of the whole run up to this generation
  Summary summary;
};

// One row of timing.csv: wall-clock numbers, which differ between runs.
struct TimingRow {
  int generation = 0;
  double elapsed_s = 0;          // s of wall time of the run, resumes included
  double simulations_per_s = 0;  // over this process's part of the run
  int workers = 1;
};

// Everything of a run that checkpoint.json holds.
struct Checkpoint {
  sim::EngineKind engine = sim::EngineKind::kOde;  // of every fitness in it
  // Optimiser::Save() plus "algorithm": the algorithm's name
  nlohmann::json algorithm_state;
  EvaluationCounts counts;
  std::vector<std::pair<Genome, Evaluation>> cache;  // least recently used first
  std::vector<HistoryRow> history;
  std::vector<TimingRow> timing;
  double elapsed_s = 0;                // s of wall time of the run so far
  std::optional<StopReason> finished;  // why it stopped (not when interrupted)
  // the engine the final best and population are re-evaluated in; written
  // only when there is one (so a run without one writes what it always did)
  std::optional<sim::EngineKind> verify_engine;
};

std::string HistoryCsv(const std::vector<HistoryRow>& rows);
std::string TimingCsv(const std::vector<TimingRow>& rows);
// best.json: the controller of `best` (loadable by `tetrabot simulate`), its
// fitness in cm and the episode it was measured in (duration in s, engine,
// and the firmware link when it is not the perfect one).
std::string BestJson(const Problem& problem, const Individual& best, int generation,
                     double duration, const FirmwareConfig& firmware);
// population.json: the final population.
// front.json of an NSGA-II run's front (records::FrontRecord).
std::string FrontJson(const std::vector<Individual>& front, SecondObjective objective,
                      int generation, int sines_per_motor, double duration);
std::string PopulationJson(const std::vector<Individual>& population, int sines_per_motor,
                           int generation);
// result.json: why and where the run stopped (and, with r.verify, the
// verification's summary).
std::string ResultJson(const RunResult& r, Algorithm algorithm, sim::EngineKind engine);
std::string CheckpointJson(const Checkpoint& c);
// Reads the checkpoint at `path`; throws io::InputError naming the file for
// an unreadable or malformed file, or a format or version it does not know.
Checkpoint ReadCheckpoint(const std::string& path);
// ReadCheckpoint of a checkpoint's text; `source` names it in messages.
Checkpoint ParseCheckpoint(const std::string& text, const std::string& source);

}  // namespace tetrabot::optimise
