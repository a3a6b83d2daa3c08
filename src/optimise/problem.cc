#include "tetrabot/optimise/problem.h"

#include <stdexcept>

namespace tetrabot::optimise {
namespace {
Evaluation Score(const sim::EpisodeResult& r) {
  if (!r.healthy()) return Evaluation{kUnhealthyFitness, false};
  return Evaluation{r.distance_m, true};
}
}  // namespace

Problem::Problem(std::shared_ptr<const model::Model> model, int sines_per_motor,
                 const sim::EpisodeSettings& settings)
    : sines_(sines_per_motor),
      bounds_(control::Bounds(model->spec.genome, sines_per_motor)),
      engine_(settings.engine) {
  // the start refers to the model: one object owns both, the model first
  struct Settled {
    Settled(std::shared_ptr<const model::Model> m, const sim::EpisodeSettings& s)
        : model(std::move(m)), start(*model, s) {}
    std::shared_ptr<const model::Model> model;
    sim::Start start;
  };
  auto settled = std::make_shared<const Settled>(std::move(model), settings);
  fitness_ = [settled, n = sines_per_motor](const Genome& g) {
    return Score(sim::RunEpisode(settled->start, control::Controller{n, g}));
  };
  batch_size_ = settled->start.lanes();
  if (batch_size_ > 1) {
    batch_ = [settled, n = sines_per_motor](const std::vector<Genome>& genomes) {
      std::vector<control::Controller> controllers;
      controllers.reserve(genomes.size());
      for (const Genome& g : genomes) controllers.push_back(control::Controller{n, g});
      const std::vector<sim::EpisodeResult> r = sim::RunEpisodes(settled->start, controllers);
      std::vector<Evaluation> out;
      out.reserve(r.size());
      for (const sim::EpisodeResult& e : r) out.push_back(Score(e));
      return out;
    };
  }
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

void Problem::CheckLength(const Genome& genome) const {
  if (static_cast<int>(genome.size()) != dimension()) {
    throw std::invalid_argument("Problem::Evaluate: genome of the wrong length");
  }
}

Evaluation Problem::Evaluate(const Genome& genome) const {
  CheckLength(genome);
  return fitness_(genome);
}

std::vector<Evaluation> Problem::EvaluateBatch(const std::vector<Genome>& genomes) const {
  for (const Genome& g : genomes) CheckLength(g);
  if (batch_) return batch_(genomes);
  std::vector<Evaluation> out;
  out.reserve(genomes.size());
  for (const Genome& g : genomes) out.push_back(fitness_(g));
  return out;
}

}  // namespace tetrabot::optimise
