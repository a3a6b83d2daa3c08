// The genetic algorithm of the paper (section II.C): a population of 100
// ranked by fitness; the best 50 survive and are drawn in random disparate
// pairs, each pair giving two children by two-point crossover and 5 % uniform
// mutation; the children replace the worst 50. Converged when at every gene
// 95 % of the chromosomes share one value.
#include <algorithm>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "registry.h"
#include "state_json.h"
#include "tetrabot/io/error.h"
#include "tetrabot/optimise/algorithm.h"

namespace tetrabot::optimise {
namespace {

using io::InputError;
using io::yaml::Range;

// The ga section of config.yaml.
constexpr auto kVisitGa = [](auto& v, auto& c) {
  v.Section("ga", "genetic algorithm, paper II.C");
  v.Field("ga.population", c.ga.population, Range{2, 1e6}, "1", "paper: 100");
  v.Field("ga.survivors", c.ga.survivors, Range{2, 1e6}, "1",
          "paper: the best 50 survive and mate");
  v.Field("ga.mutation_rate", c.ga.mutation_rate, Range{0, 1}, "1", "paper: 5 % per gene");
  EnumChoice(v, "ga.mutation", c.ga.mutation, kMutationNames,
             "uniform: a new value within the bounds (paper: random mutation)");
  v.Field("ga.gaussian_sigma", c.ga.gaussian_sigma, Range{0, 10, true}, "1",
          "step size as a share of the gene's range (gaussian mutation only)");
  v.Field("ga.convergence_share", c.ga.convergence_share, Range{0, 1, true}, "1",
          "paper: converged when 95 % share one value at every gene");
};

// The GA's rules between fields: the survivors mate in pairs and their
// children fill the other places; the cache holds a whole generation, so
// that the survivors are never simulated again.
void ValidateGa(const EvolveConfig& c, const std::string& source) {
  if (c.ga.survivors > c.ga.population) {
    throw InputError(source + ": field 'ga.survivors': " + std::to_string(c.ga.survivors) +
                     " is more than ga.population (" + std::to_string(c.ga.population) + ")");
  }
  if (c.ga.survivors % 2 != 0) {
    throw InputError(source + ": field 'ga.survivors': " + std::to_string(c.ga.survivors) +
                     " is odd; the survivors mate in pairs, allowed an even number >= 2");
  }
  if (c.ga.population - c.ga.survivors > c.ga.survivors) {
    throw InputError(source + ": field 'ga.population': the " + std::to_string(c.ga.survivors / 2) +
                     " pairs of survivors make " + std::to_string(c.ga.survivors) +
                     " children, fewer than the " +
                     std::to_string(c.ga.population - c.ga.survivors) +
                     " places; allowed population <= 2 * survivors");
  }
  if (c.cache_capacity != 0 && c.cache_capacity < c.ga.population) {
    throw InputError(source + ": field 'cache_capacity': must be 0 or >= ga.population (" +
                     std::to_string(c.ga.population) + ")");
  }
}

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
    if (finished_) return;
    const int survivors = ga_.survivors;
    std::vector<const Genome*> parents;
    for (int i = 0; i < survivors; ++i) parents.push_back(&pop_[i].genome);
    const auto pairs = PairParents(parents, rng_);
    if (pairs.empty()) {
      finished_ = StopReason::kNoDisparateParents;  // all survivors identical: nothing can mate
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

  std::optional<StopReason> Finished() const override {
    if (finished_) return finished_;
    if (Converged() >= 1.0) return StopReason::kConverged;
    return std::nullopt;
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
    // "finished": "" while it can go on (as version 1 of the checkpoint wrote it)
    return {{"generation", generation_},
            {"rng", rng_.Save()},
            {"finished", finished_ ? ToString(*finished_) : ""},
            {"population", pop}};
  }

  void Load(const nlohmann::json& j) override {
    generation_ = j.at("generation").get<int>();
    rng_.Load(j.at("rng").get<std::string>());
    const std::string finished = j.at("finished").get<std::string>();
    finished_ = finished.empty() ? std::nullopt : kStopReasonNames.Parse(finished);
    if (!finished.empty() && finished_ != StopReason::kNoDisparateParents) {
      throw std::invalid_argument("GA state: field 'finished': '" + finished + "' is not allowed");
    }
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
  std::optional<StopReason> finished_;  // kNoDisparateParents once nothing could mate
};

}  // namespace

const AlgorithmEntry& GeneticAlgorithmEntry() {
  static const AlgorithmEntry entry{
      Algorithm::kGa, SectionOf<decltype(kVisitGa)>(), ValidateGa,
      [](const EvolveConfig& c, const Problem& problem) -> std::unique_ptr<Optimiser> {
        return std::make_unique<GeneticAlgorithm>(c.ga, problem,
                                                  static_cast<std::uint64_t>(c.seed));
      }};
  return entry;
}

}  // namespace tetrabot::optimise
