// The optimisation problem (pagmo's "problem"): fitness of a genome = the
// horizontal distance (m) the frame's centre travels in one episode from rest
// (paper II.C). A pure function of (model, genome, episode settings).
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
  // Fitness = distance in one episode of `duration` s of the robot `model`
  // driven by the sine-sum controller of the genome.
  Problem(std::shared_ptr<const model::Model> model, int sines_per_motor, double duration);
  // Any fitness over the genome layout of `sines_per_motor` sines (tests,
  // analyses), with the bounds of `genome`.
  Problem(const model::GenomeSpec& genome, int sines_per_motor, FitnessFn fitness);

  // Thread-safe: the model is shared read-only, every episode has its own
  // state. An episode that blows up is an unhealthy Evaluation (fitness
  // kUnhealthyFitness), not an exception. Throws std::invalid_argument for a
  // genome whose length is not dimension(), and what a given FitnessFn throws.
  Evaluation Evaluate(const Genome& genome) const;

  int sines_per_motor() const { return sines_; }
  // genes of a genome: L = 4 * motors * sines_per_motor (control/genome layout)
  int dimension() const { return control::GenomeLength(sines_); }
  const control::GenomeBounds& bounds() const { return bounds_; }
  control::Controller ControllerOf(const Genome& genome) const;

 private:
  int sines_;
  control::GenomeBounds bounds_;
  FitnessFn fitness_;
};

}  // namespace tetrabot::optimise
