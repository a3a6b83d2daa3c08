#include "tetrabot/optimise/problem.h"

#include <stdexcept>

#include "tetrabot/sim/power.h"

namespace tetrabot::optimise {
namespace {
Evaluation Score(const sim::EpisodeResult& r) {
  if (!r.healthy()) return Evaluation{kUnhealthyFitness, false};
  return Evaluation{r.distance_m, true};
}
}  // namespace

Problem::Problem(std::shared_ptr<const model::Model> model, int sines_per_motor,
                 const sim::EpisodeSettings& settings, bool symmetric)
    : sines_(sines_per_motor),
      bounds_(control::Bounds(model->spec.genome, sines_per_motor)),
      engine_(settings.engine),
      scenarios_(std::make_shared<const robust::Scenarios>(std::move(model), settings)),
      nominal_(scenarios_) {
  if (symmetric) control::HoldTopMotorIdle(bounds_, sines_per_motor);
}

Problem::Problem(const model::GenomeSpec& genome, int sines_per_motor, FitnessFn fitness,
                 sim::EngineKind engine)
    : sines_(sines_per_motor),
      bounds_(control::Bounds(genome, sines_per_motor)),
      fitness_(std::move(fitness)),
      engine_(engine) {}

void Problem::SetConditions(std::shared_ptr<const robust::Scenarios> scenarios,
                            const robust::ConditionsSpec& spec,
                            std::vector<robust::Condition> drawn, std::uint64_t epoch) {
  if (!scenarios_) throw std::logic_error("Problem::SetConditions: a FitnessFn problem");
  if (!scenarios || scenarios->size() < 1 ||
      scenarios->size() != static_cast<int>(drawn.size())) {
    throw std::invalid_argument("Problem::SetConditions: one scenario per drawn condition");
  }
  scenarios_ = std::move(scenarios);
  aggregate_ = spec;
  // the set's values and its epoch (the generation): a set drawn again in a
  // later generation is another key, so the cache never answers across
  // generations and a checkpoint's entries of the current one restore it
  condition_id_ = (robust::SetId(drawn) ^ (epoch * 0x9e3779b97f4a7c15ull)) | 1;
  drawn_ = std::move(drawn);
}

void Problem::SetSecondObjective(SecondObjective s) {
  if (!scenarios_) throw std::logic_error("Problem::SetSecondObjective: a FitnessFn problem");
  second_ = s;
}

std::pair<const robust::Scenarios*, int> Problem::ScenarioOf(int c) const {
  if (RunsNominalBeside()) {
    return c == 0 ? std::pair{nominal_.get(), 0} : std::pair{scenarios_.get(), c - 1};
  }
  return {scenarios_.get(), c};
}

int Problem::lanes(int c) const {
  if (!scenarios_) return 1;
  const auto [set, i] = ScenarioOf(c);
  // an episode recorded for its power runs alone
  return second_ == SecondObjective::kPower ? 1 : set->lanes(i);
}

control::Controller Problem::ControllerOf(const Genome& genome) const {
  return control::Controller{sines_, genome};
}

void Problem::CheckLength(const Genome& genome) const {
  if (static_cast<int>(genome.size()) != dimension()) {
    throw std::invalid_argument("Problem::Evaluate: genome of the wrong length");
  }
}

std::vector<Evaluation> Problem::EvaluateOn(int c, const std::vector<Genome>& genomes) const {
  for (const Genome& g : genomes) CheckLength(g);
  std::vector<Evaluation> out;
  out.reserve(genomes.size());
  if (!scenarios_) {
    for (const Genome& g : genomes) out.push_back(fitness_(g));
    return out;
  }
  const auto [set, i] = ScenarioOf(c);
  if (second_ == SecondObjective::kPower) {
    // every step recorded (EpisodeSettingsOf's record_stride), its electrical power averaged
    if (set->start(i).settings().record_stride != 1) {
      throw std::logic_error("Problem: the power objective needs record_stride 1");
    }
    std::vector<sim::Sample> trajectory;
    for (const Genome& g : genomes) {
      const sim::EpisodeResult r = sim::RunEpisode(
          set->start(i), robust::Delayed(ControllerOf(g), set->latency(i)), &trajectory);
      Evaluation e = Score(r);
      if (e.healthy) {
        e.second = sim::MeanElectricalPower(set->start(i).model().spec, trajectory, r.steps);
      }
      out.push_back(e);
    }
    return out;
  }
  std::vector<control::Controller> controllers;
  controllers.reserve(genomes.size());
  for (const Genome& g : genomes) controllers.push_back(ControllerOf(g));
  for (const sim::EpisodeResult& r : set->Run(i, controllers)) out.push_back(Score(r));
  return out;
}

Evaluation Problem::Combine(const std::vector<Evaluation>& per_condition) const {
  // a gait that blows the simulation up in any of its conditions never
  // wins: the whole evaluation is unhealthy, below any distance
  for (const Evaluation& e : per_condition) {
    if (!e.healthy) return Evaluation{kUnhealthyFitness, false};
  }
  if (RunsNominalBeside()) {
    // the nominal distance, and the aggregate of the K conditions after it
    std::vector<double> d;
    for (size_t c = 1; c < per_condition.size(); ++c) d.push_back(per_condition[c].fitness);
    Evaluation e = per_condition[0];
    e.second = robust::AggregateOf(aggregate_, std::move(d));
    return e;
  }
  if (per_condition.size() == 1) {
    Evaluation e = per_condition[0];  // the nominal episode, bit for bit
    if (second_ == SecondObjective::kRobustness) e.second = e.fitness;  // no conditions: itself
    return e;
  }
  std::vector<double> d;
  d.reserve(per_condition.size());
  double power = 0;
  for (const Evaluation& e : per_condition) {
    d.push_back(e.fitness);
    power += e.second.value_or(0);
  }
  Evaluation e{robust::AggregateOf(aggregate_, std::move(d)), true};
  if (second_ == SecondObjective::kPower) {
    e.second = power / static_cast<double>(per_condition.size());
  }
  return e;
}

Evaluation Problem::Evaluate(const Genome& genome) const {
  CheckLength(genome);
  std::vector<Evaluation> per;
  per.reserve(static_cast<size_t>(conditions()));
  for (int c = 0; c < conditions(); ++c) per.push_back(EvaluateOn(c, {genome})[0]);
  return Combine(per);
}

std::vector<Evaluation> Problem::EvaluateBatch(const std::vector<Genome>& genomes) const {
  for (const Genome& g : genomes) CheckLength(g);
  const int k = conditions();
  if (k == 1) return EvaluateOn(0, genomes);
  std::vector<std::vector<Evaluation>> per(genomes.size());
  for (int c = 0; c < k; ++c) {
    const std::vector<Evaluation> e = EvaluateOn(c, genomes);
    for (size_t i = 0; i < genomes.size(); ++i) per[i].push_back(e[i]);
  }
  std::vector<Evaluation> out;
  out.reserve(genomes.size());
  for (const auto& p : per) out.push_back(Combine(p));
  return out;
}

}  // namespace tetrabot::optimise
