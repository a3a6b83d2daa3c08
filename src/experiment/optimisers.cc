// Experiment kind "optimisers" (paper II.C): the genetic algorithm and the
// hill climber from the same seeds for several numbers of sines; each hill
// climber gets the simulations its paired GA run used, and is also read at
// its first local maximum.
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <thread>

#include "kinds.h"
#include "tetrabot/io/error.h"
#include "tetrabot/io/files.h"
#include "tetrabot/io/number.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/optimise/run.h"

namespace tetrabot::experiment {

namespace fs = std::filesystem;

namespace {

struct Unit {
  std::string id;
  optimise::Algorithm algorithm;
  int sines;
  long long seed;
  int pair = -1;  // hill climber: the GA unit whose simulations are its budget
  // filled when done
  bool done = false;
  bool running = false;
};

Json Stats(const std::vector<double>& x) {
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  double var = 0;
  for (double v : x) var += (v - mean) * (v - mean);
  const double sd = x.size() > 1 ? std::sqrt(var / static_cast<double>(x.size() - 1)) : 0.0;
  return Json{{"mean", mean},
              {"sd", sd},
              {"min", *std::min_element(x.begin(), x.end())},
              {"max", *std::max_element(x.begin(), x.end())},
              {"n", x.size()}};
}

}  // namespace

Json RunOptimisers(Context& c) {
  const Experiment& e = c.experiment;
  const std::vector<int> sines = e.Integers("sines", 1, 32);
  std::vector<long long> seeds;
  for (double s : e.Numbers("seeds", 0, 9e15)) seeds.push_back(static_cast<long long>(s));
  optimise::EvolveConfig base;
  base.duration = e.Number("duration", 0.1, 600);
  base.ga.population = e.Integer("population", 2, 100000);
  base.ga.survivors = e.Integer("survivors", 2, 100000);
  base.ga.mutation_rate = e.Number("mutation_rate", 0, 1);
  base.hillclimb.mutation_rate = base.ga.mutation_rate;  // the hill climber mutates as the GA
  base.ga.convergence_share = e.Number("convergence_share", 0.01, 1);
  base.stop.max_generations = e.Integer("max_generations", 1, 1000000);
  base.hillclimb.patience = e.Integer("patience", 1, 100000000);
  base.cache_capacity = e.Integer("cache", 0, 100000000);
  optimise::Validate(base, e.file + ": settings");
  if (c.check_only) return Json();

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
  fs::create_directories(c.dir + "/runs");
  c.board.Begin(e.name, static_cast<int>(units.size()));

  auto run_dir = [&](const Unit& u) { return c.dir + "/runs/" + u.id; };
  auto finished = [&](const Unit& u) {
    const std::string p = run_dir(u) + "/result.json";
    if (!fs::exists(p)) return false;
    return Json::parse(io::ReadTextFile(p)).value("finished", false);
  };
  auto result_of = [&](const Unit& u) {
    return Json::parse(io::ReadTextFile(run_dir(u) + "/result.json"));
  };

  auto run_unit = [&](const Unit& u) {
    if (finished(u)) return;
    optimise::EvolveConfig config = base;
    config.algorithm = u.algorithm;
    config.sines_per_motor = u.sines;
    config.seed = u.seed;
    if (u.algorithm == optimise::Algorithm::kHillClimb) {
      const Json ga = result_of(units[u.pair]);
      config.stop.max_generations = 0;
      config.stop.eval_budget = ga["counts"]["simulations"].get<long>();
      config.hillclimb.at_local_maximum = optimise::AtLocalMaximum::kContinue;
    }
    optimise::RunOptions o;
    o.threads = 1;
    o.interrupt = c.interrupt;
    o.write_interval_s = 10;
    const long budget = config.stop.eval_budget;
    const int cap = config.stop.max_generations;
    o.progress = [&c, &u, budget, cap](const optimise::Progress& p) {
      char buf[160];
      if (budget > 0) {
        std::snprintf(buf, sizeof buf, "%lld/%ld sims, best %.1f cm",
                      static_cast<long long>(p.counts.simulations), budget, p.summary.best * 100);
      } else {
        std::snprintf(buf, sizeof buf, "gen %d/%d, best %.1f cm", p.generation, cap,
                      p.summary.best * 100);
      }
      c.board.Set(u.id, buf);
    };
    const std::string dir = run_dir(u);
    if (fs::exists(dir + "/checkpoint.json")) {
      optimise::ResumeRun(dir, {}, o);
    } else {
      fs::remove_all(dir);  // a start killed before its first checkpoint
      optimise::StartRun(robot, config, dir, o);
    }
  };

  // ---- schedule: `threads` units at a time, one thread each (independent
  // runs scale better than one run's batches), a hill climber when its GA is done
  {
    std::mutex m;
    std::condition_variable cv;
    std::exception_ptr error;
    for (Unit& u : units) u.done = finished(u);
    int done_count = 0;
    for (const Unit& u : units) done_count += u.done ? 1 : 0;
    for (int i = 0; i < done_count; ++i) c.board.Done("(finished earlier)");
    auto next = [&]() -> int {
      // hill climbers whose GA is done first (they end chains), then GA runs
      for (int pass = 0; pass < 2; ++pass) {
        for (size_t i = 0; i < units.size(); ++i) {
          Unit& u = units[i];
          if (u.done || u.running) continue;
          const bool hc = u.pair >= 0;
          if (pass == 0 && hc && units[u.pair].done) return static_cast<int>(i);
          if (pass == 1 && !hc) return static_cast<int>(i);
        }
      }
      return -1;
    };
    auto worker = [&] {
      std::unique_lock<std::mutex> lock(m);
      for (;;) {
        if (error || c.Interrupted()) return;
        const int i = next();
        if (i < 0) {
          const bool all_done =
              std::all_of(units.begin(), units.end(), [](const Unit& u) { return u.done; });
          if (all_done) return;
          cv.wait(lock);
          continue;
        }
        units[i].running = true;
        lock.unlock();
        try {
          run_unit(units[i]);
        } catch (...) {
          lock.lock();
          if (!error) error = std::current_exception();
          cv.notify_all();
          return;
        }
        lock.lock();
        units[i].running = false;
        units[i].done = finished(units[i]);
        if (units[i].done) c.board.Done(units[i].id);
        cv.notify_all();
        if (!units[i].done) return;  // interrupted
      }
    };
    std::vector<std::thread> pool;
    for (int i = 0; i < c.threads; ++i) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);
    if (!std::all_of(units.begin(), units.end(), [](const Unit& u) { return u.done; })) {
      throw Interrupted{};
    }
  }

  // ---- results, from the run directories alone
  Json runs = Json::array();
  for (const Unit& u : units) {
    const Json r = result_of(u);
    const std::vector<optimise::HistoryCsvRow> h =
        optimise::ReadHistoryCsv(run_dir(u) + "/history.csv");
    Json run{{"id", u.id},
             {"algorithm", optimise::ToString(u.algorithm)},
             {"sines", u.sines},
             {"seed", u.seed},
             {"reason", r["reason"]},
             {"generations", r["generations"]},
             {"evaluations", r["counts"]["evaluations"]},
             {"simulations", r["counts"]["simulations"]},
             {"unhealthy", r["counts"]["unhealthy"]},
             {"best_cm", r["best_fitness_cm"]},
             {"final_mean_cm", h.back().mean_cm},
             {"final_converged", h.back().converged},
             {"best", "runs/" + u.id + "/best.json"}};
    if (u.pair >= 0) {
      run["budget"] = result_of(units[u.pair])["counts"]["simulations"];
      run["final_mean_cm"] = r["best_fitness_cm"];  // a climber's population is its one chromosome
      // the first local maximum: `patience` tries in a row without improvement
      // (one try per step, as the classic climber here)
      int last_improvement = 0;
      double best = h.front().best_cm;
      Json local = nullptr;
      for (const optimise::HistoryCsvRow& p : h) {
        if (p.best_cm > best) {
          best = p.best_cm;
          last_improvement = p.generation;
        }
        if (p.generation - last_improvement >= base.hillclimb.patience) {
          local = Json{
              {"step", p.generation}, {"simulations", p.counts.simulations}, {"best_cm", best}};
          break;
        }
      }
      run["first_local_maximum"] = local;  // null: none within the budget
    }
    // best against simulations, only where it changes (and the last point)
    Json curve_x = Json::array();
    Json curve_y = Json::array();
    double last = -1e300;
    for (size_t i = 0; i < h.size(); ++i) {
      if (h[i].best_cm != last || i + 1 == h.size()) {
        curve_x.push_back(h[i].counts.simulations);
        curve_y.push_back(h[i].best_cm);
        last = h[i].best_cm;
      }
    }
    run["curve"] = Json{{"simulations", curve_x}, {"best_cm", curve_y}};
    runs.push_back(run);
  }

  // ---- summary per number of sines
  Json summary = Json::array();
  bool every_case = true;
  std::vector<double> gaps;
  std::vector<int> sorted = sines;
  std::sort(sorted.begin(), sorted.end());
  for (int n : sorted) {
    std::vector<double> ga_best, ga_mean, hc_best, hc_local, ga_gens, ga_sims, hc_local_sims;
    for (size_t i = 0; i < units.size(); ++i) {
      if (units[i].sines != n) continue;
      const Json& r = runs[i];
      if (units[i].pair < 0) {
        ga_best.push_back(r["best_cm"]);
        ga_mean.push_back(r["final_mean_cm"]);
        ga_gens.push_back(r["generations"]);
        ga_sims.push_back(r["simulations"]);
      } else {
        hc_best.push_back(r["best_cm"]);
        const Json& l = r["first_local_maximum"];
        hc_local.push_back(l.is_null() ? r["best_cm"].get<double>() : l["best_cm"].get<double>());
        hc_local_sims.push_back(l.is_null() ? r["simulations"].get<double>()
                                            : l["simulations"].get<double>());
        // paired with the GA run of the same seed
        const double ga = runs[units[i].pair]["best_cm"];
        if (!(ga > r["best_cm"].get<double>())) every_case = false;
      }
    }
    const Json gs = Stats(ga_best);
    const Json hs = Stats(hc_best);
    const double gap = gs["mean"].get<double>() - hs["mean"].get<double>();
    gaps.push_back(gap);
    summary.push_back(Json{{"sines", n},
                           {"ga_best_cm", gs},
                           {"ga_final_mean_cm", Stats(ga_mean)},
                           {"ga_generations", Stats(ga_gens)},
                           {"ga_simulations", Stats(ga_sims)},
                           {"hc_best_cm", hs},
                           {"hc_first_local_maximum_cm", Stats(hc_local)},
                           {"hc_first_local_maximum_simulations", Stats(hc_local_sims)},
                           {"gap_cm", gap}});
  }
  bool grows = gaps.size() >= 2;
  for (size_t i = 1; i < gaps.size(); ++i) grows = grows && gaps[i] > gaps[i - 1];
  return Json{
      {"settings", Json{{"sines", sines},
                        {"seeds", seeds},
                        {"population", base.ga.population},
                        {"survivors", base.ga.survivors},
                        {"mutation_rate", base.ga.mutation_rate},
                        {"convergence_share", base.ga.convergence_share},
                        {"max_generations", base.stop.max_generations},
                        {"patience", base.hillclimb.patience},
                        {"duration_s", base.duration}}},
      {"runs", runs},
      {"summary", summary},
      {"claims", Json{{"ga_better_in_every_case", every_case}, {"gap_grows_with_sines", grows}}}};
}

}  // namespace tetrabot::experiment
