// The genetic algorithm of the paper (section II.C): a population of 100
// ranked by fitness; the best 50 survive and are drawn in random disparate
// pairs, each pair giving two children by two-point crossover and 5 % uniform
// mutation; the children replace the worst 50. Converged when at every gene
// 95 % of the chromosomes share one value.
#include <algorithm>
#include <nlohmann/json.hpp>

#include "state_json.h"
#include "tetrabot/optimise/algorithm.h"

namespace tetrabot::optimise {
namespace {

class GeneticAlgorithm final : public Optimiser {
 public:
  GeneticAlgorithm(const GaConfig& ga, const Problem& problem, std::uint64_t seed)
      : ga_(ga), problem_(problem), rng_(seed) {}

  void Initialise(CachedEvaluator& ev) override {
    const control::GenomeBounds& b = problem_.bounds();
    std::vector<Genome> genomes(ga_.population, Genome(problem_.dimension()));
    for (Genome& g : genomes) {
      for (size_t i = 0; i < g.size(); ++i) g[i] = rng_.Uniform(b.lower[i], b.upper[i]);
    }
    Adopt(genomes, ev.Evaluate(problem_, genomes));
    generation_ = 0;
  }

  void Step(CachedEvaluator& ev) override {
    if (!finished_.empty()) return;
    const int survivors = ga_.survivors;
    std::vector<const Genome*> parents;
    for (int i = 0; i < survivors; ++i) parents.push_back(&pop_[i].genome);
    const auto pairs = PairParents(parents, rng_);
    if (pairs.empty()) {
      finished_ = "no-disparate-parents";  // all survivors identical: nothing can mate
      return;
    }
    // the survivors stay; children fill the places of the worst
    std::vector<Genome> genomes;
    for (int i = 0; i < survivors; ++i) genomes.push_back(pop_[i].genome);
    const int places = ga_.population - survivors;
    std::vector<bool> mated(survivors, false);
    for (const auto& [a, b] : pairs) {
      const auto [cut1, cut2] = DrawCutPoints(problem_.dimension(), rng_);
      auto [c1, c2] = TwoPointCrossover(pop_[a].genome, pop_[b].genome, cut1, cut2);
      Mutate(c1, problem_.bounds(), ga_, rng_, false);
      Mutate(c2, problem_.bounds(), ga_, rng_, false);
      genomes.push_back(std::move(c1));
      genomes.push_back(std::move(c2));
      mated[a] = mated[b] = true;
    }
    // survivors left without a disparate partner give a mutated copy each
    for (int i = 0; i < survivors; ++i) {
      if (mated[i]) continue;
      Genome c = pop_[i].genome;
      Mutate(c, problem_.bounds(), ga_, rng_, true);
      genomes.push_back(std::move(c));
    }
    genomes.resize(survivors + places);
    Adopt(genomes, ev.Evaluate(problem_, genomes));
    ++generation_;
  }

  std::string Finished() const override {
    if (!finished_.empty()) return finished_;
    return Converged() >= 1.0 ? "converged" : "";
  }

  Summary Summarise() const override {
    Summary s = detail::Summarise(pop_);
    s.converged = Converged();
    return s;
  }

  const Individual& Best() const override { return pop_.front(); }
  std::vector<Individual> Population() const override { return pop_; }

  nlohmann::json Save() const override {
    nlohmann::json pop = nlohmann::json::array();
    for (const Individual& x : pop_) pop.push_back(detail::ToJson(x));
    return {{"algorithm", "ga"}, {"generation", generation_}, {"rng", rng_.Save()},
            {"finished", finished_}, {"population", pop}};
  }

  void Load(const nlohmann::json& j) override {
    generation_ = j.at("generation").get<int>();
    rng_.Load(j.at("rng").get<std::string>());
    finished_ = j.at("finished").get<std::string>();
    pop_.clear();
    for (const auto& x : j.at("population")) pop_.push_back(detail::IndividualFromJson(x));
  }

 private:
  // the new population, ranked best first (stable: earlier places win ties)
  void Adopt(std::vector<Genome>& genomes, const std::vector<Evaluation>& evals) {
    pop_.clear();
    for (size_t i = 0; i < genomes.size(); ++i) pop_.push_back({std::move(genomes[i]), evals[i]});
    std::stable_sort(pop_.begin(), pop_.end(), [](const Individual& a, const Individual& b) {
      return a.eval.fitness > b.eval.fitness;
    });
  }

  double Converged() const {
    std::vector<const Genome*> g;
    for (const Individual& x : pop_) g.push_back(&x.genome);
    return ConvergedFraction(g, ga_.convergence_share);
  }

  GaConfig ga_;
  const Problem& problem_;
  Rng rng_;
  std::vector<Individual> pop_;
  std::string finished_;
};

// The hill climber: from a random chromosome, mutate (at least one gene) and
// keep the child when it is at least as fit; a local maximum after `patience`
// tries without improvement.
class HillClimber final : public Optimiser {
 public:
  HillClimber(const GaConfig& ga, const HillClimbConfig& hc, const Problem& problem,
              std::uint64_t seed)
      : ga_(ga), hc_(hc), problem_(problem), rng_(seed) {}

  void Initialise(CachedEvaluator& ev) override {
    const control::GenomeBounds& b = problem_.bounds();
    Genome g(problem_.dimension());
    for (size_t i = 0; i < g.size(); ++i) g[i] = rng_.Uniform(b.lower[i], b.upper[i]);
    const std::vector<Evaluation> e = ev.Evaluate(problem_, {g});
    current_ = {std::move(g), e[0]};
    batch_ = {current_};
    generation_ = 0;
  }

  void Step(CachedEvaluator& ev) override {
    std::vector<Genome> mutants(hc_.batch, current_.genome);
    for (Genome& m : mutants) Mutate(m, problem_.bounds(), ga_, rng_, true);
    const std::vector<Evaluation> evals = ev.Evaluate(problem_, mutants);
    size_t best = 0;
    for (size_t i = 1; i < evals.size(); ++i) {
      if (evals[i].fitness > evals[best].fitness) best = i;
    }
    batch_.clear();
    for (size_t i = 0; i < mutants.size(); ++i) batch_.push_back({mutants[i], evals[i]});
    if (evals[best].fitness > current_.eval.fitness) {
      tries_ = 0;
    } else {
      tries_ += hc_.batch;
    }
    if (evals[best].fitness >= current_.eval.fitness) current_ = batch_[best];
    ++generation_;
  }

  std::string Finished() const override {
    if (hc_.at_local_maximum == "continue") return "";
    return tries_ >= hc_.patience ? "local-maximum" : "";
  }

  // best: the current chromosome; mean, median and worst: of the step's mutants
  Summary Summarise() const override {
    Summary s = detail::Summarise(batch_);
    s.best = current_.eval.healthy ? current_.eval.fitness : kUnhealthyFitness;
    return s;
  }

  const Individual& Best() const override { return current_; }
  std::vector<Individual> Population() const override { return {current_}; }

  nlohmann::json Save() const override {
    nlohmann::json batch = nlohmann::json::array();
    for (const Individual& x : batch_) batch.push_back(detail::ToJson(x));
    return {{"algorithm", "hillclimb"}, {"generation", generation_}, {"rng", rng_.Save()},
            {"tries", tries_}, {"current", detail::ToJson(current_)}, {"batch", batch}};
  }

  void Load(const nlohmann::json& j) override {
    generation_ = j.at("generation").get<int>();
    rng_.Load(j.at("rng").get<std::string>());
    tries_ = j.at("tries").get<int>();
    current_ = detail::IndividualFromJson(j.at("current"));
    batch_.clear();
    for (const auto& x : j.at("batch")) batch_.push_back(detail::IndividualFromJson(x));
  }

 private:
  GaConfig ga_;
  HillClimbConfig hc_;
  const Problem& problem_;
  Rng rng_;
  Individual current_;
  std::vector<Individual> batch_;
  int tries_ = 0;
};

}  // namespace

std::unique_ptr<Optimiser> MakeOptimiser(const EvolveConfig& c, const Problem& problem) {
  const auto seed = static_cast<std::uint64_t>(c.seed);
  if (c.algorithm == "hillclimb") {
    return std::make_unique<HillClimber>(c.ga, c.hillclimb, problem, seed);
  }
  return std::make_unique<GeneticAlgorithm>(c.ga, problem, seed);
}

}  // namespace tetrabot::optimise
