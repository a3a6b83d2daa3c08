// The optimisation problem (pagmo's "problem"): fitness of a genome = the
// horizontal distance (m) the frame's centre travels in one episode from rest
// (paper II.C). A pure function of (model, genome, episode settings), the
// engine included.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "tetrabot/control/controller.h"
#include "tetrabot/model/model.h"
#include "tetrabot/sim/episode.h"

namespace tetrabot::optimise {

using Genome = std::vector<double>;

// Fitness given to an unhealthy episode: below any distance.
inline constexpr double kUnhealthyFitness = -1.0;

struct Evaluation {
  double fitness = 0.0;  // m; kUnhealthyFitness when unhealthy
  bool healthy = true;
};

// A fitness function of a genome; must be thread-safe and pure.
using FitnessFn = std::function<Evaluation(const Genome&)>;

class Problem {
 public:
  // Fitness = distance in one episode (`settings`: engine, duration, ...) of
  // the robot `model` driven by the sine-sum controller of the genome. The
  // robot is settled once, here (sim::Start), and every episode starts from a
  // copy of that state. Throws what sim::Start throws (std::invalid_argument,
  // sim::EngineUnavailable).
  Problem(std::shared_ptr<const model::Model> model, int sines_per_motor,
          const sim::EpisodeSettings& settings);
  // Any fitness over the genome layout of `sines_per_motor` sines (tests,
  // analyses), with the bounds of `genome`; its engine is `engine`.
  Problem(const model::GenomeSpec& genome, int sines_per_motor, FitnessFn fitness,
          sim::EngineKind engine = sim::EngineKind::kOde);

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
  int batch_size() const { return batch_size_; }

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

  int sines_;
  control::GenomeBounds bounds_;
  FitnessFn fitness_;
  // the episodes of a batch, when the engine has lanes (else Evaluate each)
  std::function<std::vector<Evaluation>(const std::vector<Genome>&)> batch_;
  int batch_size_ = 1;
  sim::EngineKind engine_ = sim::EngineKind::kOde;
};

}  // namespace tetrabot::optimise
