// Experiment kind "optimisers-library" (issue 16): the optimisers of the
// library (the paper's GA, the hill climber and pagmo2's) from the same
// seeds for several numbers of sines, every run given the same budget of
// simulations; each is read at the budget exactly (its history's last
// generation within it) and compared with the GA by a Mann-Whitney U test
// over the seeds.
#include <algorithm>
#include <cmath>

#include "kinds.h"
#include "tetrabot/common/statistics.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/number.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/optimise/run.h"
#include "tetrabot/records/run.h"

namespace tetrabot::experiment {

namespace {

using optimise::Algorithm;

struct Unit {
  std::string id;
  Algorithm algorithm;
  int sines;
  long long seed;
};

// distinct integers of settings.KEY (each names runs of its own)
template <class T>
std::vector<T> Distinct(const Experiment& e, const std::string& key, double lo, double hi) {
  std::vector<T> out;
  for (double x : e.Numbers(key, lo, hi)) {
    const auto v = static_cast<T>(x);
    if (static_cast<double>(v) != x || std::find(out.begin(), out.end(), v) != out.end()) {
      throw io::InputError(e.file + ": settings." + key + ": " + io::Shortest(x) +
                           " is not allowed: distinct integers (each names runs of its own)");
    }
    out.push_back(v);
  }
  return out;
}

// the best so far at the last row within `budget` simulations (the first
// row if none is)
const optimise::HistoryCsvRow& AtBudget(const std::vector<optimise::HistoryCsvRow>& h,
                                        long long budget) {
  const optimise::HistoryCsvRow* at = &h.front();
  for (const optimise::HistoryCsvRow& r : h) {
    if (r.counts.simulations > budget) break;
    at = &r;
  }
  return *at;
}

// the mean over `runs` of the best at k budget / G simulations, from where
// every run has its first generation
records::BestCurve MeanCurve(const std::vector<const std::vector<optimise::HistoryCsvRow>*>& runs,
                             long long budget) {
  const long long points = std::min<long long>(budget, 100);
  records::BestCurve out;
  for (long long k = 1; k <= points; ++k) {
    const long long x = budget * k / points;
    double sum = 0;
    bool all = true;
    for (const auto* h : runs) {
      if (h->front().counts.simulations > x) {
        all = false;
        break;
      }
      sum += AtBudget(*h, x).best_cm;
    }
    if (!all) continue;
    out.simulations.push_back(x);
    out.best_cm.push_back(sum / static_cast<double>(runs.size()));
  }
  return out;
}

}  // namespace

records::OptimisersLibraryResult RunOptimisersLibrary(Context& c) {
  const Experiment& e = c.experiment;
  const std::vector<Algorithm> algorithms = e.Algorithms("algorithms");
  if (std::find(algorithms.begin(), algorithms.end(), Algorithm::kGa) == algorithms.end()) {
    throw io::InputError(e.file + ": settings.algorithms: must hold ga (every other algorithm "
                         "is compared with the paper's GA), allowed " +
                         optimise::kAlgorithmNames.List());
  }
  const std::vector<int> sines = Distinct<int>(e, "sines", 1, 32);
  const std::vector<long long> seeds = Distinct<long long>(e, "seeds", 0, 9e15);
  optimise::EvolveConfig base;
  base.engine = c.engine;
  base.duration = EpisodeDuration(c, "duration", 0.1, 600);
  base.stop.max_generations = 0;  // the budget is the cap
  const double budget_given = e.Number("budget", 1, 1e13);
  base.stop.eval_budget = static_cast<long>(budget_given);
  if (static_cast<double>(base.stop.eval_budget) != budget_given) {
    throw io::InputError(e.file + ": settings.budget: " + io::Shortest(budget_given) +
                         " is not allowed: an integer (simulations per run)");
  }
  base.ga.population = e.Integer("ga.population", 2, 100000);
  base.ga.survivors = e.Integer("ga.survivors", 2, 100000);
  base.cache_capacity = e.Integer("cache", 0, 100000000);
  // the hill climber climbs past local maxima to the budget
  base.hillclimb.at_local_maximum = optimise::AtLocalMaximum::kContinue;
  // each algorithm's rules, at each number of sines (the evolution
  // strategies' populations follow the genome's length)
  for (const Algorithm a : algorithms) {
    for (const int n : sines) {
      optimise::EvolveConfig config = base;
      config.algorithm = a;
      config.sines_per_motor = n;
      optimise::Validate(config, e.file + ": settings");
    }
  }
  if (c.check_only) return {};

  // the longest (most sines) first
  std::vector<int> order = sines;
  std::sort(order.begin(), order.end(), std::greater<>());
  std::vector<Unit> units;
  for (const int n : order) {
    for (const Algorithm a : algorithms) {
      for (const long long s : seeds) {
        units.push_back({std::string(optimise::ToString(a)) + "-n" + std::to_string(n) + "-s" +
                             std::to_string(s),
                         a, n, s});
      }
    }
  }
  const model::RobotSpec robot = model::ResolveRobotSpec(e.robot);
  c.board.Begin(e.name, static_cast<int>(units.size()));
  std::vector<std::vector<Evolution>> chains;
  for (const Unit& u : units) {
    chains.push_back({{u.id, [&base, &u] {
                         optimise::EvolveConfig config = base;
                         config.algorithm = u.algorithm;
                         config.sines_per_motor = u.sines;
                         config.seed = u.seed;
                         return config;
                       }}});
  }
  RunEvolutions(c, robot, chains, c.verify_engine);

  // ---- results, from the run directories alone (in the units' order)
  const long long budget = base.stop.eval_budget;
  records::OptimisersLibraryResult out;
  std::vector<std::vector<optimise::HistoryCsvRow>> histories;
  for (const Unit& u : units) {
    const std::string dir = RunDir(c, u.id);
    const records::RunResultRecord r = records::ReadRunResult(dir + "/result.json");
    histories.push_back(optimise::ReadHistoryCsv(dir + "/history.csv"));
    const std::vector<optimise::HistoryCsvRow>& h = histories.back();
    const optimise::HistoryCsvRow& at = AtBudget(h, budget);
    records::LibraryRun run;
    FillRunRecord(run, u.id, u.algorithm, u.sines, u.seed, r, h);
    run.budget_simulations = at.counts.simulations;
    run.budget_best_cm = at.best_cm;
    out.runs.push_back(std::move(run));
  }

  // ---- per number of sines: each algorithm over the seeds, against the GA
  std::vector<int> ascending = sines;
  std::sort(ascending.begin(), ascending.end());
  for (const int n : ascending) {
    records::LibrarySines x;
    x.sines = n;
    // the bests at the budget of algorithm `a` at n sines, in the seeds' order
    auto bests = [&](Algorithm a) {
      std::vector<double> v;
      for (size_t i = 0; i < units.size(); ++i) {
        if (units[i].sines == n && units[i].algorithm == a) v.push_back(out.runs[i].budget_best_cm);
      }
      return v;
    };
    const std::vector<double> ga = bests(Algorithm::kGa);
    double top = -1e300;
    for (const Algorithm a : algorithms) {
      records::LibraryAlgorithm y;
      y.algorithm = a;
      std::vector<double> sims;
      std::vector<const std::vector<optimise::HistoryCsvRow>*> runs;
      for (size_t i = 0; i < units.size(); ++i) {
        if (units[i].sines != n || units[i].algorithm != a) continue;
        sims.push_back(static_cast<double>(out.runs[i].simulations));
        runs.push_back(&histories[i]);
      }
      const std::vector<double> mine = bests(a);
      y.budget_best_cm = records::StatsOf(mine);
      y.simulations = records::StatsOf(sims);
      if (a != Algorithm::kGa) {
        const MannWhitney m = MannWhitneyU(mine, ga);
        y.against_ga = records::UTest{m.u, m.p, m.exact, m.rank_biserial};
      }
      y.mean_curve = MeanCurve(runs, budget);
      if (y.budget_best_cm.mean > top) {
        top = y.budget_best_cm.mean;
        x.best = a;
      }
      x.algorithms.push_back(std::move(y));
    }
    out.summary.push_back(std::move(x));
  }
  out.settings = {.algorithms = algorithms,
                  .sines = sines,
                  .seeds = seeds,
                  .budget = budget,
                  .duration_s = base.duration,
                  .ga_population = base.ga.population,
                  .ga_survivors = base.ga.survivors,
                  .cache = base.cache_capacity};
  return out;
}

}  // namespace tetrabot::experiment
