// Experiment kind "robust" (issue 15): for each seed, the paper's GA evolves
// one gait in the nominal episode and one over the experiment's randomised
// conditions, at the same budget of simulated episodes; both bests are then
// measured on the same held-out conditions (the conditions' held-out seed,
// never a training draw), for their sensitivity, their spread under jitter
// and their distance in every engine.
#include <algorithm>
#include <cmath>

#include "kinds.h"
#include "tetrabot/control/controller_io.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/number.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/optimise/run.h"
#include "tetrabot/records/run.h"
#include "tetrabot/robust/robustness.h"

namespace tetrabot::experiment {

namespace {

struct Unit {
  std::string id;
  bool robust;
  long long seed;
};

records::Stats StatsOrEmpty(const std::vector<double>& x) {
  return x.empty() ? records::Stats{} : records::StatsOf(x);
}

}  // namespace

records::RobustResult RunRobust(Context& c) {
  const Experiment& e = c.experiment;
  if (!e.conditions) {
    throw io::InputError(e.file + ": conditions: missing (kind robust evolves over them)");
  }
  // K and the held-out set's size are settings, so that a scale changes
  // them; the conditions section must give the paper scale's (a second,
  // differing value would be silently dropped)
  robust::ConditionsSpec conditions = *e.conditions;
  const int samples = e.Integer("samples", 1, 100000);
  const int held_out = e.Integer("held_out_samples", 1, 1000000);
  if (e.scale == "paper" && (samples != conditions.samples ||
                             held_out != conditions.held_out_samples)) {
    throw io::InputError(e.file + ": settings.samples, settings.held_out_samples: the paper "
                         "scale's must equal conditions.samples (" +
                         std::to_string(conditions.samples) + ") and conditions.held_out_samples (" +
                         std::to_string(conditions.held_out_samples) + ")");
  }
  conditions.samples = samples;
  conditions.held_out_samples = held_out;
  std::vector<long long> seeds;
  for (double s : e.Numbers("seeds", 0, 9e15)) {
    const auto seed = static_cast<long long>(s);
    if (double(seed) != s || std::find(seeds.begin(), seeds.end(), seed) != seeds.end()) {
      throw io::InputError(e.file + ": settings.seeds: " + io::Shortest(s) +
                           " is not allowed: distinct integers (each names two runs)");
    }
    seeds.push_back(seed);
  }
  optimise::EvolveConfig base;
  base.engine = c.engine;
  base.sines_per_motor = e.Integer("sines", 1, 32);
  base.duration = EpisodeDuration(c, "duration", 0.1, 600);
  base.ga.population = e.Integer("population", 2, 100000);
  base.ga.survivors = e.Integer("survivors", 2, 100000);
  base.stop.max_generations = 0;  // the budget is the cap
  base.stop.eval_budget = static_cast<long>(e.Number("simulations", 1, 1e13));
  base.cache_capacity = e.Integer("cache", 0, 100000000);
  const int sweep_points = e.Integer("sweep_points", 2, 1000);
  const int jitter_samples = e.Integer("jitter_samples", 2, 100000);
  optimise::Validate(base, e.file + ": settings");
  const model::RobotSpec robot = model::ResolveRobotSpec(e.robot);
  robust::CheckAgainst(conditions, robot, e.file, base.duration);
  if (c.check_only) return {};

  std::vector<Unit> units;
  for (long long s : seeds) {
    units.push_back({"robust-s" + std::to_string(s), true, s});
    units.push_back({"nominal-s" + std::to_string(s), false, s});
  }
  c.board.Begin(e.name, static_cast<int>(units.size()) + 1);
  auto run_dir = [&](const Unit& u) { return RunDir(c, u.id); };
  // independent runs, one thread each, `threads` at a time (the robust ones,
  // the longest, first)
  std::vector<std::vector<Evolution>> chains;
  for (const Unit& u : units) {
    chains.push_back({{u.id, [&base, &conditions, &u] {
                         optimise::EvolveConfig config = base;
                         config.seed = u.seed;
                         if (u.robust) config.conditions = conditions;
                         return config;
                       }}});
  }
  RunEvolutions(c, robot, chains, std::nullopt);

  // ---- every best on the same held-out set (deterministic: from the run
  // directories alone, whatever the threads)
  c.board.Set("held-out", "measuring the bests");
  records::RobustResult out;
  robust::RobustnessOptions ro;
  ro.threads = c.threads;
  ro.sweep_points = sweep_points;
  ro.jitter_samples = jitter_samples;
  const sim::EpisodeSettings settings = optimise::EpisodeSettingsOf(base);
  for (const Unit& u : units) {
    if (c.Interrupted()) throw Interrupted{};
    const records::RunResultRecord r = records::ReadRunResult(run_dir(u) + "/result.json");
    records::RobustRun run;
    run.id = u.id;
    run.robust = u.robust;
    run.seed = u.seed;
    run.generations = r.generations;
    run.simulations = r.counts.simulations;
    run.best_cm = r.best_fitness_cm;
    run.best = "runs/" + u.id + "/best.json";
    const control::Controller best = control::LoadController(run_dir(u) + "/best.json");
    run.robustness = robust::MeasureRobustness(robot, best, settings, conditions, ro, e.file);
    out.runs.push_back(std::move(run));
  }
  c.board.Done("held-out");

  // ---- each side over the seeds
  for (const bool side : {false, true}) {
    std::vector<double> nominal, median, keeps, phase, start;
    std::vector<std::string> engines;
    std::vector<std::vector<double>> ratios;
    for (const records::RobustRun& r : out.runs) {
      if (r.robust != side) continue;
      const robust::RobustnessReport& x = r.robustness;
      nominal.push_back(x.held_out.nominal_m * 100);
      median.push_back(x.held_out.distance.median * 100);
      keeps.push_back(x.held_out.keeps_half);
      phase.push_back(x.jitter.phase_spread);
      start.push_back(x.jitter.start_time_spread);
      if (engines.empty()) {
        for (const robust::EngineDistance& d : x.engines) {
          if (d.engine != x.engine) engines.push_back(sim::ToString(d.engine));
        }
        ratios.resize(engines.size());
      }
      size_t k = 0;
      for (const robust::EngineDistance& d : x.engines) {
        if (d.engine == x.engine) continue;
        if (d.healthy && x.held_out.nominal_m > 0) {
          ratios[k].push_back(d.distance_m / x.held_out.nominal_m);
        }
        ++k;
      }
    }
    records::RobustSide& s = side ? out.robust : out.nominal;
    s.nominal_cm = StatsOrEmpty(nominal);
    s.held_out_median_cm = StatsOrEmpty(median);
    s.keeps_half = StatsOrEmpty(keeps);
    s.phase_spread = StatsOrEmpty(phase);
    s.start_time_spread = StatsOrEmpty(start);
    s.engines = engines;
    for (const auto& r : ratios) s.engine_ratio.push_back(StatsOrEmpty(r));
  }
  out.settings = {.seeds = seeds,
                  .sines = base.sines_per_motor,
                  .population = base.ga.population,
                  .survivors = base.ga.survivors,
                  .simulations = base.stop.eval_budget,
                  .duration_s = base.duration,
                  .conditions = robust::ToYaml(conditions, "")};
  return out;
}

}  // namespace tetrabot::experiment
