// Experiment kind "optimisers" (paper II.C): the genetic algorithm and the
// hill climber from the same seeds for several numbers of sines; each hill
// climber gets the simulations its paired GA run used, and is also read at
// its first local maximum.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "kinds.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/io/number.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/optimise/run.h"
#include "tetrabot/records/run.h"

namespace tetrabot::experiment {

namespace {

struct Unit {
  std::string id;
  optimise::Algorithm algorithm;
  int sines;
  long long seed;
  int pair = -1;  // hill climber: the GA unit whose simulations are its budget
};

}  // namespace

records::OptimisersResult RunOptimisers(Context& c) {
  const Experiment& e = c.experiment;
  const std::vector<int> sines = e.Integers("sines", 1, 32);
  std::vector<long long> seeds;
  for (double s : e.Numbers("seeds", 0, 9e15)) seeds.push_back(static_cast<long long>(s));
  optimise::EvolveConfig base;
  base.engine = c.engine;
  base.duration = EpisodeDuration(c, "duration", 0.1, 600);
  base.ga.population = e.Integer("population", 2, 100000);
  base.ga.survivors = e.Integer("survivors", 2, 100000);
  base.ga.mutation_rate = e.Number("mutation_rate", 0, 1);
  base.hillclimb.mutation_rate = base.ga.mutation_rate;  // the hill climber mutates as the GA
  base.ga.convergence_share = e.Number("convergence_share", 0.01, 1);
  base.stop.max_generations = e.Integer("max_generations", 1, 1000000);
  base.hillclimb.patience = e.Integer("patience", 1, 100000000);
  base.cache_capacity = e.Integer("cache", 0, 100000000);
  optimise::Validate(base, e.file + ": settings");
  if (c.check_only) return {};

  // GA runs first, the longest (most sines) first; each hill climber after its GA run
  std::vector<Unit> units;
  std::vector<int> order = sines;
  std::sort(order.begin(), order.end(), std::greater<>());
  for (int n : order) {
    for (long long s : seeds) {
      units.push_back(
          {"ga-n" + std::to_string(n) + "-s" + std::to_string(s), optimise::Algorithm::kGa, n, s});
    }
  }
  const int gas = static_cast<int>(units.size());
  for (int i = 0; i < gas; ++i) {
    Unit hc = units[i];
    hc.id = "hc" + hc.id.substr(2);
    hc.algorithm = optimise::Algorithm::kHillClimb;
    hc.pair = i;
    units.push_back(hc);
  }
  const model::RobotSpec robot = model::ResolveRobotSpec(e.robot);
  c.board.Begin(e.name, static_cast<int>(units.size()));

  auto run_dir = [&](const Unit& u) { return RunDir(c, u.id); };
  auto result_of = [&](const Unit& u) {
    return records::ReadRunResult(run_dir(u) + "/result.json");
  };
  auto config_of = [&](const Unit& u) {
    optimise::EvolveConfig config = base;
    config.algorithm = u.algorithm;
    config.sines_per_motor = u.sines;
    config.seed = u.seed;
    if (u.algorithm == optimise::Algorithm::kHillClimb) {
      config.stop.max_generations = 0;
      config.stop.eval_budget = static_cast<long>(result_of(units[u.pair]).counts.simulations);
      config.hillclimb.at_local_maximum = optimise::AtLocalMaximum::kContinue;
    }
    return config;
  };

  // ---- schedule: each GA run and then its hill climber, one chain each,
  // the longest first
  std::vector<std::vector<Evolution>> chains;
  for (int i = 0; i < gas; ++i) {
    std::vector<Evolution> chain;
    for (const Unit* u : {&units[i], &units[gas + i]}) {
      chain.push_back({u->id, [&config_of, u] { return config_of(*u); }});
    }
    chains.push_back(std::move(chain));
  }
  RunEvolutions(c, robot, chains, c.verify_engine);

  // ---- results, from the run directories alone
  records::OptimisersResult out;
  for (const Unit& u : units) {
    const records::RunResultRecord r = result_of(u);
    const std::vector<optimise::HistoryCsvRow> h =
        optimise::ReadHistoryCsv(run_dir(u) + "/history.csv");
    records::OptimiserRun run;
    FillRunRecord(run, u.id, u.algorithm, u.sines, u.seed, r, h);
    run.final_mean_cm = h.back().mean_cm;
    run.final_converged = h.back().converged;  // none for pagmo's algorithms
    if (u.pair >= 0) {
      run.budget = result_of(units[u.pair]).counts.simulations;
      run.final_mean_cm = run.best_cm;  // a climber's population is its one chromosome
      // the first local maximum: `patience` tries in a row without improvement
      // (one try per step, as the classic climber here)
      int last_improvement = 0;
      double best = h.front().best_cm;
      for (const optimise::HistoryCsvRow& p : h) {
        if (p.best_cm > best) {
          best = p.best_cm;
          last_improvement = p.generation;
        }
        if (p.generation - last_improvement >= base.hillclimb.patience) {
          run.first_local_maximum = records::LocalMaximum{p.generation, p.counts.simulations, best};
          break;
        }
      }
    }
    out.runs.push_back(run);
  }

  // ---- summary per number of sines
  bool every_case = true;
  std::vector<double> gaps;
  std::vector<int> sorted = sines;
  std::sort(sorted.begin(), sorted.end());
  for (int n : sorted) {
    std::vector<double> ga_best, ga_mean, hc_best, hc_local, ga_gens, ga_sims, hc_local_sims;
    for (size_t i = 0; i < units.size(); ++i) {
      if (units[i].sines != n) continue;
      const records::OptimiserRun& r = out.runs[i];
      if (units[i].pair < 0) {
        ga_best.push_back(r.best_cm);
        ga_mean.push_back(r.final_mean_cm);
        ga_gens.push_back(r.generations);
        ga_sims.push_back(static_cast<double>(r.simulations));
      } else {
        hc_best.push_back(r.best_cm);
        const auto& l = r.first_local_maximum;
        hc_local.push_back(l ? l->best_cm : r.best_cm);
        hc_local_sims.push_back(static_cast<double>(l ? l->simulations : r.simulations));
        // paired with the GA run of the same seed
        if (!(out.runs[units[i].pair].best_cm > r.best_cm)) every_case = false;
      }
    }
    records::SinesSummary x;
    x.sines = n;
    x.ga_best_cm = records::StatsOf(ga_best);
    x.ga_final_mean_cm = records::StatsOf(ga_mean);
    x.ga_generations = records::StatsOf(ga_gens);
    x.ga_simulations = records::StatsOf(ga_sims);
    x.hc_best_cm = records::StatsOf(hc_best);
    x.hc_first_local_maximum_cm = records::StatsOf(hc_local);
    x.hc_first_local_maximum_simulations = records::StatsOf(hc_local_sims);
    x.gap_cm = x.ga_best_cm.mean - x.hc_best_cm.mean;
    gaps.push_back(x.gap_cm);
    out.summary.push_back(x);
  }
  bool grows = gaps.size() >= 2;
  for (size_t i = 1; i < gaps.size(); ++i) grows = grows && gaps[i] > gaps[i - 1];
  out.settings = {.sines = sines,
                  .seeds = seeds,
                  .population = base.ga.population,
                  .survivors = base.ga.survivors,
                  .mutation_rate = base.ga.mutation_rate,
                  .convergence_share = base.ga.convergence_share,
                  .max_generations = base.stop.max_generations,
                  .patience = base.hillclimb.patience,
                  .duration_s = base.duration};
  out.ga_better_in_every_case = every_case;
  out.gap_grows_with_sines = grows;
  return out;
}

}  // namespace tetrabot::experiment
