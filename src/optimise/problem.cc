#include "tetrabot/optimise/problem.h"

#include <stdexcept>

namespace tetrabot::optimise {

Problem::Problem(std::shared_ptr<const model::Model> model, int sines_per_motor, double duration)
    : sines_(sines_per_motor), bounds_(control::Bounds(model->spec.genome, sines_per_motor)) {
  sim::EpisodeSettings settings;
  settings.duration = duration;
  fitness_ = [model = std::move(model), settings, n = sines_per_motor](const Genome& g) {
    const sim::EpisodeResult r = sim::RunEpisode(*model, control::Controller{n, g}, settings);
    if (!r.healthy()) return Evaluation{kUnhealthyFitness, false};
    return Evaluation{r.distance_m, true};
  };
}

Problem::Problem(const model::GenomeSpec& genome, int sines_per_motor, FitnessFn fitness)
    : sines_(sines_per_motor),
      bounds_(control::Bounds(genome, sines_per_motor)),
      fitness_(std::move(fitness)) {}

control::Controller Problem::ControllerOf(const Genome& genome) const {
  return control::Controller{sines_, genome};
}

Evaluation Problem::Evaluate(const Genome& genome) const {
  if (static_cast<int>(genome.size()) != dimension()) {
    throw std::invalid_argument("Problem::Evaluate: genome of the wrong length");
  }
  return fitness_(genome);
}

}  // namespace tetrabot::optimise
