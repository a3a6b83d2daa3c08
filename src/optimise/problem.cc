#include "tetrabot/optimise/problem.h"

#include <stdexcept>

namespace tetrabot::optimise {

Problem::Problem(std::shared_ptr<const model::Model> model, int sines_per_motor,
                 const sim::EpisodeSettings& settings)
    : sines_(sines_per_motor),
      bounds_(control::Bounds(model->spec.genome, sines_per_motor)),
      engine_(settings.engine) {
  // the start keeps a reference to the model, which the function keeps alive
  auto start = std::make_shared<const sim::Start>(*model, settings);
  fitness_ = [model = std::move(model), start = std::move(start),
              n = sines_per_motor](const Genome& g) {
    const sim::EpisodeResult r = sim::RunEpisode(*start, control::Controller{n, g});
    if (!r.healthy()) return Evaluation{kUnhealthyFitness, false};
    return Evaluation{r.distance_m, true};
  };
}

Problem::Problem(const model::GenomeSpec& genome, int sines_per_motor, FitnessFn fitness,
                 sim::EngineKind engine)
    : sines_(sines_per_motor),
      bounds_(control::Bounds(genome, sines_per_motor)),
      fitness_(std::move(fitness)),
      engine_(engine) {}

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
