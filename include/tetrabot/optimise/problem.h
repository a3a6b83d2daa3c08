// The optimisation problem (pagmo's "problem"): fitness of a genome = the
// horizontal distance (m) the frame's centre travels in one episode from rest
// (paper II.C). A pure function of (model, genome, episode settings), the
// engine included.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "tetrabot/common/names.h"
#include "tetrabot/control/controller.h"
#include "tetrabot/model/model.h"
#include "tetrabot/robust/conditions.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::optimise {

using Genome = std::vector<double>;

// Fitness given to an unhealthy episode: below any distance.
inline constexpr double kUnhealthyFitness = -1.0;

struct Evaluation {
  double fitness = 0.0;  // m; kUnhealthyFitness when unhealthy
  bool healthy = true;
  // the second objective of a problem that has one (SecondObjective); none
  // otherwise, and when unhealthy (initialised, so that {fitness, healthy}
  // initialises it too)
  std::optional<double> second = std::nullopt;
};

// A second objective, for a Pareto front (pagmo's NSGA-II) against the distance.
enum class SecondObjective {
  kNone,
  kPower,       // the episode's mean electrical power (W; sim/power.h), to be lowered
  kRobustness,  // the aggregate distance over the K conditions (m), to be raised;
                // the fitness is then the nominal episode's distance
};
inline constexpr NameTable<SecondObjective, 3> kSecondObjectiveNames{
    {"none", "power", "robustness"}};

// A fitness function of a genome; must be thread-safe and pure.
using FitnessFn = std::function<Evaluation(const Genome&)>;

class Problem {
 public:
  // Fitness = distance in one episode (`settings`: engine, duration, ...) of
  // the robot `model` driven by the sine-sum controller of the genome. The
  // robot is settled once, here (sim::Start), and every episode starts from a
  // copy of that state. Throws what sim::Start throws (std::invalid_argument,
  // sim::EngineUnavailable).
  // `symmetric`: the top motor idle (control::HoldTopMotorIdle's bounds).
  Problem(std::shared_ptr<const model::Model> model, int sines_per_motor,
          const sim::EpisodeSettings& settings, bool symmetric = false);
  // Any fitness over the genome layout of `sines_per_motor` sines (tests,
  // analyses), with the bounds of `genome`; its engine is `engine`.
  Problem(const model::GenomeSpec& genome, int sines_per_motor, FitnessFn fitness,
          sim::EngineKind engine = sim::EngineKind::kOde);

  // Scores every genome from now on in each of `scenarios` (K of them),
  // its fitness the aggregate of `spec` over the K episodes; an evaluation
  // with an unhealthy episode is unhealthy (kUnhealthyFitness). `drawn` are
  // the conditions the scenarios were made of (robust::Apply), kept so that
  // an MPI worker can make the same; they and `epoch` (the generation) name
  // the set for the cache. Not thread-safe: call it between
  // evaluations (the run loop does, once per generation). A problem made
  // with a FitnessFn cannot take conditions (std::logic_error).
  void SetConditions(std::shared_ptr<const robust::Scenarios> scenarios,
                     const robust::ConditionsSpec& spec, std::vector<robust::Condition> drawn,
                     std::uint64_t epoch);
  // Gives every evaluation from now on a second objective. kPower records
  // each episode at every step and averages its electrical power (under
  // conditions, the mean over the K episodes). kRobustness runs the nominal
  // episode beside the K conditions (conditions() is then K + 1, index 0 the
  // nominal one): fitness its distance, second the conditions' aggregate.
  // Not thread-safe (call it before evaluating); a FitnessFn problem cannot
  // take it (std::logic_error: its function gives `second` itself).
  void SetSecondObjective(SecondObjective s);
  SecondObjective second_objective() const { return second_; }
  // the conditions in use (empty: the nominal episode)
  const std::vector<robust::Condition>& drawn() const { return drawn_; }
  // episodes per evaluation (K; 1 for the nominal episode; K + 1 with the
  // robustness objective, the nominal episode first)
  int conditions() const {
    return (scenarios_ ? scenarios_->size() : 1) + (RunsNominalBeside() ? 1 : 0);
  }
  // the set of conditions in use (0: the nominal episode)
  std::uint64_t condition_id() const { return condition_id_; }
  // Each genome's episode in condition c (0 <= c < conditions()), scored
  // alone, out[i] for genomes[i]; lanes(c) of them run side by side.
  std::vector<Evaluation> EvaluateOn(int c, const std::vector<Genome>& genomes) const;
  int lanes(int c) const;
  // The evaluation of one genome from its K episodes' (per_condition[c]).
  Evaluation Combine(const std::vector<Evaluation>& per_condition) const;

  // Thread-safe: the model is shared read-only, every episode has its own
  // state. An episode that blows up is an unhealthy Evaluation (fitness
  // kUnhealthyFitness), not an exception. Throws std::invalid_argument for a
  // genome whose length is not dimension(), and what a given FitnessFn throws.
  Evaluation Evaluate(const Genome& genome) const;
  // Evaluate of each genome, out[i] for genomes[i], bit for bit: an engine
  // with SIMD lanes (native) runs batch_size() of them side by side.
  // Throws what Evaluate throws, before simulating anything.
  std::vector<Evaluation> EvaluateBatch(const std::vector<Genome>& genomes) const;
  // genomes EvaluateBatch runs side by side (1 unless the engine has lanes):
  // what an evaluator should hand one thread at a time
  int batch_size() const { return lanes(0); }

  int sines_per_motor() const { return sines_; }
  // genes of a genome: L = 4 * motors * sines_per_motor (control/genome layout)
  int dimension() const { return control::GenomeLength(sines_); }
  const control::GenomeBounds& bounds() const { return bounds_; }
  // the engine whose fitness this is (a cache never mixes two)
  sim::EngineKind engine() const { return engine_; }
  control::Controller ControllerOf(const Genome& genome) const;

 private:
  // throws std::invalid_argument unless the genome has dimension() genes
  void CheckLength(const Genome& genome) const;
  // the robustness objective with conditions: the nominal episode is index 0
  bool RunsNominalBeside() const {
    return second_ == SecondObjective::kRobustness && condition_id_ != 0;
  }
  // the scenario set and index that condition c of conditions() is
  std::pair<const robust::Scenarios*, int> ScenarioOf(int c) const;

  int sines_;
  control::GenomeBounds bounds_;
  FitnessFn fitness_;
  sim::EngineKind engine_ = sim::EngineKind::kOde;
  // the worlds of every episode (null for a FitnessFn problem), the rule
  // that combines them and the set's identity
  std::shared_ptr<const robust::Scenarios> scenarios_;
  std::shared_ptr<const robust::Scenarios> nominal_;  // the nominal episode alone
  SecondObjective second_ = SecondObjective::kNone;
  robust::ConditionsSpec aggregate_;
  std::vector<robust::Condition> drawn_;
  std::uint64_t condition_id_ = 0;
};

}  // namespace tetrabot::optimise
