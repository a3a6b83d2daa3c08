// tetrabot evolve: the paper's genetic algorithm (or the hill climber) over
// sine-sum controllers, with a resumable run directory.
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "commands.h"
#include "tetrabot/io/error.h"
#include "tetrabot/model/spec_io.h"
#include "tetrabot/optimise/run.h"
#include "tetrabot/sim/episode_inputs.h"
#ifdef TETRABOT_HAVE_MPI
#include "tetrabot/optimise/mpi_evaluator.h"
#endif

namespace tetrabot::cli {
namespace {

std::atomic<bool> g_interrupt{false};

extern "C" void OnSignal(int) {
  g_interrupt.store(true);
  // a second signal ends the process at once
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

struct EvolveOptions {
  std::string robot = "default";
  std::string config;
  std::optional<int> sines;
  std::optional<std::string> algorithm;
  std::optional<std::string> engine;
  std::optional<std::string> verify_engine;
  std::optional<long long> seed;
  int threads = 0;
  std::optional<int> max_generations;
  std::optional<std::string> time_budget;
  std::optional<long> eval_budget;
  std::string out;
  std::string resume;
  bool quiet = false;
  bool mpi = false;
  bool symmetric = false;
  bool robot_given = false;
  bool config_given = false;
  sim::ServoLinkOptions link;  // firmware in the loop (the config's firmware section)
};

std::string Clock(double s) {
  char buf[32];
  if (s < 0) return "?";
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t % 3600) / 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  }
  return buf;
}

// runs/evolve-YYYYmmdd-HHMMSS: a new directory for every run without --out
std::string DefaultRunDirectory() {
  const std::time_t now = std::time(nullptr);
  char name[64];
  std::strftime(name, sizeof name, "runs/evolve-%Y%m%d-%H%M%S", std::localtime(&now));
  return name;
}

optimise::ProgressFn MakeProgress(bool quiet) {
  if (quiet) return {};
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  return [tty](const optimise::Progress& p) {
    char cap[32] = "";
    char converged[32] = "";
    if (p.summary.converged) {
      std::snprintf(converged, sizeof converged, "  converged %.0f%%", *p.summary.converged * 100);
    }
    if (p.max_generations > 0) std::snprintf(cap, sizeof cap, "/%d", p.max_generations);
    std::fprintf(stderr,
                 "%sgen %d%s  best %.2f cm  mean %.2f cm%s  %.1f sims/s (%d "
                 "workers)  elapsed %s  left %s%s",
                 tty ? "\r\033[K" : "", p.generation, cap, p.summary.best * 100,
                 p.summary.mean * 100, converged, p.simulations_per_s, p.workers,
                 Clock(p.elapsed_s).c_str(), Clock(p.eta_s).c_str(), tty ? "" : "\n");
    std::fflush(stderr);
  };
}

int Run(const EvolveOptions& o) {
  if (o.threads < 0) throw io::InputError("--threads: must be >= 0 (0: every core)");
  const bool resume = !o.resume.empty();
  if (resume && !o.out.empty()) {
    throw io::InputError("give one of --out DIR (a new run) and --resume DIR, not both");
  }
  if (resume && o.symmetric) {
    throw io::InputError(
        "--symmetric: a resumed run keeps its config.yaml's 'symmetric'; give it with --out");
  }
  if (resume && o.link.given()) {
    throw io::InputError(
        "--update-rate, --position-resolution, --position-range, --latency: a run's firmware "
        "is in its config.yaml and cannot change on --resume");
  }
  // checked before anything runs, as simulate checks them
  const control::ServoLink link = sim::MakeServoLink(o.link);
  std::optional<double> time_budget;
  if (o.time_budget) time_budget = optimise::ParseDuration(*o.time_budget, "--time-budget");

  optimise::RunOptions options;
  options.threads = o.threads;
  if (o.verify_engine)
    options.verify_engine = sim::ParseEngine(*o.verify_engine, "--verify-engine");
#ifdef TETRABOT_HAVE_MPI
  // under mpirun: rank 0 runs the algorithm and writes the run directory,
  // the other ranks only evaluate (and write nothing)
  std::unique_ptr<optimise::MpiSession> mpi;
  std::unique_ptr<optimise::MpiEvaluator> mpi_evaluator;
  if (o.mpi) {
    mpi = std::make_unique<optimise::MpiSession>();
    if (mpi->rank() != 0) {
      optimise::RunMpiWorker(*mpi, o.threads);
      return kExitOk;
    }
    mpi_evaluator = std::make_unique<optimise::MpiEvaluator>(*mpi, o.threads);
    options.evaluator = mpi_evaluator.get();
    options.on_start = [&](const model::RobotSpec& robot, const optimise::EvolveConfig& c) {
      mpi_evaluator->Start(model::ToYaml(robot), c);
    };
  }
#else
  if (o.mpi) throw io::InputError(kNoMpiInThisBuild);
#endif
  options.progress = MakeProgress(o.quiet);
  options.interrupt = &g_interrupt;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);

  optimise::RunResult r;
  std::string dir;
  if (resume) {
    dir = o.resume;
    optimise::ResumeOverrides overrides;
    overrides.robot_given = o.robot_given;
    overrides.config_given = o.config_given;
    overrides.sines_per_motor = o.sines;
    if (o.algorithm) overrides.algorithm = optimise::ParseAlgorithm(*o.algorithm, "--algorithm");
    if (o.engine) overrides.engine = sim::ParseEngine(*o.engine, "--engine");
    overrides.seed = o.seed;
    overrides.max_generations = o.max_generations;
    overrides.time_budget = time_budget;
    overrides.eval_budget = o.eval_budget;
    r = optimise::ResumeRun(dir, overrides, options);
  } else {
    dir = o.out.empty() ? DefaultRunDirectory() : o.out;
    const model::RobotSpec robot = model::ResolveRobotSpec(o.robot);
    optimise::EvolveConfig config =
        o.config.empty() ? optimise::EvolveConfig{} : optimise::LoadEvolveConfig(o.config);
    const std::string src = o.config.empty() ? "command line" : o.config;
    if (o.sines) config.sines_per_motor = *o.sines;
    if (o.algorithm) {
      config.algorithm = optimise::ParseAlgorithm(*o.algorithm, src + ": field 'algorithm'");
    }
    if (o.engine) config.engine = sim::ParseEngine(*o.engine, "--engine");
    if (o.seed) config.seed = *o.seed;
    if (o.symmetric) config.symmetric = true;
    if (o.max_generations) config.stop.max_generations = *o.max_generations;
    if (time_budget) config.stop.time_budget = *time_budget;
    if (o.eval_budget) config.stop.eval_budget = *o.eval_budget;
    if (o.link.update_rate_hz) config.firmware.update_rate_hz = link.update_rate_hz;
    if (o.link.position_steps) config.firmware.position_steps = link.position_steps;
    if (o.link.position_range_deg) config.firmware.position_range_deg = link.position_range_deg;
    if (o.link.latency_ms) config.firmware.latency_ms = *o.link.latency_ms;
    optimise::Validate(config, src);  // naming where the values came from
    optimise::CheckWithRobot(config, robot, src);
    r = optimise::StartRun(robot, config, dir, options);
  }
  if (!o.quiet && ::isatty(STDERR_FILENO)) std::fprintf(stderr, "\n");
  std::printf("run         %s\n", dir.c_str());
  std::printf("engine      %s\n", sim::ToString(r.engine));
  std::printf("stopped     %s after %d generations\n", optimise::ToString(r.reason), r.generations);
  std::printf(
      "evaluations %lld (%lld simulated, %lld from the cache, %lld unhealthy)\n",
      static_cast<long long>(r.counts.evaluations), static_cast<long long>(r.counts.simulations),
      static_cast<long long>(r.counts.cache_hits), static_cast<long long>(r.counts.unhealthy));
  std::printf("best        %.2f cm in the episode\n", r.best.eval.fitness * 100);
  if (r.verify) {
    const optimise::Verification& v = *r.verify;
    const auto cm = [](const optimise::Evaluation& e) {
      char buf[48];
      std::snprintf(buf, sizeof buf, e.healthy ? "%.2f cm" : "unhealthy", e.fitness * 100);
      return std::string(buf);
    };
    std::printf("verified    best %s in %s, %s in %s\n", cm(v.best.run).c_str(),
                sim::ToString(v.run_engine), cm(v.best.verify).c_str(), sim::ToString(v.engine));
    std::printf("            population of %d: mean %.2f cm in %s, %.2f cm in %s (%d healthy)\n",
                v.population.count, v.population.run_mean * 100, sim::ToString(v.run_engine),
                v.population.mean * 100, sim::ToString(v.engine), v.population.healthy);
    if (v.fittest.count > 0) {
      std::printf("            fittest %d distinct: mean %.2f cm in %s, %.2f cm in %s (%.0f %%)\n",
                  v.fittest.count, v.fittest.run_mean * 100, sim::ToString(v.run_engine),
                  v.fittest.mean * 100, sim::ToString(v.engine),
                  v.fittest.ratio ? *v.fittest.ratio * 100 : 0.0);
    }
  }
  std::printf("wall time   %s\n", Clock(r.elapsed_s).c_str());
  if (r.reason == optimise::StopReason::kInterrupted) {
    std::printf("continue    tetrabot evolve --resume %s\n", dir.c_str());
    return 130;
  }
  std::printf("replay      tetrabot simulate --robot %s/robot.yaml --controller %s/best.json\n",
              dir.c_str(), dir.c_str());
  return kExitOk;
}

}  // namespace

void AddEvolve(CLI::App& app, Action& action) {
  auto o = std::make_shared<EvolveOptions>();
  CLI::App* sub = app.add_subcommand(
      "evolve",
      "evolve sine-sum controllers with the paper's GA, the hill climber or pagmo2's optimisers");
  sub->add_option("--robot", o->robot, "robot spec file or built-in name")->capture_default_str();
  sub->add_option("--config", o->config, "evolution config YAML (default: the paper's setting)");
  sub->add_option("--sines", o->sines, "sines per motor, n of equation (5)");
  sub->add_option("--algorithm", o->algorithm,
                  "one of " + optimise::kAlgorithmNames.List() +
                      " (nsga2: a Pareto front of distance against power or robustness)");
  sub->add_option(
      "--engine", o->engine,
      std::string("physics engine: ") + sim::kEngineNames.List() + " (ode: the paper's)");
  sub->add_option("--verify-engine", o->verify_engine,
                  "when the run finishes, re-evaluate its best and final population in this "
                  "engine too (" +
                      sim::kEngineNames.List() +
                      "; result.json, verify.json); recorded with the run, so --resume "
                      "keeps it; with --resume it replaces it, and verifies a finished run afresh");
  sub->add_option("--seed", o->seed, "random seed");
  sub->add_option("--threads", o->threads, "worker threads, 0 = every core")->capture_default_str();
  sub->add_option("--max-generations", o->max_generations, "generation cap, 0 = none");
  sub->add_option("--time-budget", o->time_budget, "wall-time cap, e.g. 90s, 10m, 2h");
  sub->add_option("--eval-budget", o->eval_budget, "cap on simulated episodes, 0 = none");
  AddLinkOptions(sub, o->link);
  sub->add_option("--out", o->out, "new run directory (default: runs/evolve-DATE-TIME)");
  sub->add_option("--resume", o->resume, "continue the run in this directory");
  sub->add_flag("--symmetric", o->symmetric,
                "hold the top motor idle (its A and B at 0): the gait's cyclic permutations "
                "of the base motors then head 120 degrees apart (steer); config 'symmetric'");
  sub->add_flag("--quiet", o->quiet, "no progress display");
  sub->add_flag("--mpi", o->mpi,
                "distribute evaluations over MPI ranks (run under mpirun; --threads per rank)");
  sub->callback([o, sub, &action] {
    o->robot_given = sub->count("--robot") > 0;
    o->config_given = sub->count("--config") > 0;
    action = [o] { return Run(*o); };
  });
}

}  // namespace tetrabot::cli
