// pagmo2's algorithms in the registry: each one's section of config.yaml
// (pagmo's parameters, its defaults), its rules, and how its pagmo object is
// made. The optimiser itself is the adapter's (adapter.h).
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>

#include <cmath>

#include "../registry.h"
#include "adapter.h"
#include "tetrabot/control/controller.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/number.h"

namespace tetrabot::optimise {
namespace {

using io::InputError;
using io::yaml::Range;
using pagmo_adapter::Convergence;
using pagmo_adapter::SeedFor;

inline constexpr NameTable<bool, 2> kBoolNames{{"false", "true"}};

// pagmo's seeds, one per purpose, all from the run's seed
constexpr std::uint64_t kAlgorithmSeed = 1;
constexpr std::uint64_t kPopulationDraw = 3;

unsigned Seed(const EvolveConfig& c) {
  return SeedFor(static_cast<std::uint64_t>(c.seed), kAlgorithmSeed);
}

// 4 + floor(3 ln L): Hansen's default population of CMA-ES, also xNES's
int EvolutionStrategyPopulation(int given, const EvolveConfig& c) {
  if (given != 0) return given;
  const double genes = control::GenomeLength(c.sines_per_motor);
  return 4 + static_cast<int>(std::floor(3 * std::log(genes)));
}

// A field that is -1 (pagmo computes it) or in [lo, hi] (open at lo if `open`).
void AutoOr(double x, double lo, bool open, double hi, const std::string& source,
            const char* field) {
  if (x == -1) return;
  if ((open ? x > lo : x >= lo) && x <= hi) return;
  throw InputError(source + ": field '" + field + "': " + io::Shortest(x) +
                   " is out of range, allowed -1 (pagmo's default) or " + (open ? "(" : "[") +
                   io::Shortest(lo) + ", " + io::Shortest(hi) + "] (pagmo 2.18's rule)");
}

void AtLeast(int population, int least, const std::string& source, const char* field,
             const char* who) {
  if (population < least) {
    throw InputError(source + ": field '" + field + "': " + std::to_string(population) +
                     " is out of range, allowed 0 (automatic) or >= " + std::to_string(least) +
                     " (" + who + " needs " + std::to_string(least) + " individuals)");
  }
}

std::unique_ptr<Optimiser> Make(pagmo_adapter::Setup s, const EvolveConfig& c,
                                const Problem& problem) {
  s.algorithm.set_verbosity(0u);  // the library never prints
  return pagmo_adapter::MakeOptimiser(std::move(s), problem,
                                      SeedFor(static_cast<std::uint64_t>(c.seed), kPopulationDraw));
}

// ---- CMA-ES

constexpr auto kVisitCmaes = [](auto& v, auto& c) {
  v.Section("cmaes", "pagmo2's CMA-ES (Hansen); -1: pagmo computes it from the genome's length");
  v.Field("cmaes.population", c.cmaes.population, Range{0, 1e6}, "1",
          "lambda; 0: 4 + floor(3 ln L), Hansen's default");
  v.Field("cmaes.cc", c.cmaes.cc, Range{-1, 1}, "1", "cumulation for C; -1 or [0, 1]");
  v.Field("cmaes.cs", c.cmaes.cs, Range{-1, 1}, "1", "cumulation for sigma; -1 or [0, 1]");
  v.Field("cmaes.c1", c.cmaes.c1, Range{-1, 1}, "1", "rank-one learning rate; -1 or [0, 1]");
  v.Field("cmaes.cmu", c.cmaes.cmu, Range{-1, 1}, "1", "rank-mu learning rate; -1 or [0, 1]");
  v.Field("cmaes.sigma0", c.cmaes.sigma0, Range{0, 1, true}, "1",
          "initial step, a share of each gene's range; pagmo: 0.5");
  v.Field("cmaes.ftol", c.cmaes.ftol, Range{0, 1e3}, "m",
          "converged when the generation's distances differ by less; pagmo: 1e-6");
  v.Field("cmaes.xtol", c.cmaes.xtol, Range{0, 1e3}, "1",
          "converged when a sampled step is shorter; pagmo: 1e-6");
  EnumChoice(v, "cmaes.force_bounds", c.cmaes.force_bounds, kBoolNames,
             "clamp samples to the bounds; pagmo: false (the simulated genome is clamped)");
};

void ValidateCmaes(const EvolveConfig& c, const std::string& source) {
  AutoOr(c.cmaes.cc, 0, false, 1, source, "cmaes.cc");
  AutoOr(c.cmaes.cs, 0, false, 1, source, "cmaes.cs");
  AutoOr(c.cmaes.c1, 0, false, 1, source, "cmaes.c1");
  AutoOr(c.cmaes.cmu, 0, false, 1, source, "cmaes.cmu");
  if (c.cmaes.c1 != -1 && c.cmaes.cmu != -1 && c.cmaes.c1 + c.cmaes.cmu > 1) {
    throw InputError(source + ": field 'cmaes.cmu': c1 + cmu = " +
                     io::Shortest(c.cmaes.c1 + c.cmaes.cmu) +
                     " is out of range, allowed <= 1 (the old covariance's weight 1 - c1 - cmu "
                     "must not be negative)");
  }
  AtLeast(EvolutionStrategyPopulation(c.cmaes.population, c), 5, source, "cmaes.population",
          "pagmo's cmaes");
}

std::unique_ptr<Optimiser> MakeCmaes(const EvolveConfig& c, const Problem& problem) {
  const CmaesConfig& a = c.cmaes;
  pagmo_adapter::Setup s{.algorithm = pagmo::algorithm(pagmo::cmaes(
                             1u, a.cc, a.cs, a.c1, a.cmu, a.sigma0, a.ftol, a.xtol, true,
                             a.force_bounds, Seed(c))),
                         .population = EvolutionStrategyPopulation(a.population, c),
                         .convergence = Convergence::kNoEvaluations};
  return Make(std::move(s), c, problem);
}

// ---- xNES

constexpr auto kVisitXnes = [](auto& v, auto& c) {
  v.Section("xnes", "pagmo2's xNES (Glasmachers et al.); -1: pagmo computes it");
  v.Field("xnes.population", c.xnes.population, Range{0, 1e6}, "1",
          "0: 4 + floor(3 ln L), as CMA-ES");
  v.Field("xnes.eta_mu", c.xnes.eta_mu, Range{-1, 1}, "1", "learning rate of the mean; -1 or (0, 1]");
  v.Field("xnes.eta_sigma", c.xnes.eta_sigma, Range{-1, 1}, "1",
          "learning rate of the step; -1 or (0, 1]");
  v.Field("xnes.eta_b", c.xnes.eta_b, Range{-1, 1}, "1",
          "learning rate of the covariance; -1 or (0, 1]");
  v.Field("xnes.sigma0", c.xnes.sigma0, Range{-1, 1}, "1",
          "initial step, a share of each gene's range; -1 or (0, 1]");
  v.Field("xnes.ftol", c.xnes.ftol, Range{0, 1e3}, "m", "pagmo: 1e-6");
  v.Field("xnes.xtol", c.xnes.xtol, Range{0, 1e3}, "1", "pagmo: 1e-6");
  EnumChoice(v, "xnes.force_bounds", c.xnes.force_bounds, kBoolNames,
             "clamp samples to the bounds; pagmo: false (the simulated genome is clamped)");
};

void ValidateXnes(const EvolveConfig& c, const std::string& source) {
  AutoOr(c.xnes.eta_mu, 0, true, 1, source, "xnes.eta_mu");
  AutoOr(c.xnes.eta_sigma, 0, true, 1, source, "xnes.eta_sigma");
  AutoOr(c.xnes.eta_b, 0, true, 1, source, "xnes.eta_b");
  AutoOr(c.xnes.sigma0, 0, true, 1, source, "xnes.sigma0");
  AtLeast(EvolutionStrategyPopulation(c.xnes.population, c), 5, source, "xnes.population",
          "pagmo's xnes");
}

std::unique_ptr<Optimiser> MakeXnes(const EvolveConfig& c, const Problem& problem) {
  const XnesConfig& a = c.xnes;
  pagmo_adapter::Setup s{.algorithm = pagmo::algorithm(
                             pagmo::xnes(1u, a.eta_mu, a.eta_sigma, a.eta_b, a.sigma0, a.ftol,
                                         a.xtol, true, a.force_bounds, Seed(c))),
                         .population = EvolutionStrategyPopulation(a.population, c),
                         .convergence = Convergence::kStateUnchanged,
                         .ftol = a.ftol};
  return Make(std::move(s), c, problem);
}

// ---- DE

constexpr auto kVisitDe = [](auto& v, auto& c) {
  v.Section("de", "pagmo2's differential evolution (Storn and Price)");
  v.Field("de.population", c.de.population, Range{5, 1e6}, "1", "NP; pagmo needs >= 5");
  v.Field("de.F", c.de.F, Range{0, 1}, "1", "weight; pagmo: 0.8");
  v.Field("de.CR", c.de.CR, Range{0, 1}, "1", "crossover probability; pagmo: 0.9");
  v.Field("de.variant", c.de.variant, Range{1, 10}, "1", "mutation variant; pagmo: 2, best/1/exp");
  v.Field("de.ftol", c.de.ftol, Range{0, 1e3}, "m", "pagmo: 1e-6");
  v.Field("de.xtol", c.de.xtol, Range{0, 1e3}, "1", "pagmo: 1e-6");
};

void ValidateNothingMore(const EvolveConfig&, const std::string&) {}

// DE and SADE alike: pagmo's exit test after each generation, and the
// population scored again in each generation's conditions (pagmo's DE
// refuses stochastic problems)
pagmo_adapter::Setup DifferentialEvolution(pagmo::algorithm a, int population, double ftol,
                                           double xtol) {
  return {.algorithm = std::move(a),
          .population = population,
          .convergence = Convergence::kPopulationFlat,
          .ftol = ftol,
          .xtol = xtol,
          .rescore_population = true};
}

std::unique_ptr<Optimiser> MakeDe(const EvolveConfig& c, const Problem& problem) {
  const DeConfig& a = c.de;
  return Make(DifferentialEvolution(pagmo::algorithm(pagmo::de(1u, a.F, a.CR,
                                                               static_cast<unsigned>(a.variant),
                                                               a.ftol, a.xtol, Seed(c))),
                                    a.population, a.ftol, a.xtol),
              c, problem);
}

// ---- SADE

constexpr auto kVisitSade = [](auto& v, auto& c) {
  v.Section("sade", "pagmo2's self-adaptive differential evolution");
  v.Field("sade.population", c.sade.population, Range{7, 1e6}, "1", "NP; pagmo needs >= 7");
  v.Field("sade.variant", c.sade.variant, Range{1, 18}, "1", "mutation variant; pagmo: 2");
  v.Field("sade.variant_adptv", c.sade.variant_adptv, Range{1, 2}, "1",
          "self-adaptation: 1 jDE, 2 iDE; pagmo: 1");
  v.Field("sade.ftol", c.sade.ftol, Range{0, 1e3}, "m", "pagmo: 1e-6");
  v.Field("sade.xtol", c.sade.xtol, Range{0, 1e3}, "1", "pagmo: 1e-6");
};

std::unique_ptr<Optimiser> MakeSade(const EvolveConfig& c, const Problem& problem) {
  const SadeConfig& a = c.sade;
  return Make(DifferentialEvolution(
                  pagmo::algorithm(pagmo::sade(1u, static_cast<unsigned>(a.variant),
                                               static_cast<unsigned>(a.variant_adptv), a.ftol,
                                               a.xtol, true, Seed(c))),
                  a.population, a.ftol, a.xtol),
              c, problem);
}

// ---- PSO (generational)

constexpr auto kVisitPsoGen = [](auto& v, auto& c) {
  v.Section("pso_gen", "pagmo2's generational particle swarm (evaluated as one batch)");
  v.Field("pso_gen.population", c.pso_gen.population, Range{3, 1e6}, "1", "particles");
  v.Field("pso_gen.omega", c.pso_gen.omega, Range{0, 1}, "1",
          "inertia weight or constriction factor; pagmo: 0.7298");
  v.Field("pso_gen.eta1", c.pso_gen.eta1, Range{0, 4}, "1", "social component; pagmo: 2.05");
  v.Field("pso_gen.eta2", c.pso_gen.eta2, Range{0, 4}, "1", "cognitive component; pagmo: 2.05");
  v.Field("pso_gen.max_vel", c.pso_gen.max_vel, Range{0, 1, true}, "1",
          "maximum velocity, a share of each gene's range; pagmo: 0.5");
  v.Field("pso_gen.variant", c.pso_gen.variant, Range{1, 6}, "1", "algorithmic variant; pagmo: 5");
  v.Field("pso_gen.neighb_type", c.pso_gen.neighb_type, Range{1, 4}, "1",
          "1 gbest, 2 lbest, 3 von Neumann, 4 adaptive random; pagmo: 2");
  v.Field("pso_gen.neighb_param", c.pso_gen.neighb_param, Range{1, 1e6}, "1",
          "neighbourhood size; pagmo: 4");
};

void ValidatePsoGen(const EvolveConfig& c, const std::string& source) {
  // lbest's ring has a radius of neighb_param / 2: at least one neighbour a side
  const int least = c.pso_gen.neighb_type == 2 ? 2 : 1;
  if (c.pso_gen.neighb_param < least || c.pso_gen.neighb_param >= c.pso_gen.population) {
    throw InputError(source + ": field 'pso_gen.neighb_param': " +
                     std::to_string(c.pso_gen.neighb_param) + " is out of range, allowed [" +
                     std::to_string(least) + ", " + std::to_string(c.pso_gen.population - 1) +
                     "] (fewer than pso_gen.population" +
                     (least == 2 ? "; lbest needs a neighbour each side)" : ")"));
  }
}

std::unique_ptr<Optimiser> MakePsoGen(const EvolveConfig& c, const Problem& problem) {
  const PsoGenConfig a = c.pso_gen;
  const unsigned seed = Seed(c);
  pagmo_adapter::Setup s;
  // replayed (adapter.h): generation g is pagmo's pso_gen of g generations
  s.replayed = [a, seed](unsigned generations) {
    pagmo::pso_gen pso(generations, a.omega, a.eta1, a.eta2, a.max_vel,
                       static_cast<unsigned>(a.variant), static_cast<unsigned>(a.neighb_type),
                       static_cast<unsigned>(a.neighb_param), false, seed);
    // the swarm as one batch, through the problem's batch_fitness (the run's evaluator)
    pso.set_bfe(pagmo::bfe(pagmo::member_bfe{}));
    pso.set_verbosity(0u);
    return pagmo::algorithm(std::move(pso));
  };
  s.algorithm = s.replayed(1u);
  s.population = a.population;
  s.convergence = Convergence::kNone;
  s.stochastic = c.conditions.has_value();
  return Make(std::move(s), c, problem);
}

// ---- NSGA-II

constexpr auto kVisitNsga2 = [](auto& v, auto& c) {
  v.Section("nsga2", "pagmo2's NSGA-II: a Pareto front of the distance against a second objective");
  v.Field("nsga2.population", c.nsga2.population, Range{8, 1e6}, "1",
          "a multiple of 4 (pagmo); the front is its non-dominated members");
  v.Field("nsga2.cr", c.nsga2.cr, Range{0, 1}, "1", "crossover probability, below 1; pagmo: 0.95");
  v.Field("nsga2.eta_c", c.nsga2.eta_c, Range{1, 100}, "1",
          "crossover distribution index; pagmo: 10");
  v.Field("nsga2.m", c.nsga2.m, Range{0, 1}, "1", "mutation probability; pagmo: 0.01");
  v.Field("nsga2.eta_m", c.nsga2.eta_m, Range{1, 100}, "1",
          "mutation distribution index; pagmo: 50");
  // (none is refused: a front needs two objectives)
  EnumChoice(v, "nsga2.objective", c.nsga2.objective, kSecondObjectiveNames,
             "power: mean electrical power (W); robustness: the conditions' aggregate (needs conditions)");
};

void ValidateNsga2(const EvolveConfig& c, const std::string& source) {
  const Nsga2Config& a = c.nsga2;
  if (a.population % 4 != 0) {
    throw InputError(source + ": field 'nsga2.population': " + std::to_string(a.population) +
                     " is out of range, allowed a multiple of 4 >= 8 (pagmo's nsga2)");
  }
  if (a.cr >= 1) {
    throw InputError(source + ": field 'nsga2.cr': " + io::Shortest(a.cr) +
                     " is out of range, allowed [0, 1) (pagmo's nsga2)");
  }
  if (a.objective == SecondObjective::kNone) {
    throw InputError(source + ": field 'nsga2.objective': 'none' is not allowed, allowed power, "
                     "robustness (a front needs two objectives)");
  }
  if (a.objective == SecondObjective::kRobustness && !c.conditions) {
    throw InputError(source + ": field 'nsga2.objective': robustness needs a conditions section "
                     "(the K randomised conditions its aggregate is over)");
  }
  if (c.cache_capacity != 0 && c.cache_capacity < 2 * a.population) {
    throw InputError(source + ": field 'cache_capacity': must be 0 or >= 2 * nsga2.population (" +
                     std::to_string(2 * a.population) + ")");
  }
}

std::unique_ptr<Optimiser> MakeNsga2(const EvolveConfig& c, const Problem& problem) {
  const Nsga2Config& a = c.nsga2;
  pagmo::nsga2 nsga2(1u, a.cr, a.eta_c, a.m, a.eta_m, Seed(c));
  // parents and offspring as batches, through the problem's batch_fitness
  nsga2.set_bfe(pagmo::bfe(pagmo::member_bfe{}));
  pagmo_adapter::Setup s{.algorithm = pagmo::algorithm(std::move(nsga2)),
                         .population = a.population,
                         .convergence = Convergence::kNone,
                         .rescore_population = true,
                         .second = a.objective};
  return Make(std::move(s), c, problem);
}

}  // namespace

const AlgorithmEntry& Nsga2Entry() {
  static const AlgorithmEntry e{Algorithm::kNsga2, SectionOf<decltype(kVisitNsga2)>(),
                                ValidateNsga2, MakeNsga2, 5};
  return e;
}

const AlgorithmEntry& CmaesEntry() {
  static const AlgorithmEntry e{Algorithm::kCmaes, SectionOf<decltype(kVisitCmaes)>(),
                                ValidateCmaes, MakeCmaes, 4};
  return e;
}
const AlgorithmEntry& XnesEntry() {
  static const AlgorithmEntry e{Algorithm::kXnes, SectionOf<decltype(kVisitXnes)>(), ValidateXnes,
                                MakeXnes, 4};
  return e;
}
const AlgorithmEntry& DeEntry() {
  static const AlgorithmEntry e{Algorithm::kDe, SectionOf<decltype(kVisitDe)>(),
                                ValidateNothingMore, MakeDe, 4};
  return e;
}
const AlgorithmEntry& SadeEntry() {
  static const AlgorithmEntry e{Algorithm::kSade, SectionOf<decltype(kVisitSade)>(),
                                ValidateNothingMore, MakeSade, 4};
  return e;
}
const AlgorithmEntry& PsoGenEntry() {
  static const AlgorithmEntry e{Algorithm::kPsoGen, SectionOf<decltype(kVisitPsoGen)>(),
                                ValidatePsoGen, MakePsoGen, 4};
  return e;
}

}  // namespace tetrabot::optimise
