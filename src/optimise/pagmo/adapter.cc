#include "adapter.h"

#include <boost/archive/binary_iarchive.hpp>
#include <boost/archive/binary_oarchive.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/s11n.hpp>
#include <pagmo/utils/multi_objective.hpp>

#include <algorithm>
#include <bit>
#include <cstring>
#include <cmath>
#include <unordered_set>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "../state_json.h"
#include "tetrabot/control/controller.h"
#include "tetrabot/io/hash.h"

namespace tetrabot::optimise::pagmo_adapter {

// the power objective of an unhealthy episode: worse than any gait's (W)
constexpr double kUnhealthyPower = 1e9;

// What a pagmo problem object reaches through its pointer: set by the
// optimiser before each call into pagmo, never serialised.
struct Context {
  const Problem* problem = nullptr;
  CachedEvaluator* ev = nullptr;
  std::vector<Individual> evaluated;  // every genome simulated for pagmo in this step, in order
  // replayed algorithms: every fitness pagmo was given, in order (the run's
  // state), and how many of them this call of evolve has been given so far:
  // requests before the log's end are answered from it, the rest simulated
  // and appended (nullptr: every request simulated)
  std::vector<double>* log = nullptr;
  size_t cursor = 0;
  // replayed: a hash of every decision vector pagmo asked for, in order, so
  // that a log is never answered to other genomes (another pagmo build)
  io::Fnv1a64* asked = nullptr;
};

// A replay whose log ran out: the checkpoint holds fewer generations than it says.
struct LogRanOut : std::runtime_error {
  LogRanOut() : std::runtime_error("the replayed log ran out") {}
};

// The user-defined problem pagmo sees (pagmo's "UDP"): minimise minus the
// distance.
class DistanceProblem {
 public:
  DistanceProblem() = default;
  DistanceProblem(Context* ctx, const control::GenomeBounds& b, SecondObjective second)
      : ctx_(ctx), lower_(b.lower), upper_(b.upper), second_(static_cast<int>(second)) {}

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    return ObjectivesOf(Score({x})[0], Second());
  }
  pagmo::vector_double::size_type get_nobj() const { return Second() == SecondObjective::kNone ? 1 : 2; }
  // pagmo's batch: x of every individual one after another
  pagmo::vector_double batch_fitness(const pagmo::vector_double& xs) const {
    const size_t n = lower_.size();
    std::vector<std::vector<double>> each(xs.size() / n);
    for (size_t i = 0; i < each.size(); ++i) {
      each[i].assign(xs.begin() + static_cast<std::ptrdiff_t>(i * n),
                     xs.begin() + static_cast<std::ptrdiff_t>((i + 1) * n));
    }
    pagmo::vector_double f;
    for (const Evaluation& e : Score(each)) {
      const std::vector<double> o = ObjectivesOf(e, Second());
      f.insert(f.end(), o.begin(), o.end());
    }
    return f;
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {lower_, upper_};
  }
  std::string get_name() const { return "tetrabot distance"; }
  void Attach(Context* ctx) { ctx_ = ctx; }

  template <class Archive>
  void serialize(Archive& ar, unsigned) {
    ar & lower_;
    ar & upper_;
    ar & second_;
  }

 private:
  SecondObjective Second() const { return static_cast<SecondObjective>(second_); }

  // the evaluations of the repaired genomes (from the log while it lasts:
  // single-objective only), recorded in the context
  std::vector<Evaluation> Score(const std::vector<std::vector<double>>& xs) const {
    if (ctx_ == nullptr) throw std::logic_error("pagmo adapter: a problem with no context");
    std::vector<Evaluation> out;
    out.reserve(xs.size());
    if (ctx_->asked != nullptr) {
      for (const auto& x : xs) {
        for (double v : x) ctx_->asked->Add64(std::bit_cast<std::uint64_t>(v));
      }
    }
    if (ctx_->log != nullptr && ctx_->cursor < ctx_->log->size()) {
      if (ctx_->cursor + xs.size() > ctx_->log->size()) {
        throw std::logic_error("pagmo adapter: a batch straddles the end of the replayed log");
      }
      for (size_t i = 0; i < xs.size(); ++i) {
        const double f = (*ctx_->log)[ctx_->cursor++];
        out.push_back({f, f != kUnhealthyFitness});
      }
      return out;
    }
    if (ctx_->ev == nullptr) {
      if (ctx_->log != nullptr) throw LogRanOut();
      throw std::logic_error("pagmo adapter: a fitness asked for outside a step");
    }
    control::GenomeBounds b{lower_, upper_};
    std::vector<Genome> genomes;
    genomes.reserve(xs.size());
    for (const auto& x : xs) genomes.push_back(Repair(x, b));
    out = ctx_->ev->Evaluate(*ctx_->problem, genomes);
    for (size_t i = 0; i < out.size(); ++i) {
      ctx_->evaluated.push_back({genomes[i], out[i]});
      if (ctx_->log != nullptr) {
        ctx_->log->push_back(out[i].fitness);
        ++ctx_->cursor;
      }
    }
    return out;
  }

  Context* ctx_ = nullptr;
  pagmo::vector_double lower_, upper_;
  int second_ = 0;  // a SecondObjective
};

// The same, stochastic to pagmo (set_seed), for a run under randomised
// conditions, whose fitness of a genome changes from one generation to the
// next: pagmo's PSO then scores its particles' memory again in each
// generation's conditions. The seed pagmo sets is kept (and saved), never
// used: the run loop sets each generation's conditions. (pagmo's DE and
// SADE refuse stochastic problems: the adapter scores their population
// again itself, Setup::rescore_population.)
class NoisyDistanceProblem : public DistanceProblem {
 public:
  using DistanceProblem::DistanceProblem;
  void set_seed(unsigned seed) { seed_ = seed; }
  unsigned get_seed() const { return seed_; }

  template <class Archive>
  void serialize(Archive& ar, unsigned version) {
    DistanceProblem::serialize(ar, version);
    ar & seed_;
  }

 private:
  unsigned seed_ = 0;
};

// the problem inside `p` (either kind); nullptr if it is neither
DistanceProblem* Udp(pagmo::problem& p) {
  if (auto* d = p.extract<DistanceProblem>()) return d;
  return p.extract<NoisyDistanceProblem>();
}

}  // namespace tetrabot::optimise::pagmo_adapter

PAGMO_S11N_PROBLEM_EXPORT(tetrabot::optimise::pagmo_adapter::DistanceProblem)
PAGMO_S11N_PROBLEM_EXPORT(tetrabot::optimise::pagmo_adapter::NoisyDistanceProblem)

namespace tetrabot::optimise::pagmo_adapter {
namespace {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::string ToHex(const std::string& bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * bytes.size());
  for (unsigned char c : bytes) {
    out += kDigits[c >> 4];
    out += kDigits[c & 15];
  }
  return out;
}

std::string FromHex(const std::string& hex) {
  auto digit = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    throw std::invalid_argument("field 'algorithm_state.pagmo': not hexadecimal");
  };
  if (hex.size() % 2 != 0) throw std::invalid_argument("field 'algorithm_state.pagmo': odd length");
  std::string out(hex.size() / 2, '\0');
  for (size_t i = 0; i < out.size(); ++i) {
    out[i] = static_cast<char>(digit(hex[2 * i]) * 16 + digit(hex[2 * i + 1]));
  }
  return out;
}

class PagmoOptimiser final : public Optimiser {
 public:
  PagmoOptimiser(Setup setup, const Problem& problem, std::uint64_t seed)
      : setup_(std::move(setup)),
        problem_(problem),
        seed_(seed),
        rng_(seed),
        pop_(EmptyPopulation()) {}

  void Initialise(CachedEvaluator& ev) override {
    Attach(ev);
    initial_ = DrawInitial(rng_);
    const std::vector<Evaluation> e = ev.Evaluate(problem_, initial_);
    for (size_t i = 0; i < initial_.size(); ++i) {
      pop_.push_back(initial_[i], ObjectivesOf(e[i], setup_.second));
      ctx_.evaluated.push_back({initial_[i], e[i]});
      log_.push_back(e[i].fitness);
    }
    generation_ = 0;
    Adopt();
  }

  void Step(CachedEvaluator& ev) override {
    if (converged_) return;
    Attach(ev);
    if (setup_.replayed) {
      // pagmo's run of generation_ + 1 generations; all but the last answered from the log
      pop_ = InitialPopulation();
      ctx_.log = &log_;
      ctx_.cursor = initial_.size();
      io::Fnv1a64 asked;
      ctx_.asked = &asked;
      pagmo::algorithm a = setup_.replayed(static_cast<unsigned>(generation_ + 1));
      pop_ = a.evolve(pop_);
      ctx_.log = nullptr;
      ctx_.asked = nullptr;
      asked_ = asked.value();
      Attach(ev);
      ++generation_;
      Adopt();
      return;
    }
    if (setup_.rescore_population && problem_.condition_id() != 0) Rescore(ev);
    const auto fevals = pop_.get_problem().get_fevals();
    const std::string before =
        setup_.convergence == Convergence::kStateUnchanged ? Adapted(setup_.algorithm) : "";
    pop_ = setup_.algorithm.evolve(pop_);
    Attach(ev);
    const bool evaluated = pop_.get_problem().get_fevals() != fevals;
    if (setup_.convergence == Convergence::kNoEvaluations && !evaluated) {
      converged_ = true;  // stopped before sampling: generation() unchanged
      return;
    }
    ++generation_;
    Adopt();
    if (setup_.convergence == Convergence::kPopulationFlat && Flat()) converged_ = true;
    if (setup_.convergence == Convergence::kStateUnchanged &&
        (FitnessFlat() || Adapted(setup_.algorithm) == before)) {
      // sampled and scored, then stopped before adapting: pagmo's ftol test
      // on the very population it tested, or (xtol, which tests what it
      // keeps to itself) a state that did not move
      converged_ = true;
    }
  }

  std::optional<StopReason> Finished() const override {
    if (converged_) return StopReason::kConverged;
    return std::nullopt;
  }

  // best: the fittest so far (in the nominal episode; under randomised
  // conditions, of this generation, whose conditions are the same for
  // all); mean, median and worst: of every genome simulated in it
  Summary Summarise() const override {
    Summary s = detail::Summarise(step_);
    s.best = best_.eval.healthy ? best_.eval.fitness : kUnhealthyFitness;
    s.converged = std::nullopt;  // pagmo's algorithms have no such measure
    return s;
  }

  const Individual& Best() const override { return best_; }

  // the non-dominated members of the population (a second objective only)
  std::vector<Individual> Front() const override {
    if (setup_.second == SecondObjective::kNone || pop_.size() == 0) return {};
    std::vector<Individual> members = Population();
    // healthy members only, a genome the population holds twice once (in
    // the population's order), fastest first (ties: the lower second objective first)
    std::vector<size_t> indices = pagmo::non_dominated_front_2d(pop_.get_f());
    std::sort(indices.begin(), indices.end());
    std::vector<Individual> front;
    std::unordered_set<std::string> seen;
    for (size_t i : indices) {
      if (members[i].eval.healthy && seen.insert(GenomeKey(members[i].genome)).second) {
        front.push_back(members[i]);
      }
    }
    const bool power = setup_.second == SecondObjective::kPower;
    std::sort(front.begin(), front.end(), [power](const Individual& a, const Individual& b) {
      if (a.eval.fitness != b.eval.fitness) return a.eval.fitness > b.eval.fitness;
      return power ? *a.eval.second < *b.eval.second : *a.eval.second > *b.eval.second;
    });
    return front;
  }

  std::vector<Individual> Population() const override {
    std::vector<Individual> out;
    const auto& xs = pop_.get_x();
    const auto& fs = pop_.get_f();
    for (size_t i = 0; i < xs.size(); ++i) {
      out.push_back({Repair(xs[i], problem_.bounds()), EvaluationOf(fs[i], setup_.second)});
    }
    return out;
  }

  nlohmann::json Save() const override {
    nlohmann::json step = nlohmann::json::array();
    for (const Individual& x : step_) step.push_back(detail::ToJson(x));
    nlohmann::json j = {{"generation", generation_},
                        {"rng", rng_.Save()},
                        {"converged", converged_},
                        {"best", detail::ToJson(best_)},
                        {"step", step}};
    if (setup_.replayed) {
      j["log"] = log_;
      j["asked"] = ToHex(std::string(reinterpret_cast<const char*>(&asked_), sizeof asked_));
      return j;
    }
    std::ostringstream os;
    {
      boost::archive::binary_oarchive oa(os);
      oa << setup_.algorithm;
      oa << pop_;
    }
    j["pagmo"] = ToHex(os.str());
    return j;
  }

  void Load(const nlohmann::json& j) override {
    generation_ = j.at("generation").get<int>();
    converged_ = j.at("converged").get<bool>();
    best_ = detail::IndividualFromJson(j.at("best"));
    step_.clear();
    for (const auto& x : j.at("step")) step_.push_back(detail::IndividualFromJson(x));
    if (setup_.replayed) {
      // the initial genomes drawn again from the seed; the rest is the log
      Rng fresh(seed_);
      initial_ = DrawInitial(fresh);
      log_ = j.at("log").get<std::vector<double>>();
      if (log_.size() < initial_.size()) {
        throw std::invalid_argument("field 'algorithm_state.log': shorter than the initial population");
      }
      rng_.Load(j.at("rng").get<std::string>());
      const std::string asked = FromHex(j.at("asked").get<std::string>());
      if (asked.size() != sizeof asked_) {
        throw std::invalid_argument("field 'algorithm_state.asked': not a 64-bit hash");
      }
      std::memcpy(&asked_, asked.data(), sizeof asked_);
      pop_ = InitialPopulation();
      if (generation_ > 0) Replay();
      return;
    }
    rng_.Load(j.at("rng").get<std::string>());
    std::istringstream is(FromHex(j.at("pagmo").get<std::string>()));
    pagmo::algorithm algorithm;
    pagmo::population pop;
    try {
      boost::archive::binary_iarchive ia(is);
      ia >> algorithm;
      ia >> pop;
    } catch (const std::exception& e) {
      throw std::invalid_argument(std::string("field 'algorithm_state.pagmo': ") + e.what());
    }
    if (algorithm.get_name() != setup_.algorithm.get_name() || Udp(pop.get_problem()) == nullptr ||
        pop.get_problem().is_stochastic() != setup_.stochastic ||
        pop.get_problem().get_nx() !=
            static_cast<pagmo::vector_double::size_type>(problem_.dimension())) {
      throw std::invalid_argument("field 'algorithm_state.pagmo': not a state of " +
                                  setup_.algorithm.get_name() + " over " +
                                  std::to_string(problem_.dimension()) + " genes");
    }
    setup_.algorithm = std::move(algorithm);
    pop_ = std::move(pop);
  }

 private:
  pagmo::population EmptyPopulation() {
    const control::GenomeBounds& b = problem_.bounds();
    return pagmo::population(
        setup_.stochastic ? pagmo::problem(NoisyDistanceProblem(&ctx_, b, setup_.second))
                          : pagmo::problem(DistanceProblem(&ctx_, b, setup_.second)),
        0u, SeedFor(seed_, 2));
  }

  std::vector<Genome> DrawInitial(Rng& rng) const {
    const control::GenomeBounds& b = problem_.bounds();
    std::vector<Genome> genomes(setup_.population, Genome(problem_.dimension()));
    for (Genome& g : genomes) {
      for (size_t i = 0; i < g.size(); ++i) g[i] = rng.Uniform(b.lower[i], b.upper[i]);
    }
    return genomes;
  }

  // replayed: the initial population with its logged fitness
  pagmo::population InitialPopulation() {
    pagmo::population pop = EmptyPopulation();
    for (size_t i = 0; i < initial_.size(); ++i) {
      pop.push_back(initial_[i], ObjectivesOf({log_[i], log_[i] != kUnhealthyFitness}, setup_.second));
    }
    return pop;
  }

  // replayed: the population after generation_ generations, every fitness
  // from the log (which must hold them all, and no more)
  void Replay() {
    Context replay;  // no evaluator: a log that runs out is an error
    replay.problem = &problem_;
    replay.log = &log_;
    replay.cursor = initial_.size();
    io::Fnv1a64 asked;
    replay.asked = &asked;
    pagmo::population pop = InitialPopulation();
    Udp(pop.get_problem())->Attach(&replay);
    pagmo::algorithm a = setup_.replayed(static_cast<unsigned>(generation_));
    try {
      pop = a.evolve(pop);
    } catch (const LogRanOut&) {
      throw std::invalid_argument("field 'algorithm_state.log': shorter than its generations");
    }
    if (replay.cursor != log_.size()) {
      throw std::invalid_argument("field 'algorithm_state.log': longer than its generations");
    }
    if (asked.value() != asked_) {
      throw std::invalid_argument(
          "field 'algorithm_state.asked': the replay asked for other genomes than the run did "
          "(another pagmo build?)");
    }
    pop_ = std::move(pop);
  }

  // what an algorithm has adapted (its state without its random generator):
  // its Boost serialisation after set_seed(0) on a copy
  static std::string Adapted(const pagmo::algorithm& a) {
    pagmo::algorithm copy = a;
    copy.set_seed(0u);
    std::ostringstream os;
    {
      boost::archive::binary_oarchive oa(os);
      oa << copy;
    }
    return os.str();
  }

  // the evaluator of this call, reached by the problem inside pop_ (pagmo
  // copies the problem with the population, and a loaded one has none)
  void Attach(CachedEvaluator& ev) {
    ctx_.problem = &problem_;
    ctx_.ev = &ev;
    Udp(pop_.get_problem())->Attach(&ctx_);
  }

  // this step's evaluations become the generation's summary, and the best
  // so far its best (under randomised conditions, whose fitness differs
  // from one generation to the next, this generation's best)
  void Adopt() {
    step_ = std::move(ctx_.evaluated);
    ctx_.evaluated.clear();
    const Individual* top = nullptr;
    for (const auto* set : {&step_, &rescored_}) {
      for (const Individual& x : *set) {
        if (x.eval.healthy && (top == nullptr || x.eval.fitness > top->eval.fitness)) top = &x;
      }
    }
    const bool comparable = problem_.condition_id() == 0;
    if (top == nullptr) {
      if ((best_.genome.empty() || !comparable) && !step_.empty()) best_ = step_.front();
      return;
    }
    if (!comparable || best_.genome.empty() || !best_.eval.healthy ||
        top->eval.fitness > best_.eval.fitness) {
      best_ = *top;
    }
  }

  // the population scored in this generation's conditions
  void Rescore(CachedEvaluator& ev) {
    std::vector<Genome> genomes;
    for (const auto& x : pop_.get_x()) {
      genomes.push_back(Repair(x, problem_.bounds()));
    }
    const std::vector<Evaluation> e = ev.Evaluate(problem_, genomes);
    const auto xs = pop_.get_x();
    rescored_.clear();
    for (size_t i = 0; i < xs.size(); ++i) {
      pop_.set_xf(i, xs[i], ObjectivesOf(e[i], setup_.second));
      rescored_.push_back({genomes[i], e[i]});
    }
  }

  // pagmo's ftol test: the best and worst fitness differ by less than ftol
  bool FitnessFlat() const {
    const double df = std::abs(pop_.get_f()[pop_.worst_idx()][0] - pop_.get_f()[pop_.best_idx()][0]);
    return df < setup_.ftol;
  }

  // pagmo's de and sade's exit test, on the population evolve returned
  bool Flat() const {
    const auto b = pop_.best_idx();
    const auto w = pop_.worst_idx();
    double dx = 0;
    for (size_t i = 0; i < pop_.get_x()[b].size(); ++i) {
      dx += std::abs(pop_.get_x()[w][i] - pop_.get_x()[b][i]);
    }
    const double df = std::abs(pop_.get_f()[w][0] - pop_.get_f()[b][0]);
    return dx < setup_.xtol || df < setup_.ftol;
  }

  Setup setup_;
  const Problem& problem_;
  std::uint64_t seed_;
  Rng rng_;  // the initial population's
  Context ctx_;
  pagmo::population pop_;
  std::vector<Genome> initial_;  // generation 0's genomes
  std::vector<double> log_;      // replayed: every fitness pagmo was given, in order
  std::uint64_t asked_ = 0;      // replayed: Context::asked after the last generation
  std::vector<Individual> rescored_;  // this step's population scored again (conditions)
  std::vector<Individual> step_;  // the genomes of the last step (generation 0: the initial ones)
  Individual best_;
  bool converged_ = false;
};

}  // namespace

std::vector<double> ObjectivesOf(const Evaluation& e, SecondObjective second) {
  switch (second) {
    case SecondObjective::kNone:
      return {-e.fitness};
    case SecondObjective::kPower:
      return {-e.fitness, e.healthy && e.second ? *e.second : kUnhealthyPower};
    case SecondObjective::kRobustness:
      return {-e.fitness, e.healthy && e.second ? -*e.second : -kUnhealthyFitness};
  }
  throw std::logic_error("ObjectivesOf: a second objective outside the enum");
}

Evaluation EvaluationOf(const std::vector<double>& f, SecondObjective second) {
  Evaluation e{-f[0], -f[0] != kUnhealthyFitness};
  if (e.healthy && second == SecondObjective::kPower) e.second = f[1];
  if (e.healthy && second == SecondObjective::kRobustness) e.second = -f[1];
  return e;
}

Genome Repair(const std::vector<double>& x, const control::GenomeBounds& b) {
  Genome g(x);
  constexpr double kPeriod = 2 * std::numbers::pi;
  for (size_t i = 0; i < g.size(); ++i) {
    const bool phase = i % 4 == 3;  // param D (control/controller.h's layout)
    if (phase && b.upper[i] - b.lower[i] >= kPeriod && std::isfinite(g[i])) {
      double d = std::fmod(g[i] - b.lower[i], kPeriod);
      if (d < 0) d += kPeriod;
      g[i] = std::min(b.lower[i] + d, b.upper[i]);
    } else {
      g[i] = std::clamp(std::isnan(g[i]) ? b.lower[i] : g[i], b.lower[i], b.upper[i]);
    }
  }
  return g;
}

std::unique_ptr<Optimiser> MakeOptimiser(Setup setup, const Problem& problem, std::uint64_t seed) {
  return std::make_unique<PagmoOptimiser>(std::move(setup), problem, seed);
}

unsigned SeedFor(std::uint64_t run_seed, std::uint64_t purpose) {
  return static_cast<unsigned>(SplitMix64(run_seed ^ SplitMix64(purpose)) >> 32);
}

}  // namespace tetrabot::optimise::pagmo_adapter
